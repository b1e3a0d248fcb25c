#include "formats/vat/vat_layout.h"

#include <Imath/half.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "volskin/errors.h"

namespace volskin {

const char* to_string(VatEncoding e) { return e == VatEncoding::Offset ? "offset" : "absolute"; }

namespace {

constexpr uint64_t kMaxRows = uint64_t(1) << 30;  // ExrStreamWriter's limit
constexpr double kWarnFraction = 1e-3;            // of the rest diagonal: see encode_positions
const char* const kAxis[3] = {"x", "y", "z"};

uint64_t next_power_of_two(uint64_t x) {
  uint64_t p = 1;
  while (p < x) p <<= 1;
  return p;
}

uint64_t floor_power_of_two(uint64_t x) {
  uint64_t p = 1;
  while (p * 2 <= x) p <<= 1;
  return p;
}

std::string number(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.6g", v);
  return s;
}

// Rounds x to float "to odd": truncates, and sets the last bit when inexact.
// Rounding that float to nearest half then equals rounding x to nearest half
// directly, as float carries more than two bits beyond half's eleven
// (Boldo & Melquiond, "When double rounding is odd", 2005).
float round_to_odd_float(double x) {
  float f = float(x);
  if (double(f) == x || !std::isfinite(f)) return f;
  if (std::fabs(double(f)) > std::fabs(x)) f = std::nextafter(f, 0.0f);  // truncated
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  if ((bits & 1u) == 0) f = std::nextafter(f, x > 0 ? INFINITY : -INFINITY);
  return f;
}

}  // namespace

void VatLayout::uv(uint32_t vertex, float& u, float& v) const {
  u = float((double(vertex % width) + 0.5) / width);
  v = float((double(vertex / width) + 0.5) / height);
}

VatLayout make_vat_layout(uint32_t vertices, uint32_t frames, const VatLayoutOptions& options) {
  if (options.max_width == 0) throw OptionError("vat.max_width", "must be at least 1");
  if (vertices == 0) throw InputError("", "", "no vertices to bake into a vertex animation texture");
  if (frames == 0) throw InternalError("make_vat_layout: no frames");
  VatLayout l;
  l.vertices = vertices;
  l.frames = frames;
  uint64_t w = std::min(vertices, options.max_width);
  if (options.power_of_two) {
    w = next_power_of_two(w);
    if (w > options.max_width) w = floor_power_of_two(options.max_width);
  }
  l.width = uint32_t(w);
  l.rows_per_frame = uint32_t((uint64_t(vertices) + w - 1) / w);
  const uint64_t used = uint64_t(frames) * l.rows_per_frame;
  const uint64_t height = options.power_of_two ? next_power_of_two(used) : used;
  if (height > kMaxRows)
    throw InputError("", "", "the vertex animation texture would be " + std::to_string(height) + " rows high (" +
                                 std::to_string(frames) + " frames of " + std::to_string(l.rows_per_frame) +
                                 " rows); OpenEXR allows " + std::to_string(kMaxRows));
  l.used_height = uint32_t(used);
  l.height = uint32_t(height);
  return l;
}

uint32_t vat_frames_fitting(const VatLayout& layout, uint32_t max_height) {
  return max_height / layout.rows_per_frame;
}

std::string vat_height_warning(const VatLayout& l, double fps) {
  if (l.height <= kVatPortableHeight) return "";
  const uint32_t fit = vat_frames_fitting(l);
  std::string s = "the vertex animation texture is " + std::to_string(l.width) + " x " + std::to_string(l.height) +
                  "; textures over " + std::to_string(kVatPortableHeight) +
                  " rows do not load everywhere (GPU and engine limits). At " + std::to_string(l.rows_per_frame) +
                  " row" + (l.rows_per_frame == 1 ? "" : "s") + " a frame, " + std::to_string(fit) + " of the " +
                  std::to_string(l.frames) + " frames fit";
  if (fps > 0 && fit > 0) s += " (" + number((fit - 1) / fps) + " s at " + number(fps) + " fps)";
  s += ": shorten the clip or lower the frame rate";
  if (l.width < l.vertices) s += ", or allow wider rows (--vat-max-width)";
  return s;
}

double round_to_precision(double x, ExrPrecision precision) {
  if (precision == ExrPrecision::Float) return double(float(x));
  return double(float(Imath::half(round_to_odd_float(x))));
}

double vat_texel_error_bound(double x, ExrPrecision precision) {
  const double a = std::fabs(x);
  if (precision == ExrPrecision::Half) return std::max(std::ldexp(a, -11), std::ldexp(1.0, -25));
  return std::max(std::ldexp(a, -24), std::ldexp(1.0, -150));
}

VatEncoder::VatEncoder(const VatLayout& layout, const double* rest_positions, VatEncoding encoding,
                       ExrPrecision precision)
    : layout_(layout), encoding_(encoding), precision_(precision), rest_(size_t(layout.vertices) * 3) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < rest_.size(); ++i) {
    rest_[i] = float(rest_positions[i]);
    lo[i % 3] = std::min(lo[i % 3], rest_positions[i]);
    hi[i % 3] = std::max(hi[i % 3], rest_positions[i]);
  }
  double d2 = 0;
  for (int a = 0; a < 3; ++a) d2 += (hi[a] - lo[a]) * (hi[a] - lo[a]);
  diagonal_ = std::isfinite(d2) ? std::sqrt(d2) : 0;
}

