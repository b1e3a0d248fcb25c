// VAT layout maths (W, R, H, texels, TEXCOORD_1, power-of-two padding, the
// height warning), correct rounding to half, and the whole path encode ->
// write -> read -> decode within the stated error bound, at half's range
// edges too.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

#include "output/half_reference.h"
#include "test_support.h"
#include "volskin/errors.h"
#include "core/file_util.h"
#include "formats/vat/exr_read.h"
#include "formats/vat/vat_layout.h"
#include "formats/vat/vat_writer.h"

using namespace volskin;

namespace {

bool power_of_two(uint32_t x) { return x && (x & (x - 1)) == 0; }

// A small "character": n vertices on a helix around `centre`, about 2 units
// across, and frame k's positions: a twist and a lift that grow with k.
std::vector<double> rest_mesh(uint32_t n, double centre_x) {
  std::vector<double> p(size_t(n) * 3);
  for (uint32_t i = 0; i < n; ++i) {
    const double t = double(i) / n;
    p[3 * i] = centre_x + std::cos(17.0 * t);
    p[3 * i + 1] = 2.0 * t;
    p[3 * i + 2] = std::sin(17.0 * t);
  }
  return p;
}

std::vector<double> frame_positions(const std::vector<double>& rest, uint32_t k) {
  std::vector<double> p = rest;
  for (size_t i = 0; i < p.size() / 3; ++i) {
    p[3 * i] += 0.01 * k * std::sin(0.37 * double(i) + k);
    p[3 * i + 1] += 0.03 * k;
    p[3 * i + 2] += 1e-6 * std::cos(double(i)) * k;  // small offsets: half's fine end
  }
  return p;
}

std::vector<double> frame_normals(uint32_t n, uint32_t k) {
  std::vector<double> v(size_t(n) * 3);
  for (uint32_t i = 0; i < n; ++i) {
    const double a = 0.1 * i + 0.2 * k, x = std::cos(a), z = std::sin(a), y = 0.3;
    const double len = std::sqrt(x * x + y * y + z * z);
    v[3 * i] = x / len;
    v[3 * i + 1] = y / len;
    v[3 * i + 2] = z / len;
  }
  return v;
}

}  // namespace

TEST_CASE("vat layout: W, R, H, texels and TEXCOORD_1 for a worked example") {
  const VatLayout l = make_vat_layout(10, 3, VatLayoutOptions{4, false});
  CHECK(l.width == 4);
  CHECK(l.rows_per_frame == 3);
  CHECK(l.used_height == 9);
  CHECK(l.height == 9);
  CHECK(l.band_texels() == 12);
  CHECK(l.texel(9, 2).column == 1);
  CHECK(l.texel(9, 2).row == 8);
  CHECK(l.texel(0, 1).row == 3);
  float u, v;
  l.uv(9, u, v);
  CHECK(u == float(1.5 / 4));
  CHECK(v == float(2.5 / 9));
  CHECK(l.frame_v_offset(2) == doctest::Approx(6.0 / 9));

  const VatLayout wide = make_vat_layout(4097, 2);  // default max width 4096
  CHECK(wide.width == 4096);
  CHECK(wide.rows_per_frame == 2);
  CHECK(wide.height == 4);
  const VatLayout narrow = make_vat_layout(100, 7);
  CHECK(narrow.width == 100);
  CHECK(narrow.rows_per_frame == 1);
  CHECK(narrow.height == 7);
}

TEST_CASE("vat layout: power-of-two padding") {
  const VatLayout a = make_vat_layout(3000, 5, VatLayoutOptions{4096, true});
  CHECK(a.width == 4096);
  CHECK(a.rows_per_frame == 1);
  CHECK(a.height == 8);
  const VatLayout b = make_vat_layout(5000, 5, VatLayoutOptions{4096, true});
  CHECK(b.width == 4096);
  CHECK(b.rows_per_frame == 2);
  CHECK(b.used_height == 10);
  CHECK(b.height == 16);
  const VatLayout c = make_vat_layout(5000, 5, VatLayoutOptions{3000, true});  // 3000 is no power of two
  CHECK(c.width == 2048);
  CHECK(c.rows_per_frame == 3);
  CHECK(c.height == 16);
  const VatLayout d = make_vat_layout(1, 1, VatLayoutOptions{4096, true});
  CHECK(d.width == 1);
  CHECK(d.height == 1);
}

