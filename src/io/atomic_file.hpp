// Output files written whole, then renamed over the old ones: a reader, or a run
// killed at any moment (SIGKILL included), finds the previous complete file or the
// new complete one, never a part (docs/reliability.md). The temporary is a hidden
// ".NAME.tmp" beside the file; a killed run may leave one, which nothing reads.
#pragma once
#include <functional>
#include <string>

namespace demcrete {

// The temporary beside `path`: "DIR/.NAME.tmp".
std::string temporary_path(const std::string& path);

// What survives besides a killed process: Renamed, a file whole or absent (what a
// SIGKILL leaves); Synced, the same after a power cut too (fsync of the file
// before the rename and of the folder after it: the checkpoints).
enum class Durability { Renamed, Synced };

// Renames `temporary` to `path` (first syncing as asked). Throws
// std::runtime_error when the file system refuses.
void commit_file(const std::string& temporary, const std::string& path, Durability durability = Durability::Renamed);

// Calls write(temporary) to write the whole file there, then commit_file.
void write_file_atomically(const std::string& path, const std::function<void(const std::string& temporary)>& write,
                           Durability durability = Durability::Renamed);

// The same for a file whose content is in memory.
void write_text_atomically(const std::string& path, const std::string& text);

// Removes the temporaries a killed run may have left in `folder` (not below it).
void remove_stale_temporaries(const std::string& folder);

}  // namespace demcrete