double VatEncoder::stored_value(const double* positions, size_t i, int a, int64_t frame) const {
  const double p = positions[3 * i + a];
  const bool offset = encoding_ == VatEncoding::Offset;
  const double exact = offset ? p - double(rest_[3 * i + a]) : p;
  const double s = round_to_precision(exact, precision_);
  if (std::isfinite(s)) return s;
  const std::string where = "vertex " + std::to_string(i) + (frame >= 0 ? ", frame " + std::to_string(frame) : "") +
                            ", axis " + kAxis[a] + ": ";
  if (!std::isfinite(p)) throw OutputError(where + "the position is not finite");
  throw OutputError(where + (offset ? "offset " : "position ") + number(exact) +
                    " is beyond half precision's range (65504); store float precision" +
                    (offset ? "" : " or use the offset encoding"));
}

double VatEncoder::decoded_value(size_t i, int a, double p, double s, VatErrorStats& e) const {
  const bool offset = encoding_ == VatEncoding::Offset;
  const double exact = offset ? p - double(rest_[3 * i + a]) : p;
  e.max_texel_error = std::max(e.max_texel_error, std::fabs(s - exact));
  // The shader's reconstruction, in float32 as GPUs do it.
  const double decoded = offset ? double(rest_[3 * i + a] + float(s)) : s;
  e.max_decoded_error = std::max(e.max_decoded_error, std::fabs(decoded - p));
  return decoded;
}

void VatEncoder::reconstruct(const double* positions, double* out, VatErrorStats& stats) const {
  double largest = 0;
  for (size_t i = 0; i < layout_.vertices; ++i)
    for (int a = 0; a < 3; ++a) {
      const double s = stored_value(positions, i, a, -1);
      largest = std::max(largest, std::fabs(s));
      out[3 * i + a] = decoded_value(i, a, positions[3 * i + a], s, stats);
    }
  stats.texel_error_bound = std::max(stats.texel_error_bound, vat_texel_error_bound(largest, precision_));
}