TEST_CASE("vat layout: every (vertex, frame) has its own texel, in its frame's band, read back through the UVs") {
  const uint32_t sizes[] = {1, 2, 7, 64, 100, 1000, 4097, 9000};
  const uint32_t widths[] = {1, 3, 64, 1000, 4096};
  for (const uint32_t n : sizes)
    for (const uint32_t max_width : widths)
      for (const bool pot : {false, true}) {
        const uint32_t frames = 1 + n % 5;
        const VatLayout l = make_vat_layout(n, frames, VatLayoutOptions{max_width, pot});
        CAPTURE(n);
        CAPTURE(max_width);
        CAPTURE(pot);
        CHECK(l.width <= max_width);
        CHECK(uint64_t(l.width) * l.rows_per_frame >= n);
        CHECK(uint64_t(l.width) * (l.rows_per_frame - 1) < n);  // R is the least that holds N
        CHECK(l.used_height == frames * l.rows_per_frame);
        CHECK(l.height >= l.used_height);
        if (pot) {
          CHECK(power_of_two(l.width));
          CHECK(power_of_two(l.height));
          CHECK(l.height < 2 * l.used_height);
        } else {
          CHECK(l.width == std::min(n, max_width));
          CHECK(l.height == l.used_height);
        }
        std::set<uint64_t> seen;
        size_t bad = 0;
        for (uint32_t k = 0; k < frames; ++k)
          for (uint32_t i = 0; i < n; ++i) {
            const VatTexel t = l.texel(i, k);
            if (t.column >= l.width || t.row / l.rows_per_frame != k) ++bad;
            if (!seen.insert(uint64_t(t.row) * l.width + t.column).second) ++bad;
            // What a point-sampling shader reads: UV + frame offset -> texel.
            float u, v;
            l.uv(i, u, v);
            const float vk = v + float(l.frame_v_offset(k));
            if (uint32_t(std::floor(double(u) * l.width)) != t.column ||
                uint32_t(std::floor(double(vk) * l.height)) != t.row)
              ++bad;
          }
        CHECK(bad == 0);
      }
}

TEST_CASE("vat layout: bad sizes are typed errors") {
  CHECK_THROWS_WITH_AS(make_vat_layout(10, 3, VatLayoutOptions{0, false}), doctest::Contains("vat.max_width"),
                       OptionError);
  CHECK_THROWS_AS(make_vat_layout(0, 3), InputError);
  CHECK_THROWS_AS(make_vat_layout(10, 0), InternalError);
  CHECK_THROWS_WITH_AS(make_vat_layout(4096u * 4096u, 300000, VatLayoutOptions{4096, false}),
                       doctest::Contains("rows high"), InputError);
}

TEST_CASE("vat layout: the warning above 8192 rows says how many frames fit") {
  CHECK(vat_height_warning(make_vat_layout(100, 8192), 30).empty());
  const VatLayout one = make_vat_layout(100, 8193);
  CHECK(vat_frames_fitting(one) == 8192);
  const std::string w1 = vat_height_warning(one, 30);
  CHECK(w1.find("100 x 8193") != std::string::npos);
  CHECK(w1.find("8192 of the 8193 frames fit") != std::string::npos);
  CHECK(w1.find("--vat-max-width") == std::string::npos);  // all vertices are in one row already

  const VatLayout three = make_vat_layout(10000, 3000);  // W 4096, R 3, H 9000
  CHECK(three.height == 9000);
  CHECK(vat_frames_fitting(three) == 2730);
  const std::string w3 = vat_height_warning(three, 30);
  CHECK(w3.find("2730 of the 3000 frames fit") != std::string::npos);
  CHECK(w3.find("90.9667 s at 30 fps") != std::string::npos);  // frames 0..2729
  CHECK(w3.find("--vat-max-width") != std::string::npos);
  // Power of two: 2730 * 3 = 8190 rows pad to 8192, still within the limit.
  const VatLayout pot = make_vat_layout(10000, 2730, VatLayoutOptions{4096, true});
  CHECK(pot.height == 8192);
  CHECK(vat_height_warning(pot, 30).empty());
  CHECK_FALSE(vat_height_warning(make_vat_layout(10000, 2731, VatLayoutOptions{4096, true}), 30).empty());
}

