// The figures of a finished run or sweep, drawn by a script of tools/ in its own
// process (docs/reliability.md, "No shell, no escape").
#pragma once
#include <filesystem>

namespace demcrete::app {

// Runs tools/<script> (or $DEMCRETE_TOOLS/<script>) on the folder `out` with
// Debian's /usr/bin/python3, else python3 on PATH, started by posix_spawnp with an
// argument vector, so no byte of a scenario name or folder is ever interpreted. A
// missing script or Python, or a failed plot, is a warning, never a failure.
void make_plots(const char* script, const std::filesystem::path& out, bool quiet);

}  // namespace demcrete::app
