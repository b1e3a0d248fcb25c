// The two point-cache formats that Blender's Mesh Cache modifier (and 3ds Max,
// Cinema 4D, Houdini, LightWave) reads, as bytes:
//   PC2: little-endian. "POINTCACHE2\0" (12 bytes), int32 version 1, int32
//        points, float32 start frame, float32 sample rate (frames between
//        samples), int32 samples; then float32 x y z per point per sample.
//   MDD: big-endian. int32 frames, int32 points, float32 time (seconds) per
//        frame; then float32 x y z per point per frame.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace volskin {

enum class PointCacheKind { Pc2, Mdd };

/// The header of a cache of `points` points and `times.size()` frames, the
/// first of which is frame `first_frame` of the clip's grid (PC2's start
/// frame; MDD keeps the times).
std::string point_cache_header(PointCacheKind kind, uint32_t points, const std::vector<double>& times,
                               size_t first_frame);

/// Bytes of one frame: 12 per point.
inline uint64_t point_cache_frame_bytes(uint32_t points) { return uint64_t(points) * 12; }

/// Frame `points` x 3 float32 in the format's byte order, into `out`: the
/// positions of `vertices` (indices into `positions`, 3 doubles a vertex).
void encode_point_cache_frame(PointCacheKind kind, const double* positions, const std::vector<uint32_t>& vertices,
                              std::string& out);

/// A cache read back (tests; what a DCC reads).
struct PointCache {
  uint32_t points = 0;
  float start_frame = 0, sample_rate = 0;  // PC2
  std::vector<float> times;                // MDD
  std::vector<std::vector<float>> frames;  // 3 floats a point
};

/// Parses `bytes` (the file `path`, for messages). Throws InputError naming
/// the file when it is not a whole cache of that kind.
PointCache parse_point_cache(PointCacheKind kind, const std::string& bytes, const std::string& path);

}  // namespace volskin