TEST_CASE("vat: rounding to half is correct from the double, also where double rounding through float is not") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 16);
  size_t wrong = 0, naive_wrong = 0;
  auto check = [&](double x) {
    const double ours = round_to_precision(x, ExrPrecision::Half), ref = test::nearest_half(x);
    if (!(ours == ref)) ++wrong;
    // Rounding to float first, then to half, can land on a half tie.
    if (!(test::nearest_half(double(float(x))) == ref)) ++naive_wrong;
    if (std::isfinite(ref) && std::fabs(ours - x) > vat_texel_error_bound(x, ExrPrecision::Half)) ++wrong;
  };
  for (int i = 0; i < 200000; ++i) check(std::ldexp(unit(rng), exponent(rng)));
  // Just above the midpoints between neighbouring halves: the hard cases.
  for (uint16_t b = 1; b < 0x7BFF; b += 7) {
    const double lo = test::half_value(b), hi = test::half_value(uint16_t(b + 1)), mid = 0.5 * (lo + hi);
    check(mid + mid * 0x1p-40);
    check(-(mid - mid * 0x1p-40));
    check(mid);
  }
  CHECK(wrong == 0);
  CHECK(naive_wrong > 0);  // the cases above do trip rounding through float
  CHECK(round_to_precision(65519.99, ExrPrecision::Half) == 65504.0);
  CHECK(std::isinf(round_to_precision(65520.0, ExrPrecision::Half)));
  CHECK(round_to_precision(0.1, ExrPrecision::Float) == double(0.1f));
}

TEST_CASE("vat: encode -> write -> read -> decode stays within the stated bound, float is exact") {
  struct Case {
    uint32_t n, frames, max_width;
    bool pot;
    VatEncoding encoding;
    ExrPrecision precision;
  };
  const Case cases[] = {
      {37, 5, 8, false, VatEncoding::Offset, ExrPrecision::Half},
      {37, 5, 8, true, VatEncoding::Offset, ExrPrecision::Half},
      {37, 5, 8, false, VatEncoding::Offset, ExrPrecision::Float},
      {37, 4, 64, true, VatEncoding::Absolute, ExrPrecision::Half},
      {300, 6, 128, false, VatEncoding::Absolute, ExrPrecision::Float},
  };
  for (const Case& c : cases) {
    CAPTURE(c.n);
    CAPTURE(c.pot);
    const std::string what = std::string(to_string(c.encoding)) + " " + to_string(c.precision);
    CAPTURE(what);
    const std::string dir = test::scratch_dir("vat_round_trip");
    const VatLayout l = make_vat_layout(c.n, c.frames, VatLayoutOptions{c.max_width, c.pot});
    const std::vector<double> rest = rest_mesh(c.n, 0.25);
    VatTextureWriter out(dir, l, rest.data(), c.encoding, c.precision, true);
    std::vector<std::vector<double>> frames;
    for (uint32_t k = 0; k < c.frames; ++k) {
      frames.push_back(frame_positions(rest, k));
      const std::vector<double> normals = frame_normals(c.n, k);
      out.write_frame(frames.back().data(), normals.data());
    }
    out.finish();
    const VatEncoder& enc = out.encoder();
    CHECK(enc.warnings().empty());

    const ExrImage pos = read_exr_rgba(dir + "/positions.exr");
    const ExrImage nrm = read_exr_rgba(dir + "/normals.exr");
    CHECK(pos.info.width == int(l.width));
    CHECK(pos.info.height == int(l.height));
    CHECK(pos.info.half == (c.precision == ExrPrecision::Half));
    CHECK(pos.info.compression == "zip");
    CHECK_FALSE(pos.info.tiled);
    CHECK(nrm.info.width == int(l.width));

    const bool offset = c.encoding == VatEncoding::Offset;
    const std::vector<float>& rest_f = enc.rest_float32();
    std::vector<float> decoded(size_t(c.n) * 3);
    size_t out_of_bound = 0, not_exact = 0, bad_alpha = 0, bad_decode = 0, bad_normals = 0;
    double worst = 0, lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t k = 0; k < c.frames; ++k) {
      const std::vector<double> normals = frame_normals(c.n, k);
      vat_decode_frame(l, pos.rgba.data(), k, c.encoding, rest_f.data(), decoded.data());
      for (uint32_t i = 0; i < c.n; ++i) {
        const VatTexel t = l.texel(i, k);
        const float* texel = &pos.rgba[4 * (size_t(t.row) * l.width + t.column)];
        const float* ntexel = &nrm.rgba[4 * (size_t(t.row) * l.width + t.column)];
        if (texel[3] != 1.0f || ntexel[3] != 1.0f) ++bad_alpha;
        for (int a = 0; a < 3; ++a) {
          const double p = frames[k][3 * i + a];
          const double exact = offset ? p - double(rest_f[3 * i + a]) : p;
          const double err = std::fabs(double(texel[a]) - exact);
          if (err > vat_texel_error_bound(exact, c.precision)) ++out_of_bound;
          if (c.precision == ExrPrecision::Float && texel[a] != float(exact)) ++not_exact;
          if (c.precision == ExrPrecision::Half && double(texel[a]) != test::nearest_half(exact)) ++not_exact;
          const float engine = offset ? rest_f[3 * i + a] + texel[a] : texel[a];
          if (decoded[3 * i + a] != engine) ++bad_decode;
          worst = std::max(worst, std::fabs(double(engine) - p));
          lo[a] = std::min(lo[a], double(texel[a]));
          hi[a] = std::max(hi[a], double(texel[a]));
          if (std::fabs(double(ntexel[a]) - normals[3 * i + a]) > vat_texel_error_bound(normals[3 * i + a], c.precision))
            ++bad_normals;
        }
      }
    }
    CHECK(out_of_bound == 0);
    CHECK(not_exact == 0);
    CHECK(bad_alpha == 0);
    CHECK(bad_decode == 0);
    CHECK(bad_normals == 0);
    CHECK(enc.max_decoded_error() == worst);
    CHECK(enc.max_texel_error() <= enc.texel_error_bound());
    for (int a = 0; a < 3; ++a) {
      CHECK(enc.position_range().min[a] == lo[a]);
      CHECK(enc.position_range().max[a] == hi[a]);
    }
    // Unused texels (the ends of bands, padding) are all zero, A included.
    size_t used = 0, nonzero_unused = 0;
    for (uint32_t row = 0; row < l.height; ++row)
      for (uint32_t col = 0; col < l.width; ++col) {
        const bool holds = row < l.used_height && (row % l.rows_per_frame) * l.width + col < c.n;
        used += holds;
        if (!holds)
          for (int ch = 0; ch < 4; ++ch)
            if (pos.rgba[4 * (size_t(row) * l.width + col) + ch] != 0.0f) ++nonzero_unused;
      }
    CHECK(used == size_t(c.n) * c.frames);
    CHECK(nonzero_unused == 0);
    MESSAGE(what << ": largest |decoded - position| " << worst
                                  << ", largest texel error " << enc.max_texel_error() << " (bound "
                                  << enc.texel_error_bound() << ")");
  }
}

