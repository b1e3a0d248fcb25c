#include "formats/pc2mdd/point_cache_format.h"

#include <cstring>

#include "volskin/errors.h"

namespace volskin {
namespace {

// 4 bytes of `v` in the kind's order: little for PC2, big for MDD.
template <class T>
void put_word(PointCacheKind kind, std::string& out, T v) {
  static_assert(sizeof(T) == 4);
  uint32_t u;
  std::memcpy(&u, &v, 4);
  const bool big = kind == PointCacheKind::Mdd;
  for (int i = 0; i < 4; ++i) out += char(uint8_t(u >> (big ? 24 - 8 * i : 8 * i)));
}

template <class T>
T get_word(PointCacheKind kind, const std::string& in, size_t at) {
  const bool big = kind == PointCacheKind::Mdd;
  uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u |= uint32_t(uint8_t(in[at + size_t(i)])) << (big ? 24 - 8 * i : 8 * i);
  T v;
  std::memcpy(&v, &u, 4);
  return v;
}

constexpr char kPc2Magic[12] = {'P', 'O', 'I', 'N', 'T', 'C', 'A', 'C', 'H', 'E', '2', '\0'};

}  // namespace

std::string point_cache_header(PointCacheKind kind, uint32_t points, const std::vector<double>& times,
                               size_t first_frame) {
  std::string h;
  if (kind == PointCacheKind::Pc2) {
    h.assign(kPc2Magic, sizeof kPc2Magic);
    put_word(kind, h, int32_t(1));
    put_word(kind, h, int32_t(points));
    put_word(kind, h, float(first_frame));
    put_word(kind, h, 1.0f);  // one frame of the bake's rate between samples
    put_word(kind, h, int32_t(times.size()));
    return h;
  }
  put_word(kind, h, int32_t(times.size()));
  put_word(kind, h, int32_t(points));
  for (double t : times) put_word(kind, h, float(t));
  return h;
}

void encode_point_cache_frame(PointCacheKind kind, const double* positions, const std::vector<uint32_t>& vertices,
                              std::string& out) {
  out.clear();
  out.reserve(vertices.size() * 12);
  for (uint32_t v : vertices)
    for (int c = 0; c < 3; ++c) put_word(kind, out, float(positions[size_t(v) * 3 + size_t(c)]));
}

PointCache parse_point_cache(PointCacheKind kind, const std::string& in, const std::string& path) {
  const bool pc2 = kind == PointCacheKind::Pc2;
  auto fail = [&](const std::string& problem) { return InputError(path, "", problem); };
  PointCache c;
  size_t at = 0, frames = 0;
  if (pc2) {
    if (in.size() < 32 || in.compare(0, 12, std::string(kPc2Magic, 12)) != 0)
      throw fail("not a PC2 point cache (no POINTCACHE2 header)");
    if (get_word<int32_t>(kind, in, 12) != 1) throw fail("PC2 version is not 1");
    c.points = uint32_t(get_word<int32_t>(kind, in, 16));
    c.start_frame = get_word<float>(kind, in, 20), c.sample_rate = get_word<float>(kind, in, 24);
    frames = uint32_t(get_word<int32_t>(kind, in, 28));
    at = 32;
  } else {
    if (in.size() < 8) throw fail("not an MDD point cache (shorter than its header)");
    frames = uint32_t(get_word<int32_t>(kind, in, 0)), c.points = uint32_t(get_word<int32_t>(kind, in, 4));
    at = 8;
    if (frames > (in.size() - at) / 4) throw fail("MDD header counts more frame times than the file holds");
    for (size_t k = 0; k < frames; ++k, at += 4) c.times.push_back(get_word<float>(kind, in, at));
  }
  const uint64_t frame_bytes = point_cache_frame_bytes(c.points);
  if (frame_bytes == 0 || (in.size() - at) != frames * frame_bytes)
    throw fail("holds " + std::to_string(in.size() - at) + " bytes of frames, not " + std::to_string(frames) +
               " frames of " + std::to_string(c.points) + " points");
  c.frames.resize(frames);
  for (auto& f : c.frames)
    for (uint32_t i = 0; i < c.points * 3; ++i, at += 4) f.push_back(get_word<float>(kind, in, at));
  return c;
}

}  // namespace volskin
