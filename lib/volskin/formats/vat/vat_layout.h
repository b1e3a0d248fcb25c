// Vertex animation textures (VAT): the layout maths, the encoding of a frame
// into texel rows, what an engine decodes from them, and vat.json. No I/O
// here: vat_writer.h streams the rows into OpenEXR files.
//
// Layout (README.md, "Vertex animation textures"). N vertices (glTF vertex order, seam copies
// included), frames k = 0..K (K + 1 of them), W = min(N, max width) texels a
// row, R = ceil(N / W) rows a frame. Vertex i of frame k is the texel at
// column c = i mod W, row r = k * R + floor(i / W), row 0 being the first
// scanline in the file (the top, where glTF's v = 0 is). Frame k is the band
// of rows k*R .. k*R + R - 1 ("frame-major bands"). The mesh's TEXCOORD_1 of
// vertex i is ((c + 0.5) / W, (floor(i / W) + 0.5) / H): the texel centre in
// frame 0; frame k is read at v + k * R / H. The power-of-two option pads W
// and H; the pad texels are unused.
//
// Texels: RGB = the frame's position minus the rest position (offset
// encoding) or the position itself (absolute), A = 1. Unused texels (the
// end of each band's last row when N is not a multiple of W, the columns
// beyond N when padding widens a one-row band, and the padding rows after
// the last band) are (0, 0, 0, 0): A = 0 marks "no vertex here", and RGB = 0
// moves nothing.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "output/bake_folder.h"
#include "formats/vat/exr_stream.h"
#include "volskin/frame_sink.h"  // VatEncoding, VatOptions

namespace volskin {

const char* to_string(VatEncoding e);  // "offset" / "absolute"

struct VatLayoutOptions {
  uint32_t max_width = 4096;  // texels per row at most
  bool power_of_two = false;  // pad W and H to powers of two
};

struct VatTexel {
  uint32_t column = 0, row = 0;
};

struct VatLayout {
  uint32_t vertices = 0;        // N
  uint32_t frames = 0;          // K + 1: frames k = 0..K
  uint32_t width = 0;           // W (padded when power_of_two)
  uint32_t rows_per_frame = 0;  // R = ceil(N / W)
  uint32_t used_height = 0;     // frames * R: rows that hold frames
  uint32_t height = 0;          // H: used_height, or the next power of two

