// `demcrete formula` as the command line gives it: the input is the arguments
// after "formula", one per line. The command must exit 0 with JSON that holds
// no null (a NaN or an infinity), or 2 with one "error: " line; never 1.
#include <CLI/CLI.hpp>

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace demcrete;
  std::vector<std::string> args{"demcrete", "formula"};
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  while (!rest.empty() && args.size() < 40) {
    const auto newline = rest.find('\n');
    args.emplace_back(rest.substr(0, newline));
    if (newline == std::string_view::npos) break;
    rest.remove_prefix(newline + 1);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());

  std::ostringstream out, err;
  std::streambuf* const cout_buffer = std::cout.rdbuf(out.rdbuf());
  std::streambuf* const cerr_buffer = std::cerr.rdbuf(err.rdbuf());
  CLI::App app{"fuzz"};
  app.require_subcommand(1);
  int status = -1;
  app::add_formula_command(app, status);
  bool parse_error = false;
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError&) {
    parse_error = true;  // main: one line, exit 2 (or the help, exit 0)
  }
  std::cout.rdbuf(cout_buffer);
  std::cerr.rdbuf(cerr_buffer);
  if (parse_error) return 0;
  fuzz::check(status == 0 || status == 2, "formula exited neither 0 nor 2");
  if (status == 0) fuzz::check(out.str().find("null") == std::string::npos, "formula printed null (NaN or inf)");
  if (status == 2) {
    const std::string e = err.str();
    fuzz::check(e.rfind("error: ", 0) == 0 && e.find('\n') == e.size() - 1, "a refusal is not one error line");
  }
  return 0;
}
