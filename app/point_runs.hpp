// What `demcrete sweep` and `demcrete ballistic-limit` share: a folder of run
// folders (points) claimed by a lock and described by a manifest, and each point
// run as its own `demcrete run` process, continued from its checkpoint when it
// was stopped (docs/sweeps.md).
#pragma once
#include <sys/types.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace demcrete::app {

// A lock file holding its holder's pid and host: `.demcrete-sweep.lock` for a
// sweep's folder, `.demcrete-point-NAME.lock` for one point while it runs. A lock
// whose process is gone (killed) is taken over; a live one, or one held on
// another host (whose processes cannot be seen from here), is an InputError
// "WHAT: held by pid P (FILE)" that names its holder and the file.
class SweepLock {
 public:
  SweepLock(const std::filesystem::path& folder, const std::string& name, const std::string& what);
  SweepLock(const SweepLock&) = delete;
  SweepLock& operator=(const SweepLock&) = delete;
  ~SweepLock();

  // Names `pid` (this host) as the holder: a point's lock names the run that
  // works in the point's folder, so that a sweep killed while it runs (SIGKILL:
  // the run goes on) does not give the point to another process.
  void hand_to(pid_t pid);

 private:
  std::filesystem::path path_;
};

// The lock of one point of a sweep, taken while it runs (by a whole sweep or by
// `demcrete sweep --point`, as a job array's task does).
std::unique_ptr<SweepLock> lock_point(const std::filesystem::path& folder, const std::string& point);

// Whether the point's lock is held by a process that runs (on this host, or any
// holder on another host): the point is being run elsewhere.
bool point_held(const std::filesystem::path& folder, const std::string& point);

// Creates `folder` (with logs/) or checks that it holds the same sweep: its
// manifest file `manifest_name` must agree with `manifest` on every key of
// `same`; a non-empty folder without one, or with another, is an InputError.
// Then takes the lock and writes the manifest.
std::unique_ptr<SweepLock> claim_sweep_folder(const std::filesystem::path& folder, const char* manifest_name,
                             const nlohmann::json& manifest, const std::vector<std::string>& same);

// Checks, without writing anything, that `folder` holds the sweep of `manifest`
// (as claim_sweep_folder does); a folder without its manifest is an InputError
// that says to prepare it first.
void check_sweep_folder(const std::filesystem::path& folder, const char* manifest_name, const nlohmann::json& manifest,
                        const std::vector<std::string>& same);

// What a point's folder holds when the sweep reaches it.
enum class PointState { kNew, kDone, kResumable, kStale };
PointState point_state(const std::filesystem::path& dir);

// The arguments of the point's `demcrete run`: a new run of `scenario` with the
// sweep's --set list and the point's own, or a --restart of a stopped one. A
// stale folder (neither finished nor checkpointed) is first set aside as
// DIR.interrupted-K, never deleted.
std::vector<std::string> point_command(const std::filesystem::path& dir, PointState state,
                                       const std::string& scenario, const std::vector<std::string>& sets,
                                       const std::vector<std::string>& point_sets, int threads);

// Starts a point, its output to `log`, in its own process group (a Ctrl-C at the
// terminal reaches the sweep alone, which passes it on once).
pid_t spawn_point(const std::vector<std::string>& args, const std::filesystem::path& log);

// The exit status of a waited-for process (128 + the signal that ended it).
int exit_code(int wait_status);

}  // namespace demcrete::app
