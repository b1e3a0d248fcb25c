#include "volskin/file_util.h"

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

void prepare_output_dir(const std::string& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw OutputError(dir + ": exists and is not a folder");
    bool empty = fs::is_empty(dir, ec);
    if (ec) throw OutputError(dir + ": cannot read folder: " + ec.message());
    if (!empty && !force)
      throw OutputError(dir + ": folder is not empty; use --force to write into it");
    if (!empty) {
      for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        const bool frame = name.rfind("frame_", 0) == 0;
        const bool temp = name.size() > 1 && name[0] == '.' && name.find(".tmp") != std::string::npos;
        if ((frame || temp) && e.is_regular_file()) fs::remove(e.path(), ec);
      }
    }
    return;
  }
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir + ": cannot create folder: " + ec.message());
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return s;
}

}  // namespace volskin
