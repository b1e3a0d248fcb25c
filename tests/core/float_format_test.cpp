// core/float_format: the shortest text that reads back to the same number.
#include <doctest/doctest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "core/float_format.h"

namespace {

std::string text_of(double x) {
  std::string s;
  volskin::append_double(s, x);
  return s;
}

std::string text_of(float x) {
  std::string s;
  volskin::append_float(s, x);
  return s;
}

uint64_t bits_of(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

uint32_t bits_of(float x) {
  uint32_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

}  // namespace

TEST_CASE("append_double: shortest forms of simple numbers") {
  CHECK(text_of(0.1) == "0.1");
  CHECK(text_of(1.0) == "1");
  CHECK(text_of(-2.5) == "-2.5");
  CHECK(text_of(1e300) == "1e+300");
  CHECK(text_of(0.0) == "0");
  CHECK(text_of(-0.0) == "-0");
}

TEST_CASE("append_double: every bit pattern reads back exactly (edges and 20000 random doubles)") {
  std::mt19937_64 rng(20);
  std::vector<double> xs = {DBL_MAX, -DBL_MAX, DBL_MIN, DBL_TRUE_MIN, -DBL_TRUE_MIN, DBL_EPSILON, 1.0 / 3, M_PI};
  while (xs.size() < 20000) {
    const uint64_t b = rng();
    double x;
    std::memcpy(&x, &b, sizeof x);
    if (std::isfinite(x)) xs.push_back(x);
  }
  for (double x : xs) {
    const std::string s = text_of(x);
    REQUIRE_MESSAGE(bits_of(std::strtod(s.c_str(), nullptr)) == bits_of(x), s);
  }
}

TEST_CASE("append_float: shortest float forms read back as the same float") {
  CHECK(text_of(0.1f) == "0.1");  // the double 0.1f is 0.100000001490116...
  std::mt19937 rng(20);
  for (int i = 0; i < 20000; ++i) {
    const uint32_t b = uint32_t(rng());
    float x;
    std::memcpy(&x, &b, sizeof x);
    if (!std::isfinite(x)) continue;
    const std::string s = text_of(x);
    REQUIRE_MESSAGE(bits_of(std::strtof(s.c_str(), nullptr)) == bits_of(x), s);
  }
}

TEST_CASE("append_optional: NaN is an empty field, anything else append_double's text") {
  std::string s = "a,";
  volskin::append_optional(s, std::numeric_limits<double>::quiet_NaN());
  CHECK(s == "a,");
  volskin::append_optional(s, 0.25);
  CHECK(s == "a,0.25");
  volskin::append_optional(s, INFINITY);
  CHECK(s == "a,0.25inf");
}
