#include "output/bake_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "volskin/errors.h"

namespace fs = std::filesystem;

namespace volskin {

std::string frame_file_name(size_t k, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "frame_%04zu.%s", k, ext);
  return buf;
}

void remove_frame_files(const std::string& dir, const char* ext, size_t first, size_t end) {
  for (size_t k = first; k < end; ++k) std::remove((fs::path(dir) / frame_file_name(k, ext)).string().c_str());
}

bool parse_frame_file_name(const std::string& name, size_t& k, const std::vector<std::string>& extensions) {
  if (name.rfind("frame_", 0) != 0) return false;
  const size_t dot = name.find('.', 6);
  if (dot == std::string::npos || dot == 6) return false;
  bool known = false;
  for (const std::string& ext : extensions) known |= name.compare(dot, std::string::npos, ext) == 0;
  if (!known) return false;
  for (size_t i = 6; i < dot; ++i)
    if (name[i] < '0' || name[i] > '9') return false;
  if (dot - 6 > 12) return false;  // beyond any frame count a bake writes
  k = std::stoul(name.substr(6, dot - 6));
  return true;
}

std::map<size_t, std::string> list_frame_files(const std::string& dir, const std::vector<std::string>& extensions) {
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

namespace {

// The regular files of `dir` (not links), by name, sorted; hidden ones (the
// lock, the record, temporaries) left out: volskin's outputs are never hidden.
std::vector<std::string> plain_files(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    std::error_code st;
    if (name[0] != '.' && fs::symlink_status(e.path(), st).type() == fs::file_type::regular)
      names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool plain_name(const std::string& n) {
  return !n.empty() && n != "." && n != ".." && n.find('/') == std::string::npos && n.find('\0') == std::string::npos;
}

}  // namespace

std::vector<std::string> recorded_files(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  const fs::path record = fs::path(dir) / kBakeRecordFileName;
  if (fs::symlink_status(record, ec).type() != fs::file_type::regular) return names;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(record.string()), nullptr, false);
  } catch (const InputError&) {
    return names;
  }
  if (!j.is_object() || !j.contains("files") || !j["files"].is_array()) return names;
  for (const auto& f : j["files"])
    if (f.is_string() && plain_name(f.get<std::string>())) names.push_back(f.get<std::string>());
  return names;
}

void OutputDirLock::track() {
  before_ = plain_files(dir_);
  tracking_ = true;
}

OutputDirLock::OutputDirLock(const std::string& dir) : dir_(dir), path_((fs::path(dir) / kLockFileName).string()) {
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
  if (tracking_) {
    try {  // the files there now that were not there before, and those recorded earlier still there
      const std::vector<std::string> now = plain_files(dir_), earlier = recorded_files(dir_);
      nlohmann::json files = nlohmann::json::array();
      for (const std::string& n : now)
        if (!std::binary_search(before_.begin(), before_.end(), n) ||
            std::find(earlier.begin(), earlier.end(), n) != earlier.end())
          files.push_back(n);
      const fs::path record = fs::path(dir_) / kBakeRecordFileName;
      std::error_code ec;
      if (files.empty()) fs::remove(record, ec);  // nothing written: the folder as it was
      else write_file_atomic(record.string(), nlohmann::json{{"volskin_bake", 1}, {"files", files}}.dump() + "\n");
    } catch (...) {  // a record not written: a later --force removes less, never more
    }
  }
  ::unlink(path_.c_str());  // while still locked: see the class comment
  ::close(fd_);
}

namespace {

bool is_input(const fs::path& file, const std::vector<std::string>& inputs) {
  for (const std::string& in : inputs)
    if (std::error_code ec; fs::equivalent(file, in, ec)) return true;
  return false;
}

// What --force removes: the files the folder's record lists (not the inputs)
// and volskin's temporaries (".<name>.tmp<pid>").
void remove_earlier_bake(const std::string& dir, const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (const std::string& name : recorded_files(dir)) {
    const fs::path file = fs::path(dir) / name;
    if (fs::symlink_status(file, ec).type() == fs::file_type::regular && !is_input(file, inputs)) fs::remove(file, ec);
  }
  remove_temporaries(dir, inputs);
  fs::remove(fs::path(dir) / kBakeRecordFileName, ec);
}

}  // namespace

void remove_temporaries(const std::string& dir, const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    std::error_code st;
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp") != std::string::npos &&
        fs::symlink_status(e.path(), st).type() == fs::file_type::regular && !is_input(e.path(), inputs))
      fs::remove(e.path(), st);
  }
}

std::unique_ptr<OutputDirLock> prepare_output_dir(const std::string& dir, bool force, const std::vector<std::string>& inputs) {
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
  if (!empty) remove_earlier_bake(dir, inputs);
  lock->track();
  return lock;
}

}  // namespace volskin
