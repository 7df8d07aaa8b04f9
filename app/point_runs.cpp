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

constexpr const char* kLockName = ".demcrete-sweep.lock";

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

}  // namespace

SweepLock::SweepLock(const fs::path& folder) : path_(folder / kLockName) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      const bool written = ::write(fd, pid.data(), pid.size()) == static_cast<ssize_t>(pid.size());
      ::close(fd);
      if (!written) throw InputError(folder.string(), -1, "cannot write the sweep's lock file");
      return;
    }
    if (errno != EEXIST)
      throw InputError(folder.string(), -1, std::string("cannot create the sweep's lock file: ") + std::strerror(errno));
    long holder = 0;
    std::ifstream(path_) >> holder;
    if (holder > 0 && holder != ::getpid() && ::kill(static_cast<pid_t>(holder), 0) == 0)
      throw InputError(folder.string(), -1,
                       "another sweep (pid " + std::to_string(holder) + ") is running in this folder; choose another --out");
    std::error_code ec;
    fs::remove(path_, ec);  // left by a sweep that was killed
  }
  throw InputError(folder.string(), -1, "cannot take the sweep's lock file");
}

SweepLock::~SweepLock() {
  std::error_code ec;
  fs::remove(path_, ec);
}

std::unique_ptr<SweepLock> claim_sweep_folder(const fs::path& folder, const char* manifest_name, const json& manifest,
                             const std::vector<std::string>& same) {
  std::error_code ec;
  const bool existed = fs::exists(folder, ec);
  if (existed && !fs::is_directory(folder, ec)) throw InputError(folder.string(), -1, "is not a folder");
  if (existed && !fs::is_empty(folder, ec)) {
    const fs::path m = folder / manifest_name;
    if (!fs::exists(m, ec))
      throw InputError(folder.string(), -1,
                       std::string("is not empty and holds no sweep (no ") + manifest_name + "); choose another --out");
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
  fs::create_directories(folder / "logs");
  auto lock = std::make_unique<SweepLock>(folder);
  write_text_atomically((folder / manifest_name).string(), manifest.dump(2) + "\n");
  return lock;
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
