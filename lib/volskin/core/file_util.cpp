#include "core/file_util.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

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

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return s;
}

}  // namespace volskin