  /// Texel of `vertex` (< N) in `frame` (< frames).
  VatTexel texel(uint32_t vertex, uint32_t frame) const {
    return {vertex % width, frame * rows_per_frame + vertex / width};
  }
  /// TEXCOORD_1 of `vertex`: u = (c + 0.5) / W, v = (floor(i / W) + 0.5) / H,
  /// computed in double and rounded once to float (glTF stores float32).
  void uv(uint32_t vertex, float& u, float& v) const;
  /// The texel a shader fetches for TEXCOORD_1 (u, v) in `frame`, computed
  /// as the README's shaders do, in float32: (int(u * W), int(v * H) + frame * R).
  VatTexel texel_from_uv(float u, float v, uint32_t frame) const {
    return {uint32_t(int32_t(u * float(width))), uint32_t(int32_t(v * float(height))) + frame * rows_per_frame};
  }
  /// What a shader adds to TEXCOORD_1.v to read frame k: k * R / H.
  double frame_v_offset(uint32_t frame) const { return double(frame) * rows_per_frame / height; }
  /// Texels in one frame's band: W * R (multiply by 4 for floats).
  size_t band_texels() const { return size_t(width) * rows_per_frame; }
};

/// Layout of `vertices` vertices over `frames` frames. W = min(N, max_width);
/// with power_of_two, W = the next power of two of that, or the largest power
/// of two <= max_width when that is smaller, and H = the next power of two of
/// frames * R. Throws OptionError ("vat.max_width") when max_width is 0,
/// InputError (no file named) when there are no vertices or the texture would
/// be over 2^30 rows (OpenEXR's limit); InternalError when frames is 0.
VatLayout make_vat_layout(uint32_t vertices, uint32_t frames, const VatLayoutOptions& options = {});

/// The texture height that every current GPU and engine accepts.
constexpr uint32_t kVatPortableHeight = 8192;

/// How many frames fit in `max_height` rows: floor(max_height / R) (the same
/// with power_of_two, as frames * R <= max_height pads to <= max_height when
/// max_height is a power of two).
uint32_t vat_frames_fitting(const VatLayout& layout, uint32_t max_height = kVatPortableHeight);

/// Empty when H <= 8192. Otherwise a warning naming H, the limit, and how
/// many frames (and seconds at `fps`) fit.
std::string vat_height_warning(const VatLayout& layout, double fps);

/// Per-axis range of the values stored in used texels (after rounding to the
/// stored precision). min > max while nothing was stored.
struct VatRange {
  double min[3] = {INFINITY, INFINITY, INFINITY};
  double max[3] = {-INFINITY, -INFINITY, -INFINITY};
  void add(const double v[3]) {
    for (int a = 0; a < 3; ++a) {
      if (v[a] < min[a]) min[a] = v[a];
      if (v[a] > max[a]) max[a] = v[a];
    }
  }
};

/// x rounded to the nearest value of `precision` (ties to even), correctly
/// from the double (no double rounding through float). Half overflows to
/// +-infinity for |x| >= 65520.
double round_to_precision(double x, ExrPrecision precision);

/// The bound on |round_to_precision(x) - x| stated in vat.json and the README:
/// half: max(2^-11 |x|, 2^-25) (2^-25 = half the spacing of half's
/// subnormals, below 2^-14); float: max(2^-24 |x|, 2^-150).
double vat_texel_error_bound(double x, ExrPrecision precision);

/// How far the stored positions are from the positions given, over the
/// frames seen: what vat.json's "error" block reports.
struct VatErrorStats {
  double max_texel_error = 0;    // largest |stored - exact| of a texel component (exact: the double offset or position)
  double texel_error_bound = 0;  // the stated bound at the largest stored magnitude of a frame
  double max_decoded_error = 0;  // largest |decoded - position|, decoded as a float32 shader does
  void merge(const VatErrorStats& o) {
    if (o.max_texel_error > max_texel_error) max_texel_error = o.max_texel_error;
    if (o.texel_error_bound > texel_error_bound) texel_error_bound = o.texel_error_bound;
    if (o.max_decoded_error > max_decoded_error) max_decoded_error = o.max_decoded_error;
  }
};

/// Encodes frames into texel bands and keeps what vat.json reports. Reuse
/// one per texture; frames may come in any order, but the writer needs them
/// in order 0..K.
class VatEncoder {
public:
  /// `rest_positions`: 3 * N doubles, glTF order. They are rounded to
  /// float32 here, as mesh.glb stores them, and offsets are taken from the
  /// rounded values: what an engine adds the texel to. The rest mesh's
  /// bounding-box diagonal sets the precision warnings (see encode_positions).
  VatEncoder(const VatLayout& layout, const double* rest_positions, VatEncoding encoding, ExrPrecision precision);

  /// Fills `band` (layout.band_texels() * 4 floats) with frame `frame`'s
  /// positions (3 * N doubles, glTF order): RGB rounded to the stored
  /// precision (so the writer's conversion is exact), A = 1; unused texels 0.
  /// Throws OutputError, naming vertex, frame and axis, when a position is
  /// not finite, when a value rounds to infinity in half (|v| >= 65520), or
  /// when the texel error bound at the largest stored magnitude exceeds the
  /// rest mesh's bounding-box diagonal (the texture would be noise: e.g. a
  /// character 10 km from the origin, absolute, in half). Adds one warning
  /// when that bound exceeds 0.1 % of the diagonal.
  ///
  /// Encoding what reconstruct() returned gives texels that decode to it
  /// again (rounding to nearest: the texel nearest to decoded - rest is no
  /// farther than the one that produced it), so a sink may measure the
  /// reconstruction and encode it later.
  void encode_positions(uint32_t frame, const double* positions, float* band);

