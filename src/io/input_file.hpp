// Every file demcrete reads as input goes through here (docs/reliability.md,
// "Readers"): it must be a regular file (not a FIFO, a device such as
// /dev/zero, or a folder) no larger than a limit of io/input_bounds.hpp, and
// every CSV follows one rule for comments, blank lines and the header.
#pragma once
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace demcrete {

// Opens `path` for reading: InputError(path, 0, ...) for a missing file, a
// folder, anything that is not a regular file, or one over `max_bytes`.
// `what` names the file in messages ("scenario file", "particle CSV").
// Never blocks (a FIFO is refused before it is read).
std::unique_ptr<std::FILE, int (*)(std::FILE*)> open_input_file(const std::string& path, std::uintmax_t max_bytes,
                                                                const std::string& what);

// The whole content of such a file (reads at most max_bytes, even if it grows).
std::string read_input_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what);

// The lines of a CSV file, by one rule for every reader:
//  - lines end at '\n'; a '\r' before it, spaces and tabs around are dropped;
//  - a UTF-8 byte order mark at the start of the file is dropped;
//  - blank lines and lines whose first character is '#' are skipped;
//  - the first other line is the header, the lines after it the rows;
//  - a file without a header, or without a row after it, is refused.
// Lines are read through a block buffer: the file is never held whole.
class CsvLines {
 public:
  // `header_text` is the expected header, for messages.
  CsvLines(const std::string& path, std::uintmax_t max_bytes, const std::string& what, std::string header_text);
  // The header: the first content line (InputError if the file has none).
  std::string_view header();
  long header_line() const { return header_line_; }
  // The next row, false at the end; InputError at the end if there was no row.
  bool next_row(std::string_view& row);
  long line() const { return line_; }  // of the last line returned
  const std::string& path() const { return path_; }

 private:
  bool next_content(std::string_view& line);
  bool next_raw(std::string_view& line);

  std::string path_;
  std::string what_;
  std::string header_text_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;  // unread bytes of buffer_ are [begin_, end_)
  std::size_t end_ = 0;
  bool at_end_ = false;
  long line_ = 0;
  long header_line_ = 0;
  long rows_ = 0;
};

// Splits a CSV line on commas, each field trimmed of spaces and tabs.
std::vector<std::string_view> split_csv_fields(std::string_view line);

}  // namespace demcrete
