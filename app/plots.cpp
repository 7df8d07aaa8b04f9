#include "plots.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

extern char** environ;

namespace demcrete::app {

namespace fs = std::filesystem;

void make_plots(const char* script_name, const fs::path& out, bool quiet) {
  const char* env = std::getenv("DEMCRETE_TOOLS");
  const fs::path tools = env && *env ? fs::path(env) : fs::path(DEMCRETE_TOOLS_DIR);
  const std::string script = (tools / script_name).string();
  std::error_code ec;
  if (!fs::exists(script, ec)) {
    if (!quiet) std::fprintf(stderr, "warning: no plots: %s not found\n", script.c_str());
    return;
  }
  // An absolute folder: a name starting with '-' is never taken for an option.
  const std::string folder = fs::absolute(out, ec).string();
  const char* python = fs::exists("/usr/bin/python3", ec) ? "/usr/bin/python3" : "python3";
  std::vector<std::string> args{python, script, folder};
  if (quiet) args.push_back("--quiet");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  pid_t child = 0;
  const int spawned = posix_spawnp(&child, python, nullptr, nullptr, argv.data(), environ);
  if (spawned != 0) {
    if (!quiet) std::fprintf(stderr, "warning: no plots: cannot start %s: %s\n", python, std::strerror(spawned));
    return;
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok && !quiet)
    std::fprintf(stderr, "warning: plotting failed (%s %s exited with status %d)\n", python, script.c_str(),
                 WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
}

}  // namespace demcrete::app
