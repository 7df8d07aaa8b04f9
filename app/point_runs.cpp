#include "point_runs.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/input_bounds.hpp"
#include "io/input_file.hpp"

extern char** environ;

namespace demcrete::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string self_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the demcrete executable (/proc/self/exe): " + ec.message());
  return self.string();
}

void set_aside(const fs::path& dir) {
  for (int k = 1;; ++k) {
    fs::path aside = dir;
    aside += ".interrupted-" + std::to_string(k);
    std::error_code ec;
    if (fs::exists(aside, ec)) continue;
    fs::rename(dir, aside);
    return;
  }
}

// Whether process `pid` of this host is running: it exists and is not a zombie
// (an orphan that has ended but that no process has reaped yet).
bool running_process(long pid) {
  if (pid <= 0 || ::kill(static_cast<pid_t>(pid), 0) != 0) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;  // no /proc: as kill says
  const std::size_t close = line.rfind(')');
  return close == std::string::npos || close + 2 >= line.size() || line[close + 2] != 'Z';
}

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown-host";
  return name;
}

// A lock file's holder: "PID HOST" (a lock written by an older demcrete has no host).
struct LockHolder {
  long pid = 0;
  std::string host;  // empty when the file has none, or is gone
};

LockHolder read_lock(const fs::path& path) {
  LockHolder h;
  std::ifstream(path) >> h.pid >> h.host;
  return h;
}

std::string point_lock_name(const std::string& point) { return ".demcrete-point-" + point + ".lock"; }

// Whether the non-empty `folder` holds the sweep of `manifest` (every key of `same`).
void check_manifest(const fs::path& folder, const char* manifest_name, const json& manifest,
                    const std::vector<std::string>& same) {
  const fs::path m = folder / manifest_name;
  json old;
  try {
    old = json::parse(read_input_file(m.string(), 2 * bounds::kMaxScenarioBytes, "sweep manifest"));
  } catch (const json::exception&) {
    throw InputError(m.string(), -1, "is damaged; choose another --out");
  }
  for (const std::string& key : same)
    if (!old.is_object() || !old.contains(key) || old[key] != manifest[key])
      throw InputError(folder.string(), -1,
                       "holds another sweep (its " + key + " differs: " + manifest_name + "); choose another --out");
}

}  // namespace

SweepLock::SweepLock(const fs::path& folder, const std::string& name, const std::string& what) : path_(folder / name) {
  const std::string host = host_name();
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      const std::string holder = std::to_string(::getpid()) + " " + host + "\n";
      const bool written = ::write(fd, holder.data(), holder.size()) == static_cast<ssize_t>(holder.size());
      ::close(fd);
      if (!written) throw InputError(folder.string(), -1, "cannot write the lock file " + name);
      return;
    }
    if (errno != EEXIST)
      throw InputError(folder.string(), -1, "cannot create the lock file " + name + ": " + std::strerror(errno));
    const LockHolder holder = read_lock(path_);
    if (!holder.host.empty() && holder.host != host)
      throw InputError(folder.string(), -1,
                       what + ": held by pid " + std::to_string(holder.pid) + " on " + holder.host + " (" + name +
                           "; if that process is gone, remove the file)");
    if (holder.pid != ::getpid() && running_process(holder.pid))
      throw InputError(folder.string(), -1, what + ": held by pid " + std::to_string(holder.pid) + " (" + name + ")");
    std::error_code ec;
    fs::remove(path_, ec);  // left by a process that was killed
  }
  throw InputError(folder.string(), -1, "cannot take the lock file " + name);
}

void SweepLock::hand_to(pid_t pid) {
  // Written whole to a temporary, then renamed over the lock: a reader sees the
  // old holder or the new one.
  write_text_atomically(path_.string(), std::to_string(pid) + " " + host_name() + "\n");
}

SweepLock::~SweepLock() {
  std::error_code ec;
  fs::remove(path_, ec);
}

std::unique_ptr<SweepLock> lock_point(const fs::path& folder, const std::string& point) {
  return std::make_unique<SweepLock>(folder, point_lock_name(point), "point " + point + " is running elsewhere");
}

bool point_held(const fs::path& folder, const std::string& point) {
  const LockHolder holder = read_lock(folder / point_lock_name(point));
  if (holder.pid <= 0) return false;
  return (!holder.host.empty() && holder.host != host_name()) || (holder.pid != ::getpid() && running_process(holder.pid));
}

std::unique_ptr<SweepLock> claim_sweep_folder(const fs::path& folder, const char* manifest_name, const json& manifest,
                             const std::vector<std::string>& same) {
  std::error_code ec;
  const bool existed = fs::exists(folder, ec);
  if (existed && !fs::is_directory(folder, ec)) throw InputError(folder.string(), -1, "is not a folder");
  if (existed && !fs::is_empty(folder, ec)) {
    if (!fs::exists(folder / manifest_name, ec))
      throw InputError(folder.string(), -1,
                       std::string("is not empty and holds no sweep (no ") + manifest_name + "); choose another --out");
    check_manifest(folder, manifest_name, manifest, same);
  }
  fs::create_directories(folder / "logs");
  auto lock = std::make_unique<SweepLock>(folder, ".demcrete-sweep.lock", "another sweep is running in this folder; choose another --out");
  write_text_atomically((folder / manifest_name).string(), manifest.dump(2) + "\n");
  return lock;
}

void check_sweep_folder(const fs::path& folder, const char* manifest_name, const json& manifest,
                        const std::vector<std::string>& same) {
  std::error_code ec;
  if (!fs::exists(folder / manifest_name, ec))
    throw InputError(folder.string(), -1,
                     std::string("holds no prepared sweep (no ") + manifest_name +
                         "): prepare it first with the same command and --prepare");
  check_manifest(folder, manifest_name, manifest, same);
}

PointState point_state(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return PointState::kNew;
  const fs::path summary = dir / "summary.json";
  if (fs::exists(summary, ec)) {
    try {
      const json s = json::parse(read_input_file(summary.string(), bounds::kMaxScenarioBytes, "summary"));
      if (s.value("completed", false)) return PointState::kDone;
    } catch (const std::exception&) {
    }
  }
  if (fs::exists(dir / "checkpoint-0.h5", ec) || fs::exists(dir / "checkpoint-1.h5", ec)) return PointState::kResumable;
  return PointState::kStale;
}

std::vector<std::string> point_command(const fs::path& dir, PointState state, const std::string& scenario,
                                       const std::vector<std::string>& sets,
                                       const std::vector<std::string>& point_sets, int threads) {
  const std::string abs = fs::absolute(dir).string();
  std::vector<std::string> args{self_executable(), "run"};
  if (state == PointState::kResumable) {
    args.insert(args.end(), {"--restart", abs});
  } else {
    if (state == PointState::kStale) set_aside(dir);
    args.insert(args.end(), {fs::absolute(scenario).string(), "--out", abs});
    for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
    for (const std::string& s : point_sets) args.insert(args.end(), {"--set", s});
  }
  args.insert(args.end(), {"--quiet", "--threads", std::to_string(threads)});
  return args;
}

pid_t spawn_point(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (std::string& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &files, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&files);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(rc));
  return pid;
}

int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

}  // namespace demcrete::app