TEST_CASE("vat: half's range edges -- subnormal offsets, 65504, and overflow refused by name") {
  // A rest mesh 1e5 across so that offsets near half's maximum are not
  // "noise" by the size rule: what is left to refuse is the overflow itself.
  const uint32_t n = 4;
  const std::vector<double> rest = {0, 0, 0, 1e5, 0, 0, 0, 1, 0, 0, 0, 1};
  const VatLayout l = make_vat_layout(n, 2);
  VatEncoder enc(l, rest.data(), VatEncoding::Offset, ExrPrecision::Half);
  std::vector<float> band(l.band_texels() * 4);
  std::vector<double> p = rest;
  const double offsets[12] = {65504, -65519.9, 3e-8, 1e-7, -2.9802322387695312e-08, 0,
                              -0.0, 6.0e-5, 1, 0.1, 100, 12345.678};
  for (int c = 0; c < 12; ++c) p[c] = double(float(rest[c])) + offsets[c];
  enc.encode_positions(0, p.data(), band.data());
  for (int c = 0; c < 12; ++c) {
    const int i = c / 3, a = c % 3;
    const double exact = p[c] - double(float(rest[c]));
    CAPTURE(c);
    CHECK(double(band[4 * i + a]) == test::nearest_half(exact));
    CHECK(std::fabs(double(band[4 * i + a]) - exact) <= vat_texel_error_bound(exact, ExrPrecision::Half));
  }
  CHECK(band[0] == 65504.0f);
  CHECK(band[1] == -65504.0f);
  CHECK(enc.texel_error_bound() == doctest::Approx(65504.0 / 2048));
  CHECK(enc.warnings().empty());  // 32 per texel is under 0.1 % of 1e5

  p[4] = double(float(rest[4])) + 65520.0;  // vertex 1, y
  try {
    enc.encode_positions(1, p.data(), band.data());
    FAIL("an offset of 65520 was stored in half");
  } catch (const OutputError& e) {
    const std::string what = e.what();
    CHECK(what.find("vertex 1, frame 1, axis y") != std::string::npos);
    CHECK(what.find("65504") != std::string::npos);
    CHECK(what.find("float") != std::string::npos);
  }
  p[4] = NAN;
  CHECK_THROWS_WITH_AS(enc.encode_positions(1, p.data(), band.data()), doctest::Contains("not finite"), OutputError);

  // Float takes what half cannot.
  VatEncoder wide(l, rest.data(), VatEncoding::Offset, ExrPrecision::Float);
  p[4] = double(float(rest[4])) + 65520.0;
  wide.encode_positions(0, p.data(), band.data());
  CHECK(band[4 + 1] == 65520.0f);
}