void VatEncoder::encode_positions(uint32_t frame, const double* positions, float* band) {
  const size_t n = layout_.vertices;
  const bool offset = encoding_ == VatEncoding::Offset;
  const char* what = offset ? "offset" : "position";
  double largest = 0;
  for (size_t i = 0; i < n; ++i) {
    double stored[3];
    for (int a = 0; a < 3; ++a) {
      const double s = stored_value(positions, i, a, frame);
      decoded_value(i, a, positions[3 * i + a], s, errors_);
      largest = std::max(largest, std::fabs(s));
      stored[a] = s;
      band[4 * i + a] = float(s);
    }
    band[4 * i + 3] = 1.0f;
    positions_.add(stored);
  }
  std::fill(band + 4 * n, band + 4 * layout_.band_texels(), 0.0f);

  const double bound = vat_texel_error_bound(largest, precision_);
  errors_.texel_error_bound = std::max(errors_.texel_error_bound, bound);
  if (diagonal_ > 0 && bound > diagonal_)
    throw OutputError("frame " + std::to_string(frame) + ": " + what + "s reach " + number(largest) + ", where " +
                      to_string(precision_) + " precision may be off by " + number(bound) +
                      " per texel, more than the rest mesh's size (" + number(diagonal_) +
                      "): the texture would be noise; store float precision" +
                      (offset ? "" : " or use the offset encoding"));
  if (!warned_ && diagonal_ > 0 && bound > kWarnFraction * diagonal_) {
    warned_ = true;
    warnings_.push_back("frame " + std::to_string(frame) + ": " + what + "s reach " + number(largest) + ", where " +
                        to_string(precision_) + " precision may be off by " + number(bound) + " per texel (" +
                        number(100 * bound / diagonal_) + " % of the rest mesh's size " + number(diagonal_) +
                        "); consider float precision" + (offset ? "" : " or the offset encoding"));
  }
}

void VatEncoder::encode_normals(uint32_t frame, const double* normals, float* band) {
  const size_t n = layout_.vertices;
  for (size_t i = 0; i < n; ++i) {
    double stored[3];
    for (int a = 0; a < 3; ++a) {
      const double v = normals[3 * i + a];
      if (!std::isfinite(v))
        throw OutputError("vertex " + std::to_string(i) + ", frame " + std::to_string(frame) + ", axis " + kAxis[a] +
                          ": the normal is not finite");
      stored[a] = round_to_precision(v, precision_);
      band[4 * i + a] = float(stored[a]);
    }
    band[4 * i + 3] = 1.0f;
    normals_.add(stored);
  }
  std::fill(band + 4 * n, band + 4 * layout_.band_texels(), 0.0f);
}

void vat_decode_frame(const VatLayout& layout, const float* image_rgba, uint32_t frame, VatEncoding encoding,
                      const float* rest_float32, float* out) {
  for (uint32_t i = 0; i < layout.vertices; ++i) {
    const VatTexel t = layout.texel(i, frame);
    const float* texel = image_rgba + 4 * (size_t(t.row) * layout.width + t.column);
    for (int a = 0; a < 3; ++a)
      out[3 * size_t(i) + a] = encoding == VatEncoding::Offset ? rest_float32[3 * size_t(i) + a] + texel[a] : texel[a];
  }
}

namespace {

using ojson = nlohmann::ordered_json;

ojson range_json(const VatRange& r) {
  return ojson{{"min", {r.min[0], r.min[1], r.min[2]}}, {"max", {r.max[0], r.max[1], r.max[2]}}};
}

}  // namespace