  /// What an engine reconstructs from the texels of `positions` (3 * N
  /// doubles): into `out` (3 * N, may be `positions`), rest + texel added
  /// in float32 (Offset) or the texel (Absolute). Adds this frame's errors
  /// to `stats`. Const and safe from several threads at once. Throws
  /// OutputError (naming vertex and axis, not the frame) for a position that
  /// is not finite or a half overflow, as encode_positions.
  void reconstruct(const double* positions, double* out, VatErrorStats& stats) const;

  /// The same for unit normals (3 * N doubles): RGB = the normal as given,
  /// rounded, A = 1. Throws OutputError when a component is not finite.
  void encode_normals(uint32_t frame, const double* normals, float* band);

  const VatLayout& layout() const { return layout_; }
  VatEncoding encoding() const { return encoding_; }
  ExrPrecision precision() const { return precision_; }
  /// The rest positions as mesh.glb stores them (3 * N floats).
  const std::vector<float>& rest_float32() const { return rest_; }
  const VatRange& position_range() const { return positions_; }
  const VatRange& normal_range() const { return normals_; }
  /// Over all encoded frames, against the positions encode_positions got.
  const VatErrorStats& errors() const { return errors_; }
  double max_texel_error() const { return errors_.max_texel_error; }
  double texel_error_bound() const { return errors_.texel_error_bound; }
  double max_decoded_error() const { return errors_.max_decoded_error; }
  double rest_diagonal() const { return diagonal_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

private:
  // Component `a` of vertex `i` as stored; throws OutputError for a
  // non-finite position or a half overflow (`frame` < 0: not named).
  double stored_value(const double* positions, size_t i, int a, int64_t frame) const;
  // What the shader makes of stored value `s` for that component; adds the
  // errors against the exact position `p` to `e`.
  double decoded_value(size_t i, int a, double p, double s, VatErrorStats& e) const;

  VatLayout layout_;
  VatEncoding encoding_;
  ExrPrecision precision_;
  std::vector<float> rest_;
  double diagonal_ = 0;
  VatRange positions_, normals_;
  VatErrorStats errors_;
  bool warned_ = false;
  std::vector<std::string> warnings_;
};

/// What an engine's vertex shader computes for frame `frame` from the image
/// (width * height * 4 floats, row 0 = first scanline, as read_exr_rgba
/// gives it): out = rest + texel.rgb in float32 for Offset (`rest_float32`:
/// 3 * N floats, mesh.glb's positions), texel.rgb for Absolute. `out`: 3 * N.
void vat_decode_frame(const VatLayout& layout, const float* image_rgba, uint32_t frame, VatEncoding encoding,
                      const float* rest_float32, float* out);

/// What vat.json says beyond the layout and the encoder's statistics.
struct VatClipInfo {
  std::string clip_name;       // empty: the bind pose or an unnamed clip
  double fps = 30;
  double start_time = 0;       // seconds: the time of frame 0
  double end_time = 0;         // seconds: the time of frame K (the clip's end when the grid is clamped to it)
  bool normals = false;        // normals.exr written
  std::string positions_file = kVatPositionsFileName, normals_file = kVatNormalsFileName, mesh_file = kVatMeshFileName;
};

/// vat.json (README.md lists every key): volskin's own description, then
/// the keys Houdini's Labs VAT 3.0 soft-body material and Unreal's
/// AnimToTexture (vertex mode) read, where they map (docs/VAT.md). `errors`:
/// what the "error" block reports (encoder.errors(), or the statistics of
/// reconstruct() against the bake's own positions). Ends with a newline.
std::string vat_json(const VatEncoder& encoder, const VatClipInfo& clip, const VatErrorStats& errors);

}  // namespace volskin
