// Interpolation modes against hand-computed values, and frame times.
#include <doctest/doctest.h>

#include <cmath>

#include "volskin/pose.h"

using namespace volskin;

namespace {
Channel translation_channel(Interpolation mode, std::vector<double> times, std::vector<double> values) {
  Channel c;
  c.path = ChannelPath::Translation;
  c.interpolation = mode;
  c.width = 3;
  c.times = std::move(times);
  c.values = std::move(values);
  return c;
}
}  // namespace

TEST_CASE("STEP holds the previous key") {
  const Channel c = translation_channel(Interpolation::Step, {1, 2, 4}, {0, 0, 0, 1, 0, 0, 1, 2, 0});
  double out[3];
  sample_channel(c, 0.5, out);  // before the first key: the first value
  CHECK(out[0] == 0);
  sample_channel(c, 1.999, out);
  CHECK(out[0] == 0);
  sample_channel(c, 2.0, out);
  CHECK(out[0] == 1);
  sample_channel(c, 3.0, out);
  CHECK(out[1] == 0);
  sample_channel(c, 9.0, out);  // after the last: the last value
  CHECK(out[1] == 2);
}

TEST_CASE("LINEAR interpolates componentwise") {
  const Channel c = translation_channel(Interpolation::Linear, {1, 2, 4}, {0, 0, 0, 1, 0, 0, 1, 2, 0});
  double out[3];
  sample_channel(c, 1.5, out);
  CHECK(out[0] == doctest::Approx(0.5).epsilon(1e-15));
  sample_channel(c, 3.0, out);
  CHECK(out[0] == doctest::Approx(1.0));
  CHECK(out[1] == doctest::Approx(1.0).epsilon(1e-15));
}

TEST_CASE("CUBICSPLINE uses tangents scaled by the key interval") {
  // Keys (in-tangent, value, out-tangent): key0 at t=1, key1 at t=3.
  const Channel c = translation_channel(Interpolation::CubicSpline, {1, 3},
                                        {/*a0*/ 9, 9, 9, /*v0*/ 0, 0, 0, /*b0*/ 1, 0, 0,
                                         /*a1*/ 0, 2, 0, /*v1*/ 4, 0, 0, /*b1*/ 9, 9, 9});
  double out[3];
  // s = 0.5, td = 2: h00 = .5, h10 = .125, h01 = .5, h11 = -.125.
  // x = .5*0 + 2*.125*1 + .5*4 + 2*(-.125)*0 = 2.25;  y = 2*(-.125)*2 = -0.5.
  sample_channel(c, 2.0, out);
  CHECK(out[0] == doctest::Approx(2.25).epsilon(1e-15));
  CHECK(out[1] == doctest::Approx(-0.5).epsilon(1e-15));
  CHECK(out[2] == 0);
  sample_channel(c, 3.0, out);
  CHECK(out[0] == 4);
}

TEST_CASE("rotation LINEAR is a shortest-path slerp, renormalised") {
  Channel c;
  c.path = ChannelPath::Rotation;
  c.width = 4;
  const double h = std::sqrt(0.5);
  // identity, 90 deg about Y, then 270 deg about Y written as the negated quaternion
  // of -90: dot with the previous key is negative, so slerp must flip it.
  c.times = {0, 1, 2};
  c.values = {0, 0, 0, 1, 0, h, 0, h, 0, -h, 0, h};
  double q[4];
  sample_channel(c, 0.5, q);  // 45 deg about Y
  CHECK(q[1] == doctest::Approx(std::sin(M_PI / 8)).epsilon(1e-14));
  CHECK(q[3] == doctest::Approx(std::cos(M_PI / 8)).epsilon(1e-14));
  // Between +90 and -90 (=270) the short way passes through 0 deg (identity).
  sample_channel(c, 1.5, q);
  CHECK(std::abs(q[1]) == doctest::Approx(0).epsilon(1e-12));
  CHECK(std::abs(q[3]) == doctest::Approx(1).epsilon(1e-12));
}

TEST_CASE("frame times: K = round((t1 - t0) F), clamped to the clip end") {
  const auto t = frame_times(0.0416666, 2.0833333, 30);
  CHECK(t.size() == size_t(std::lround((2.0833333 - 0.0416666) * 30)) + 1);
  CHECK(t.front() == 0.0416666);
  CHECK(t.back() <= 2.0833333);
  CHECK(t[1] == 0.0416666 + 1.0 / 30);
  const auto single = frame_times(1.0, 1.0, 30);
  CHECK(single.size() == 1);
  const auto clamp = frame_times(0, 1.01, 10);  // round(10.1) = 10 frames after t0
  CHECK(clamp.size() == 11);
  CHECK(clamp.back() == 1.0);
}