TEST_CASE("vat: a character 10 km from the origin -- absolute half is refused, offsets or float are fine") {
  const uint32_t n = 50;
  const VatLayout l = make_vat_layout(n, 1);
  std::vector<float> band(l.band_texels() * 4);
  const std::vector<double> far_rest = rest_mesh(n, 10000.0);  // 2 units across, at x = 10 km
  const std::vector<double> far = frame_positions(far_rest, 1);

  VatEncoder absolute(l, far_rest.data(), VatEncoding::Absolute, ExrPrecision::Half);
  CHECK_THROWS_WITH_AS(absolute.encode_positions(0, far.data(), band.data()),
                       doctest::Contains("the texture would be noise"), OutputError);

  VatEncoder offsets(l, far_rest.data(), VatEncoding::Offset, ExrPrecision::Half);
  offsets.encode_positions(0, far.data(), band.data());
  CHECK(offsets.warnings().empty());
  // Offsets are small, but the rest position is stored as float32 and the
  // shader adds in float32: near x = 10000 that alone is 2^-11 apart.
  CHECK(offsets.max_texel_error() <= offsets.texel_error_bound());
  CHECK(offsets.max_decoded_error() <= offsets.texel_error_bound() + std::ldexp(10002.0, -24));

  VatEncoder absolute_float(l, far_rest.data(), VatEncoding::Absolute, ExrPrecision::Float);
  absolute_float.encode_positions(0, far.data(), band.data());
  CHECK(absolute_float.warnings().empty());
  CHECK(absolute_float.max_texel_error() <= std::ldexp(10002.0, -24));

  // 100 m out: half quanta of 2^-5 on the absolute positions are 1.6 % of
  // the character, worth a warning but not a refusal.
  const std::vector<double> near_rest = rest_mesh(n, 100.0);
  VatEncoder hundred(l, near_rest.data(), VatEncoding::Absolute, ExrPrecision::Half);
  hundred.encode_positions(0, frame_positions(near_rest, 1).data(), band.data());
  REQUIRE(hundred.warnings().size() == 1);
  CHECK(hundred.warnings()[0].find("consider float precision or the offset encoding") != std::string::npos);
  hundred.encode_positions(1, frame_positions(near_rest, 2).data(), band.data());
  CHECK(hundred.warnings().size() == 1);  // once
}

