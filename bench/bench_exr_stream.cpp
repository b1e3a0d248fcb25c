// Memory of the streaming VAT texture writer: writes a WIDTH x HEIGHT RGBA
// texture BAND rows at a time (one VAT frame's band a call) and prints the
// resident set (now, from /proc/self/statm) and its peak (ru_maxrss) as the
// rows go out. Bounded memory shows as a flat column; an image kept whole
// would be WIDTH * HEIGHT * 8 bytes (half) on top.
// Usage: volskin_bench_exr [WIDTH HEIGHT BAND [half|float [OUT.exr]]]
// Defaults: 4096 30000 2 half /tmp/volskin_bench_exr.exr (removed after).
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "formats/vat/exr_read.h"
#include "formats/vat/exr_stream.h"

using namespace volskin;

namespace {

double resident_mib() {
  std::ifstream statm("/proc/self/statm");
  double pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * double(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double peak_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // KiB on Linux
}

}  // namespace

int main(int argc, char** argv) {
  const int width = argc > 1 ? std::atoi(argv[1]) : 4096;
  const int height = argc > 2 ? std::atoi(argv[2]) : 30000;
  const int band = argc > 3 ? std::atoi(argv[3]) : 2;
  const ExrPrecision precision = argc > 4 && std::strcmp(argv[4], "float") == 0 ? ExrPrecision::Float : ExrPrecision::Half;
  const std::string path = argc > 5 ? argv[5] : "/tmp/volskin_bench_exr.exr";
  if (width < 1 || height < 1 || band < 1) {
    std::fprintf(stderr, "usage: volskin_bench_exr [WIDTH HEIGHT BAND [half|float [OUT.exr]]]\n");
    return 2;
  }
  const double whole = double(width) * height * 4 * (precision == ExrPrecision::Half ? 2 : 4) / (1024.0 * 1024.0);
  std::printf("%d x %d %s RGBA, %d rows a call; the whole image would be %.0f MiB\n", width, height,
              to_string(precision), band, whole);
  std::printf("%10s %14s %12s %10s\n", "rows", "resident MiB", "peak MiB", "seconds");
  std::vector<float> rows(size_t(width) * band * 4);
  const auto start = std::chrono::steady_clock::now();
  const double before = resident_mib();
  std::printf("%10d %14.1f %12.1f %10.2f\n", 0, before, peak_mib(), 0.0);
  ExrStreamWriter out(path, width, height, precision);
  int next_report = height / 10;
  double largest = before;
  for (int row = 0; row < height; row += band) {
    const int n = std::min(band, height - row);
    // Smooth VAT-like offsets (a few centimetres, varying along the row and
    // from frame to frame), A = 1: compressible as real bakes are.
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < width; ++c) {
        float* t = &rows[(size_t(r) * width + c) * 4];
        const float phase = 0.001f * float(c) + 0.01f * float(row + r);
        t[0] = 0.05f * std::sin(phase);
        t[1] = 0.02f * std::cos(1.3f * phase);
        t[2] = 0.01f * std::sin(0.7f * phase + 1.0f);
        t[3] = 1.0f;
      }
    out.write_rows(rows.data(), n);
    if (row % (64 * band) == 0) largest = std::max(largest, resident_mib());
    if (row + n >= next_report || row + n == height) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf("%10d %14.1f %12.1f %10.2f\n", row + n, resident_mib(), peak_mib(), s);
      next_report += height / 10;
    }
  }
  out.finish();
  const ExrInfo info = read_exr_info(path);
  std::printf("written: %s, %d x %d, %s, %s, %ju bytes\n", path.c_str(), info.width, info.height,
              info.half ? "half" : "float", info.compression.c_str(), std::filesystem::file_size(path));
  std::printf("resident memory while writing: at most %.1f MiB above the start (whole image: %.0f MiB); peak %.1f MiB\n",
              largest - before, whole, peak_mib());
  if (argc <= 5) std::filesystem::remove(path);
  return 0;
}
