// The run folder: chosen, checked writable and claimed before any work
// (packing included), so that a refused or concurrent run never writes into
// earlier results (docs/reliability.md, "No shell, no escape").
#pragma once
#include <filesystem>
#include <string>

namespace demcrete::app {

// A claimed output folder. The claim is the lock file kLockName inside it,
// created with O_EXCL: of two runs aiming at the same folder exactly one gets it.
// release() removes the lock and, when the run was refused before it wrote
// anything, the folder it created; the destructor does the same.
class OutputFolder {
 public:
  static constexpr const char* kLockName = ".demcrete-run.lock";

  // An explicit --out: created (with missing parents) or an existing empty
  // folder; anything else is an InputError(out, 0, ...). The default
  // (`explicit_out` empty): out/<name>, else out/<name>-2, -3, ... (a note on stdout).
  static OutputFolder claim(const std::string& explicit_out, const std::string& name, bool quiet);
  // The folder of a stopped run, continued by --restart: it holds that run's files,
  // and a lock that a killed run left behind is taken over.
  static OutputFolder resume(const std::filesystem::path& folder);
  // A new private folder under $TMPDIR (else /tmp), for what an MPI rank other
  // than 0 writes while it steps its share (docs/parallel.md); finish() and
  // abandon() remove it and everything in it.
  static OutputFolder scratch();

  OutputFolder(OutputFolder&& other) noexcept;
  OutputFolder& operator=(OutputFolder&&) = delete;
  OutputFolder(const OutputFolder&) = delete;
  ~OutputFolder();

  const std::filesystem::path& path() const { return path_; }
  // The run finished (or stopped with its files written): drop the lock only.
  void finish();
  // The run was refused before writing: drop the lock, and the folder if we made it.
  void abandon();

 private:
  OutputFolder(std::filesystem::path path, bool created, bool scratch = false)
      : path_(std::move(path)), created_(created), scratch_(scratch) {}
  std::filesystem::path path_;
  bool created_ = false;
  bool scratch_ = false;
  bool held_ = true;
};

}  // namespace demcrete::app
