// User errors (bad scenario, bad CSV, bad --set) carry the file, the line and
// what was expected; main prints "error: <file>:<line>: <message>" and exits 2.
// Internal invariants use assert() instead.
#pragma once
#include <stdexcept>
#include <string>

namespace demcrete {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, long line, const std::string& message)
      : std::runtime_error(message), file_(std::move(file)), line_(line) {}
  const std::string& file() const { return file_; }
  long line() const { return line_; }
  // The one line main prints. A "file" starting with "--" is a command-line
  // option (--set, --mass_kg) and a negative line means none: "error: --set: ...".
  std::string formatted() const {
    const bool no_line = line_ < 0 || file_.rfind("--", 0) == 0;
    return "error: " + file_ + (no_line ? "" : ":" + std::to_string(line_)) + ": " + what();
  }

 private:
  std::string file_;
  long line_;
};

// The state of a run became non-finite (NaN or inf): the run stops at the sample
// that sees it, keeps what it wrote, and main prints the one line
// "error: diverged at step N, t = T s: DE k ..." and exits 3.
class DivergedError : public std::runtime_error {
 public:
  explicit DivergedError(const std::string& message) : std::runtime_error(message) {}
  std::string formatted() const { return std::string("error: diverged at ") + what(); }
};

}  // namespace demcrete
