#include "output/bake_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "volskin/errors.h"

namespace fs = std::filesystem;

namespace volskin {

std::string frame_file_name(size_t k, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "frame_%04zu.%s", k, ext);
  return buf;
}

bool parse_frame_file_name(const std::string& name, size_t& k, std::initializer_list<const char*> extensions) {
  if (name.rfind("frame_", 0) != 0) return false;
  const size_t dot = name.find('.', 6);
  if (dot == std::string::npos || dot == 6) return false;
  bool known = false;
  for (const char* ext : extensions) known |= name.compare(dot, std::string::npos, ext) == 0;
  if (!known) return false;
  for (size_t i = 6; i < dot; ++i)
    if (name[i] < '0' || name[i] > '9') return false;
  if (dot - 6 > 12) return false;  // beyond any frame count a bake writes
  k = std::stoul(name.substr(6, dot - 6));
  return true;
}

std::map<size_t, std::string> list_frame_files(const std::string& dir, std::initializer_list<const char*> extensions) {
  std::map<size_t, std::string> frames;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    size_t k = 0;
    const std::string name = e.path().filename().string();
    if (!parse_frame_file_name(name, k, extensions)) continue;
    // A frame entry that is a folder, FIFO or device is not skipped: the
    // folder would then look like a bake with that frame missing.
    std::error_code st;
    if (!fs::is_regular_file(e.path(), st))
      throw InputError(e.path().string(), "", "is not a regular file (a frame file is expected here)");
    if (frames.count(k))
      throw InputError(dir, "", "two frame files for frame " + std::to_string(k) + " (" + name + " and " +
                                    fs::path(frames[k]).filename().string() + ")");
    frames[k] = e.path().string();
  }
  if (ec) throw InputError(dir, "", "cannot read folder: " + ec.message());
  return frames;
}

OutputDirLock::OutputDirLock(const std::string& dir) : path_((fs::path(dir) / kLockFileName).string()) {
  for (;;) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw OutputError(dir + ": cannot create the lock file " + kLockFileName + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      char pid[32] = {0};
      const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
      ::close(fd_);
      fd_ = -1;
      if (e == EWOULDBLOCK)
        throw OutputError(dir + ": is being written by another volskin" +
                          (n > 0 ? " (pid " + std::string(pid, size_t(n)) + ")" : std::string()));
      throw OutputError(dir + ": cannot lock " + kLockFileName + ": " + std::strerror(e));
    }
    // Locked: but the holder before us may have removed the name meanwhile.
    struct stat held, named;
    if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino)
      break;
    ::close(fd_);
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != ssize_t(pid.size())) {
    // The lock holds without the pid; only the message of a second bake is poorer.
  }
}

OutputDirLock::~OutputDirLock() {
  ::unlink(path_.c_str());  // while still locked: see the class comment
  ::close(fd_);
}

std::unique_ptr<OutputDirLock> prepare_output_dir(const std::string& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw OutputError(dir + ": exists and is not a folder");
  if (!fs::exists(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec) throw OutputError(dir + ": cannot create folder: " + ec.message());
  }
  auto lock = std::make_unique<OutputDirLock>(dir);
  bool empty = true;
  for (const auto& e : fs::directory_iterator(dir, ec)) empty &= e.path().filename() == kLockFileName;
  if (ec) throw OutputError(dir + ": cannot read folder: " + ec.message());
  if (!empty && !force) throw OutputError(dir + ": folder is not empty; use --force to write into it");
  if (!empty) {
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string name = e.path().filename().string();
      const bool frame = name.rfind("frame_", 0) == 0;
      const bool temp = name.size() > 1 && name[0] == '.' && name.find(".tmp") != std::string::npos;
      bool vat = false;
      for (const char* f : {kVatPositionsFileName, kVatNormalsFileName, kVatMeshFileName, kVatDescriptionFileName})
        vat |= name == f;
      const bool materials = name == "materials.mtl" || name.rfind("texture_", 0) == 0;  // OBJ frames' (obj_materials.h)
      if ((frame || temp || vat || materials) && e.is_regular_file()) fs::remove(e.path(), ec);
    }
  }
  return lock;
}

}  // namespace volskin
