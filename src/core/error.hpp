// User errors (bad scenario, bad CSV, bad --set) carry the file, the line and
// what was expected; main prints "error: <file>:<line>: <message>" and exits 2.
// Internal invariants use assert() instead.
#pragma once
#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace demcrete {

// Text from the user, fit for a one-line message: control bytes escaped (\0,
// \n, \t, \xNN), cut to `max` characters with "..." (a 50 MB key is not echoed).
inline std::string printable(std::string_view text, std::size_t max = 200) {
  std::string out;
  for (const char c : text) {
    if (out.size() >= max) {
      out += "...";
      break;
    }
    const auto byte = static_cast<unsigned char>(c);
    if (byte == 0) {
      out += "\\0";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (byte < 0x20 || byte == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", byte);
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

// User text in quotes, cut shorter: 'text' or 'text...'.
inline std::string quote_input(std::string_view text, std::size_t max = 60) {
  std::string out(1, '\'');
  out += printable(text, max);
  out += '\'';
  return out;
}

class InputError : public std::runtime_error {
 public:
  // The message is kept printable (control bytes escaped, at most 1000
  // characters): what() is a C string, a NUL would cut it.
  InputError(std::string file, long line, const std::string& message)
      : std::runtime_error(printable(message, 1000)), file_(std::move(file)), line_(line) {}
  // The same, naming the scenario key at fault (the Python module reports it).
  InputError(std::string file, long line, const std::string& message, std::string key)
      : InputError(std::move(file), line, message) {
    key_ = std::move(key);
  }
  const std::string& file() const { return file_; }
  long line() const { return line_; }
  // The dotted scenario key at fault, or "" when the error is not about one key.
  const std::string& key() const { return key_; }
  // The one line main prints. A "file" starting with "--" is a command-line
  // option (--set, --mass_kg) and a negative line means none: "error: --set: ...".
  // Control bytes are escaped and the file cut (each part of a message that
  // echoes user text is cut shorter where it is made), so this is one line.
  std::string formatted() const {
    const bool no_line = line_ < 0 || file_.rfind("--", 0) == 0;
    std::string out = "error: ";
    out += printable(file_);
    if (!no_line) {
      out += ':';
      out += std::to_string(line_);
    }
    out += ": ";
    out += what();
    return out;
  }

 private:
  std::string file_;
  long line_;
  std::string key_;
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
