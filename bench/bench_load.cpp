// Load time of glTF files, and how much of it is volskin's own JSON parse and
// checks (the first of the two parses: tinygltf then parses the text again,
// see ARCHITECTURE.md, "The glTF seam").
//
//   volskin_bench_load [--repeat N] FILE...
#include <cstdio>
#include <cstring>
#include <string>

#include "bench_util.h"
#include "core/file_util.h"
#include "gltf/diagnose.h"
#include "gltf/json_check.h"
#include "gltf/json_parse.h"
#include "volskin/gltf.h"

namespace {

// The JSON text of a .gltf, or the JSON chunk of a .glb.
std::string json_text(const std::string& path, const std::string& bytes, bool& binary, size_t& bin_size) {
  binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  size_t at = 0, size = bytes.size();
  bin_size = 0;
  if (binary) volskin::check_glb_container(path, bytes, at, size, bin_size);
  return bytes.substr(at, size);
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 20, first = 1;
  if (argc > 2 && std::string(argv[1]) == "--repeat") repeat = std::stoi(argv[2]), first = 3;
  std::printf("%-40s %12s %12s %12s\n", "file", "load ms", "own parse ms", "share");
  for (int a = first; a < argc; ++a) {
    const std::string path = argv[a];
    const std::string bytes = volskin::read_file(path);
    std::vector<double> load, own;
    for (int r = 0; r < repeat; ++r) {
      double t0 = bench::thread_cpu_seconds();
      const volskin::Character ch = volskin::load_character_from_memory(bytes, path);
      load.push_back(bench::thread_cpu_seconds() - t0);
      t0 = bench::thread_cpu_seconds();
      bool binary;
      size_t bin_size;
      const std::string text = json_text(path, bytes, binary, bin_size);
      const nlohmann::json doc = volskin::parse_gltf_json(path, text.data(), text.size());
      volskin::check_gltf_structure(path, doc);
      volskin::check_sources(path, doc, binary, bin_size);
      own.push_back(bench::thread_cpu_seconds() - t0);
    }
    const double l = bench::median_of(load) * 1e3, o = bench::median_of(own) * 1e3;
    std::printf("%-40s %12.3f %12.3f %11.0f%%\n", path.substr(path.rfind('/') + 1).c_str(), l, o, 100 * o / l);
  }
  return 0;
}