namespace {

// vat.json's first keys: the clip and the texture's grid.
void add_grid(ojson& j, const VatEncoder& enc, const VatClipInfo& clip) {
  const VatLayout& l = enc.layout();
  j["format"] = "volskin-vat";
  j["version"] = 1;
  j["clip"] = clip.clip_name;
  j["frame_count"] = l.frames;
  j["fps"] = clip.fps;
  j["start_time"] = clip.start_time;
  j["end_time"] = clip.end_time;
  j["vertex_count"] = l.vertices;
  j["width"] = l.width;
  j["height"] = l.height;
  j["rows_per_frame"] = l.rows_per_frame;
  j["used_height"] = l.used_height;
  j["encoding"] = to_string(enc.encoding());
  j["precision"] = to_string(enc.precision());
}

// How an engine finds a vertex's texel and reads it: the files, the UVs, the texel, axes and units.
void add_lookup(ojson& j, const VatClipInfo& clip, bool offset) {
  j["files"] = {{"positions", clip.positions_file},
                {"normals", clip.normals ? ojson(clip.normals_file) : ojson(nullptr)},
                {"mesh", clip.mesh_file}};
  j["uv_set"] = "TEXCOORD_1";
  j["uv"] = {{"u", "(i mod width + 0.5) / width"},
             {"v", "(floor(i / width) + 0.5) / height"},
             {"frame_v_offset", "k * rows_per_frame / height"},
             {"origin", "top left: v = 0 is the first scanline of the file, as in glTF"}};
  j["texel"] = {{"rgb", offset ? "position - rest position (rest as mesh.glb stores it)" : "position"},
                {"a", "1 where a vertex is stored, 0 on unused texels (RGB 0 there)"}};
  j["axes"] = "glTF: +Y up, +Z forward, -X right; right-handed";
  j["units"] = "metre";
}

ojson error_json(bool half, bool offset, const VatErrorStats& errors) {
  return {{"texel_bound", half ? "max(2^-11 |value|, 2^-25) per component (half, round to nearest even)"
                               : "max(2^-24 |value|, 2^-150) per component (float, round to nearest even)"},
          {"max_texel_bound", errors.texel_error_bound},
          {"max_texel_error", errors.max_texel_error},
          {"max_decoded_error", errors.max_decoded_error},
          {"decoded", offset ? "rest + texel, added in float32" : "texel"}};
}

// Keys under the names those tools' materials show. Both add the decoded
// texel to the mesh's own positions, so they only fit the offset encoding.
void add_engine_keys(ojson& j, const VatLayout& l, const VatClipInfo& clip, bool offset) {
  if (!offset) {
    j["houdini_vat3_soft"] = nullptr;
    j["unreal_anim_to_texture_vertex"] = nullptr;
    return;
  }
  j["houdini_vat3_soft"] = {
      {"Frame Count", l.frames},
      {"Houdini FPS", clip.fps},
      {"Position Texture", clip.positions_file},
      {"note",
       "lookup UVs in uv2 (TEXCOORD_1) and frame-major bands match; Bound Min/Max and their layout flags, "
       "the rotation texture and the engine axes do not: see volskin's docs/VAT.md"}};
  j["unreal_anim_to_texture_vertex"] = {
      {"NumFrames", l.frames},
      {"SampleRate", clip.fps},
      {"RowsPerFrame", l.rows_per_frame},
      {"StartFrame", 0},
      {"EndFrame", l.frames - 1},
      {"MinBBox", {0.0, 0.0, 0.0}},
      {"SizeBBox", {1.0, 1.0, 1.0}},
      {"UVChannel", 1},
      {"VertexPositionTexture", clip.positions_file},
      {"note",
       "MinBBox 0 and SizeBBox 1 make its decode (texel * SizeBBox + MinBBox) the identity on these "
       "unnormalised offsets; its normal texture holds (n + 1) / 2, ours n; axes and units differ: see "
       "volskin's docs/VAT.md"}};
}

}  // namespace

std::string vat_json(const VatEncoder& enc, const VatClipInfo& clip, const VatErrorStats& errors) {
  const bool offset = enc.encoding() == VatEncoding::Offset;
  ojson j;
  add_grid(j, enc, clip);
  add_lookup(j, clip, offset);
  j["position_range"] = range_json(enc.position_range());
  j["normal_range"] = clip.normals ? range_json(enc.normal_range()) : ojson(nullptr);
  j["error"] = error_json(enc.precision() == ExrPrecision::Half, offset, errors);
  add_engine_keys(j, enc.layout(), clip, offset);
  return j.dump(2) + "\n";
}

}  // namespace volskin
