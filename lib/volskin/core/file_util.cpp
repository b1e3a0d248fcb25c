#include "core/file_util.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "volskin/errors.h"

namespace fs = std::filesystem;

namespace volskin {

void write_file_atomic(const std::string& path, const std::string& data) {
  const fs::path target(path);
  const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw OutputError(path + ": cannot write: " + std::strerror(errno));
  const size_t written = data.empty() ? 0 : std::fwrite(data.data(), 1, data.size(), f);
  const int err_write = written == data.size() ? 0 : errno;
  const int closed = std::fclose(f);
  const int err = err_write ? err_write : (closed ? errno : 0);
  if (err || written != data.size()) {
    std::remove(tmp.c_str());
    throw OutputError(path + ": cannot write: " + std::strerror(err ? err : EIO));
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw OutputError(path + ": cannot write: " + std::strerror(e));
  }
}

namespace {

std::string kind_problem(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory, not a file";
  if (S_ISFIFO(mode)) return "is a FIFO (named pipe), not a regular file";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "is a device, not a regular file";
  if (S_ISSOCK(mode)) return "is a socket, not a regular file";
  return "is not a regular file";
}

std::string size_problem(uint64_t size) {
  return "is " + std::to_string(size) + " bytes, more than volskin reads (" + std::to_string(kMaxInputFileBytes) +
         " bytes, 2 GiB)";
}

}  // namespace

std::string input_file_problem(const std::string& path, uint64_t& size) {
  struct stat st;
  size = 0;
  if (::stat(path.c_str(), &st) != 0) return errno == ENOENT ? "does not exist" : std::string("cannot open: ") + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return kind_problem(st.st_mode);
  size = uint64_t(st.st_size);
  return size > kMaxInputFileBytes ? size_problem(size) : "";
}

std::string read_file(const std::string& path) { return read_file_head(path, SIZE_MAX); }

std::string read_file_head(const std::string& path, size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO without a writer would otherwise wait forever;
  // the kind of file is checked on the descriptor, so a file swapped after a
  // stat() cannot slip through.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  struct stat st;
  std::string problem;
  if (::fstat(fd, &st) != 0) problem = std::string("cannot read: ") + std::strerror(errno);
  else if (!S_ISREG(st.st_mode)) problem = kind_problem(st.st_mode);
  else if (uint64_t(st.st_size) > kMaxInputFileBytes) problem = size_problem(uint64_t(st.st_size));
  if (!problem.empty()) {
    ::close(fd);
    throw InputError(path, "", problem);
  }
  // The size fstat gave: a file that grows meanwhile is read as it was.
  std::string s(std::min(size_t(st.st_size), max_bytes), '\0');
  size_t have = 0;
  while (have < s.size()) {
    const ssize_t n = ::read(fd, s.data() + have, s.size() - have);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw InputError(path, "", std::string("cannot read: ") + std::strerror(e));
    }
    if (n == 0) break;
    have += size_t(n);
  }
  ::close(fd);
  s.resize(have);
  return s;
}

bool strictly_under(const std::filesystem::path& root, const std::filesystem::path& p) {
  std::error_code ec;
  const std::filesystem::path r = std::filesystem::weakly_canonical(root, ec);
  if (ec) return false;
  const std::filesystem::path q = std::filesystem::weakly_canonical(p, ec);
  if (ec) return false;
  const std::filesystem::path rel = q.lexically_relative(r);
  return !rel.empty() && *rel.begin() != ".." && rel != ".";
}

}  // namespace volskin
