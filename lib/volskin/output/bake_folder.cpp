#include "output/bake_folder.h"

#include <cstdio>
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
    size_t k;
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || !parse_frame_file_name(name, k, extensions)) continue;
    if (frames.count(k))
      throw InputError(dir, "", "two frame files for frame " + std::to_string(k) + " (" + name + " and " +
                                    fs::path(frames[k]).filename().string() + ")");
    frames[k] = e.path().string();
  }
  return frames;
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
        bool vat = false;
        for (const char* f : {kVatPositionsFileName, kVatNormalsFileName, kVatMeshFileName, kVatDescriptionFileName})
          vat |= name == f;
        if ((frame || temp || vat) && e.is_regular_file()) fs::remove(e.path(), ec);
      }
    }
    return;
  }
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir + ": cannot create folder: " + ec.message());
}

}  // namespace volskin
