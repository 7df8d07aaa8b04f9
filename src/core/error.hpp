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
  // The one line main prints.
  std::string formatted() const {
    return "error: " + file_ + ":" + std::to_string(line_) + ": " + what();
  }

 private:
  std::string file_;
  long line_;
};

}  // namespace demcrete
