// Shared by the harnesses. The property every harness checks: an input is
// accepted, or refused with an InputError whose line is one printable line;
// anything else (another exception, a crash, a leak, a hang) is a finding.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace demcrete::fuzz {

inline void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz property broken: %s\n", what);
    std::abort();
  }
}

// The refusal is one line, without a control byte.
inline void check_refusal(const InputError& e) {
  const std::string line = e.formatted();
  for (const char c : line) check(static_cast<unsigned char>(c) >= 0x20 && c != 0x7f, "control byte in a message");
  check(line.rfind("error: ", 0) == 0, "message does not start with 'error: '");
}

// The input written to a file of this process (the CSV readers read files), in
// memory (/dev/shm) where there is one: a disk would make each input wait.
inline std::string write_input(const std::uint8_t* data, std::size_t size, const char* stem) {
  static const std::string folder = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm/" : "/tmp/";
  const std::string path = folder + std::string(stem) + "-" + std::to_string(::getpid()) + ".csv";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  check(f != nullptr, "cannot write the input file");
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

}  // namespace demcrete::fuzz
