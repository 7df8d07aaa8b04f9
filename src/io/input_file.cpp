#include "io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.hpp"

namespace demcrete {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string size_text(std::uintmax_t bytes) {
  if (bytes >= (1ull << 30) && bytes % (1ull << 30) == 0) return std::to_string(bytes >> 30) + " GiB";
  if (bytes >= (1ull << 20) && bytes % (1ull << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

}  // namespace

std::unique_ptr<std::FILE, int (*)(std::FILE*)> open_input_file(const std::string& path, std::uintmax_t max_bytes,
                                                                const std::string& what) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    if (error == ENOENT) throw InputError(path, 0, "missing file: no " + what + " at this path");
    throw InputError(path, 0, "cannot open the " + what + ": " + std::strerror(error));
  }
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    const bool folder = S_ISDIR(info.st_mode);
    ::close(fd);
    throw InputError(path, 0,
                     folder ? "is a directory; expected a " + what
                            : "is not a regular file (a FIFO, a device or a socket); expected a " + what);
  }
  if (static_cast<std::uintmax_t>(info.st_size) > max_bytes) {
    ::close(fd);
    throw InputError(path, 0,
                     "is " + std::to_string(info.st_size) + " bytes; a " + what + " may hold at most " +
                         size_text(max_bytes));
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::FILE* file = ::fdopen(fd, "rb");
  if (!file) {
    ::close(fd);
    throw InputError(path, 0, "cannot open the " + what + ": " + std::strerror(errno));
  }
  return {file, &std::fclose};
}

std::string read_input_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what) {
  auto file = open_input_file(path, max_bytes, what);
  std::string text;
  char block[65536];
  while (true) {
    const std::size_t got = std::fread(block, 1, sizeof block, file.get());
    text.append(block, got);
    if (text.size() > max_bytes)
      throw InputError(path, 0, "grew past " + size_text(max_bytes) + " while read; a " + what +
                                    " may hold at most " + size_text(max_bytes));
    if (got < sizeof block) break;
  }
  if (std::ferror(file.get())) throw InputError(path, 0, "cannot read the " + what + ": " + std::strerror(errno));
  return text;
}

CsvLines::CsvLines(const std::string& path, std::uintmax_t max_bytes, const std::string& what,
                   std::string header_text)
    : path_(path), what_(what), header_text_(std::move(header_text)), file_(open_input_file(path, max_bytes, what)) {
  buffer_.resize(1 << 16);  // grows (doubling) for longer lines
}

std::string_view CsvLines::header() {
  std::string_view line;
  if (!next_content(line))
    throw InputError(path_, line_ == 0 ? 1 : line_,
                     "the file is empty (nothing but blank or '#' lines); expected the header " + header_text_ +
                         " and one row per line");
  header_line_ = line_;
  return line;
}

bool CsvLines::next_row(std::string_view& row) {
  if (next_content(row)) {
    ++rows_;
    return true;
  }
  if (rows_ == 0)
    throw InputError(path_, header_line_, "no rows after the header; expected at least one row under " + header_text_);
  return false;
}

bool CsvLines::next_content(std::string_view& line) {
  std::string_view raw;
  while (next_raw(raw)) {
    ++line_;
    if (line_ == 1 && raw.substr(0, 3) == "\xEF\xBB\xBF") raw.remove_prefix(3);  // UTF-8 BOM
    line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    return true;
  }
  return false;
}

// The next line without its '\n'; false at the end of the file.
bool CsvLines::next_raw(std::string_view& line) {
  while (true) {
    const char* first = buffer_.data() + begin_;
    const void* newline = std::memchr(first, '\n', end_ - begin_);
    if (newline) {
      const std::size_t length = static_cast<const char*>(newline) - first;
      line = std::string_view(first, length);
      begin_ += length + 1;
      return true;
    }
    if (at_end_) {
      if (begin_ == end_) return false;
      line = std::string_view(first, end_ - begin_);  // last line, without a final newline
      begin_ = end_;
      return true;
    }
    // Keep the partial line, make room (doubling for very long lines), read more.
    std::memmove(buffer_.data(), first, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
    if (end_ == buffer_.size()) buffer_.resize(2 * buffer_.size());
    const std::size_t got = std::fread(buffer_.data() + end_, 1, buffer_.size() - end_, file_.get());
    if (got == 0) {
      if (std::ferror(file_.get()))
        throw InputError(path_, line_, "cannot read the " + what_ + ": " + std::strerror(errno));
      at_end_ = true;
    }
    end_ += got;
  }
}

std::vector<std::string_view> split_csv_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  while (true) {
    const auto comma = line.find(',');
    fields.push_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) return fields;
    line.remove_prefix(comma + 1);
  }
}

}  // namespace demcrete
