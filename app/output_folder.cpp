#include "output_folder.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/error.hpp"

namespace demcrete::app {

namespace fs = std::filesystem;

namespace {

enum class Claim { Taken, Busy };  // Busy: exists and holds something (or another run's lock)

// mkdir(2) is atomic; an existing empty folder is taken by the lock's O_EXCL.
Claim try_claim(const fs::path& folder, bool& created, const std::string& shown) {
  created = false;
  std::error_code ec;
  const fs::path parent = folder.parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);  // a failure shows in mkdir below
  if (::mkdir(folder.c_str(), 0777) == 0) {
    created = true;
  } else if (errno != EEXIST) {
    throw InputError(shown, 0, std::string("cannot create the output folder: ") + std::strerror(errno) +
                                   "; expected a writable place for --out");
  } else if (!fs::is_directory(folder, ec)) {
    throw InputError(shown, 0, "exists and is not a folder; give a new --out");
  }
  const fs::path lock = folder / OutputFolder::kLockName;
  const int fd = ::open(lock.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int error = errno;
    if (created) fs::remove(folder, ec);
    if (error == EEXIST) return Claim::Busy;
    throw InputError(shown, 0, std::string("cannot write into the output folder: ") + std::strerror(error) +
                                   "; expected a writable place for --out");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  const bool written = ::write(fd, pid.data(), pid.size()) == static_cast<ssize_t>(pid.size());
  ::close(fd);
  // Anything besides our lock: earlier results, or a run that got there first.
  bool only_lock = true;
  for (const auto& entry : fs::directory_iterator(folder, ec))
    if (entry.path().filename() != OutputFolder::kLockName) only_lock = false;
  if (!written || ec || !only_lock) {
    fs::remove(lock, ec);
    if (created) fs::remove(folder, ec);
    if (!written) throw InputError(shown, 0, "cannot write into the output folder (disk full?)");
    return Claim::Busy;
  }
  return Claim::Taken;
}

}  // namespace

OutputFolder OutputFolder::claim(const std::string& explicit_out, const std::string& name, bool quiet) {
  bool created = false;
  if (!explicit_out.empty()) {
    if (try_claim(explicit_out, created, explicit_out) == Claim::Busy)
      throw InputError(explicit_out, 0,
                       "output folder exists and is not empty (or another run holds it); nothing was written: "
                       "give a new --out or remove it");
    return OutputFolder(explicit_out, created);
  }
  const fs::path base = fs::path("out") / name;
  for (int k = 1;; ++k) {
    const fs::path candidate = k == 1 ? base : fs::path(base.string() + "-" + std::to_string(k));
    if (try_claim(candidate, created, candidate.string()) == Claim::Taken) {
      if (k > 1 && !quiet)
        std::printf("note: %s holds earlier results; writing to %s\n", base.c_str(), candidate.c_str());
      return OutputFolder(candidate, created);
    }
  }
}

OutputFolder OutputFolder::resume(const fs::path& folder) {
  const fs::path lock = folder / kLockName;
  const int fd = ::open(lock.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0)
    throw InputError(folder.string(), 0, std::string("cannot write into the run folder: ") + std::strerror(errno));
  const std::string pid = std::to_string(::getpid()) + "\n";
  const bool written = ::write(fd, pid.data(), pid.size()) == static_cast<ssize_t>(pid.size());
  ::close(fd);
  if (!written) throw InputError(folder.string(), 0, "cannot write into the run folder (disk full?)");
  return OutputFolder(folder, false);
}

OutputFolder OutputFolder::scratch() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = (fs::path(tmp && *tmp ? tmp : "/tmp") / "demcrete-rank-XXXXXX").string();
  if (!::mkdtemp(pattern.data()))
    throw InputError(pattern, 0, std::string("cannot make a scratch folder: ") + std::strerror(errno));
  return OutputFolder(pattern, true, true);
}

OutputFolder::OutputFolder(OutputFolder&& other) noexcept
    : path_(std::move(other.path_)), created_(other.created_), scratch_(other.scratch_), held_(other.held_) {
  other.held_ = false;
}

OutputFolder::~OutputFolder() { finish(); }

void OutputFolder::finish() {
  if (!held_) return;
  held_ = false;
  std::error_code ec;
  if (scratch_) fs::remove_all(path_, ec);
  else fs::remove(path_ / kLockName, ec);
}

void OutputFolder::abandon() {
  if (!held_) return;
  finish();
  std::error_code ec;
  if (created_) fs::remove(path_, ec);  // only an empty folder is removed
}

}  // namespace demcrete::app