TEST_CASE("vat.json: layout, encoding, ranges, errors and the engines' keys") {
  const uint32_t n = 37;
  const VatLayout l = make_vat_layout(n, 3, VatLayoutOptions{16, false});
  const std::vector<double> rest = rest_mesh(n, 0);
  VatEncoder enc(l, rest.data(), VatEncoding::Offset, ExrPrecision::Half);
  std::vector<float> band(l.band_texels() * 4);
  for (uint32_t k = 0; k < 3; ++k) enc.encode_positions(k, frame_positions(rest, k).data(), band.data());
  VatClipInfo clip;
  clip.clip_name = "Walk";
  clip.fps = 24;
  clip.start_time = 0.5;
  clip.end_time = 0.5 + 2.0 / 24;
  clip.normals = false;
  const nlohmann::json j = nlohmann::json::parse(vat_json(enc, clip, enc.errors()));
  CHECK(j["frame_count"] == 3);
  CHECK(j["fps"] == 24.0);
  CHECK(j["start_time"] == 0.5);
  CHECK(j["end_time"].get<double>() == doctest::Approx(0.5 + 2.0 / 24));
  CHECK(j["vertex_count"] == n);
  CHECK(j["width"] == 16);
  CHECK(j["rows_per_frame"] == 3);
  CHECK(j["height"] == 9);
  CHECK(j["encoding"] == "offset");
  CHECK(j["precision"] == "half");
  CHECK(j["uv_set"] == "TEXCOORD_1");
  CHECK(j["files"]["normals"].is_null());
  CHECK(j["normal_range"].is_null());
  for (int a = 0; a < 3; ++a) {
    CHECK(j["position_range"]["min"][a].get<double>() == enc.position_range().min[a]);
    CHECK(j["position_range"]["max"][a].get<double>() == enc.position_range().max[a]);
  }
  CHECK(j["error"]["max_texel_error"].get<double>() == enc.max_texel_error());
  CHECK(j["end_time"].get<double>() == clip.end_time);
  CHECK(j["houdini_vat3_soft"]["Frame Count"] == 3);
  CHECK(j["houdini_vat3_soft"]["Houdini FPS"] == 24.0);
  CHECK(j["unreal_anim_to_texture_vertex"]["NumFrames"] == 3);
  CHECK(j["unreal_anim_to_texture_vertex"]["RowsPerFrame"] == 3);
  CHECK(j["unreal_anim_to_texture_vertex"]["EndFrame"] == 2);
  CHECK(j["unreal_anim_to_texture_vertex"]["SizeBBox"] == nlohmann::json({1.0, 1.0, 1.0}));

  VatEncoder absolute(l, rest.data(), VatEncoding::Absolute, ExrPrecision::Float);
  absolute.encode_positions(0, rest.data(), band.data());
  const nlohmann::json a = nlohmann::json::parse(vat_json(absolute, clip, absolute.errors()));
  CHECK(a["encoding"] == "absolute");
  CHECK(a["houdini_vat3_soft"].is_null());  // both tools add the texel to the mesh's positions
  CHECK(a["unreal_anim_to_texture_vertex"].is_null());
}

TEST_CASE("vat: reconstruct() is what encode -> decode gives, and encoding its result gives it back exactly") {
  const uint32_t n = 200;
  const VatLayout l = make_vat_layout(n, 1, VatLayoutOptions{64, false});
  std::vector<float> band(l.band_texels() * 4), band_ref(band.size()), decoded(size_t(n) * 3);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  size_t cases = 0;
  for (VatEncoding e : {VatEncoding::Offset, VatEncoding::Absolute})
    for (ExrPrecision prec : {ExrPrecision::Half, ExrPrecision::Float})
      for (double centre : {0.0, 3.0, 100.0, 1e4})
        for (double scale : {1e-7, 1e-4, 0.1, 3.0}) {
          if (e == VatEncoding::Absolute && prec == ExrPrecision::Half && centre > 100) continue;  // noise: refused
          const std::vector<double> rest = rest_mesh(n, centre);
          std::vector<double> p = rest;
          for (double& x : p) x += scale * unit(rng);
          VatEncoder enc(l, rest.data(), e, prec), ref(l, rest.data(), e, prec);
          VatErrorStats stats;
          std::vector<double> q(p.size());
          enc.reconstruct(p.data(), q.data(), stats);
          ref.encode_positions(0, p.data(), band_ref.data());
          CHECK(stats.max_texel_error == ref.max_texel_error());
          CHECK(stats.max_decoded_error == ref.max_decoded_error());
          CHECK(stats.texel_error_bound == ref.texel_error_bound());
          vat_decode_frame(l, band_ref.data(), 0, e, enc.rest_float32().data(), decoded.data());
          size_t differs = 0;
          for (size_t c = 0; c < q.size(); ++c) differs += double(decoded[c]) != q[c];
          CHECK(differs == 0);
          enc.encode_positions(0, q.data(), band.data());
          vat_decode_frame(l, band.data(), 0, e, enc.rest_float32().data(), decoded.data());
          for (size_t c = 0; c < q.size(); ++c) differs += double(decoded[c]) != q[c];
          CHECK(differs == 0);
          CHECK(enc.max_decoded_error() == 0);
          ++cases;
        }
  CHECK(cases == 60);
}
