// The HTML report's building blocks: escaping, base64 float32 blocks, tables,
// and the page around them (styles, the inlined three.js and the viewer).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace volskin {

/// `text` with & < > " escaped.
std::string html_escape(const std::string& text);

/// A number for a table cell: `format` (printf) of v, "-" for NaN.
std::string html_number(double v, const char* format = "%.4g");

/// Base64 of `count` floats (little-endian float32, as the browser's Float32Array).
std::string base64_floats(const float* values, size_t count);
/// Base64 of `count` uint32 (little-endian, as the browser's Uint32Array).
std::string base64_uint32(const uint32_t* values, size_t count);

/// A two-column table of (name, value) pairs, escaped.
std::string facts_table(const std::vector<std::pair<std::string, std::string>>& rows);

/// A VAT bake played as an engine would: positions.exr decoded by three.js's
/// EXRLoader and looked up in a vertex shader by each vertex's TEXCOORD_1.
struct VatViewerData {
  std::string exr;                   // positions.exr's bytes
  std::vector<float> rest, uv;       // mesh.glb's POSITION (3 per vertex) and TEXCOORD_1 (2 per vertex)
  uint32_t rows_per_frame = 0;
  bool absolute = false;             // --vat-encoding absolute: the texel is the position
  std::vector<uint32_t> texture_frames;  // per viewer frame: its frame in the texture
};

/// What the 3D viewer shows: frames of two shapes over the same triangles,
/// side by side (bake: plain LBS | corrected) or overlaid (diff: A, B).
struct ViewerData {
  std::string left_label, right_label, colour_label;
  bool overlay = false;
  uint32_t vertices = 0;
  std::vector<uint32_t> triangles;
  std::vector<size_t> frames;             // grid indices of the frames embedded
  std::vector<double> times;
  std::vector<std::vector<float>> left, right;  // per frame, 3 per vertex
  // With a VAT bake: the right pane drawn from the texture by the shader
  // (right still holds the library's decoding of the same texels, for the colours).
  std::unique_ptr<VatViewerData> vat;
  // With a rig bake: the rig file's bytes, played by three.js's GLTFLoader (its
  // skin and morph targets) in the right pane at the frame times its marker records.
  std::string rig_glb;
};

/// The viewer's data as a JSON object (positions in base64 float32).
std::string viewer_json(const ViewerData& data);

/// The whole page: `title`, the sections `before` the viewer (HTML), the viewer
/// (three.js inlined) fed with `viewer` when it has frames, the sections `after`.
std::string html_page(const std::string& title, const std::string& before, const ViewerData& viewer,
                      const std::string& after);

}  // namespace volskin
