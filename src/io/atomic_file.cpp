#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace demcrete {

namespace fs = std::filesystem;

namespace {

void sync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  const int status = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  if (status != 0 && saved != EINVAL) throw std::runtime_error("cannot sync " + path + ": " + std::strerror(saved));
}

}  // namespace

std::string temporary_path(const std::string& path) {
  const fs::path p(path);
  std::string name(1, '.');  // appended, not "." + ...: GCC 12's -Wrestrict misfires on that
  name += p.filename().string();
  name += ".tmp";
  return (p.parent_path() / name).string();
}

void commit_file(const std::string& temporary, const std::string& path, Durability durability) {
  if (durability == Durability::Synced) sync_path(temporary, O_RDONLY);
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + temporary + " to " + path + ": " + std::strerror(errno));
  if (durability != Durability::Synced) return;
  std::string folder = fs::path(path).parent_path().string();
  if (folder.empty()) folder.assign(1, '.');
  sync_path(folder, O_RDONLY | O_DIRECTORY);
}

void write_file_atomically(const std::string& path, const std::function<void(const std::string& temporary)>& write,
                           Durability durability) {
  const std::string temporary = temporary_path(path);
  write(temporary);
  commit_file(temporary, path, durability);
}

void write_text_atomically(const std::string& path, const std::string& text) {
  write_file_atomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + temporary);
  });
}

void remove_stale_temporaries(const std::string& folder) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 5 && name.front() == '.' && name.ends_with(".tmp") && e.is_regular_file(ec)) fs::remove(e.path(), ec);
  }
}

}  // namespace demcrete
