// The input files' rules (io/input_file.hpp): regular files under a size limit,
// one CSV rule for every reader, and messages fit for one line (core/error.hpp).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/input_file.hpp"

namespace demcrete {
namespace {

namespace fs = std::filesystem;

struct Folder {
  fs::path path = fs::temp_directory_path() / ("demcrete_input_file_" + std::to_string(::getpid()));
  Folder() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Folder() { fs::remove_all(path); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name, std::ios::binary) << text;
    return (path / name).string();
  }
};

// The message of the InputError `action` throws, or "" (and a failure) if none.
template <class F>
std::string refusal(F action, const std::string& file, long line) {
  try {
    action();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.line(), line) << e.formatted();
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

TEST(InputFile, OnlyRegularFilesUnderTheLimit) {
  Folder folder;
  const std::string fifo = (folder.path / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Refused at once: opening a FIFO without a writer would wait for ever.
  EXPECT_NE(refusal([&] { read_input_file(fifo, 100, "scenario file"); }, fifo, 0).find("not a regular file"),
            std::string::npos);
  EXPECT_NE(refusal([&] { read_input_file("/dev/zero", 100, "scenario file"); }, "/dev/zero", 0).find("not a regular file"),
            std::string::npos);
  const std::string dir = folder.path.string();
  EXPECT_NE(refusal([&] { read_input_file(dir, 100, "scenario file"); }, dir, 0).find("is a directory"), std::string::npos);
  const std::string missing = (folder.path / "missing").string();
  EXPECT_NE(refusal([&] { read_input_file(missing, 100, "scenario file"); }, missing, 0).find("missing file"),
            std::string::npos);
  const std::string big = folder.write("big.toml", std::string(101, '#'));
  EXPECT_NE(refusal([&] { read_input_file(big, 100, "scenario file"); }, big, 0).find("at most 100 bytes"),
            std::string::npos);
  const std::string fits = folder.write("fits.toml", std::string(100, '#'));
  EXPECT_EQ(read_input_file(fits, 100, "scenario file"), std::string(100, '#'));
}

TEST(InputFile, OneCsvRule) {
  Folder folder;
  const std::string path =
      folder.write("a.csv", "\xEF\xBB\xBF# comment\r\n\r\n  a,b  \r\n# between\n1, 2\n\n  3,4\t\n# end");
  CsvLines lines(path, 1000, "test CSV", "a,b");
  EXPECT_EQ(lines.header(), "a,b");
  EXPECT_EQ(lines.header_line(), 3);
  std::vector<std::string> rows;
  std::vector<long> at;
  std::string_view row;
  while (lines.next_row(row)) {
    rows.emplace_back(row);
    at.push_back(lines.line());
  }
  EXPECT_EQ(rows, (std::vector<std::string>{"1, 2", "3,4"}));
  EXPECT_EQ(at, (std::vector<long>{5, 7}));
  EXPECT_EQ(split_csv_fields("1, 2 ,\t3,"), (std::vector<std::string_view>{"1", "2", "3", ""}));

  const std::string header_only = folder.write("h.csv", "# c\na,b\n\n");
  CsvLines only(header_only, 1000, "test CSV", "a,b");
  only.header();
  EXPECT_NE(refusal([&] { only.next_row(row); }, header_only, 2).find("no rows after the header"), std::string::npos);
  const std::string empty = folder.write("e.csv", "# c\n\n");
  CsvLines none(empty, 1000, "test CSV", "a,b");
  EXPECT_NE(refusal([&] { none.header(); }, empty, 2).find("the file is empty"), std::string::npos);
}

TEST(InputFile, MessagesAreOneShortLine) {
  EXPECT_EQ(printable(std::string("a\0b\nc\td\x01", 8)), "a\\0b\\nc\\td\\x01");
  EXPECT_EQ(printable(std::string(300, 'k')), std::string(200, 'k') + "...");
  const std::string cut = quote_input(std::string(100, 'k'));
  EXPECT_EQ(cut.size(), 65u);  // 'kkk...k...'
  EXPECT_EQ(cut.substr(0, 2), "'k");
  EXPECT_EQ(cut.substr(61), "...'");
  const InputError e(std::string("f\nile"), 3, std::string("bad \0 value", 11));
  EXPECT_EQ(e.formatted(), "error: f\\nile:3: bad \\0 value");
  EXPECT_EQ(InputError("--set", 0, "x").formatted(), "error: --set: x");
  EXPECT_EQ(InputError("simulation.duration_s", -1, "x").formatted(), "error: simulation.duration_s: x");
}

}  // namespace
}  // namespace demcrete
