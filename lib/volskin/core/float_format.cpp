#include "core/float_format.h"

#include <charconv>
#include <cmath>

namespace volskin {

void append_double(std::string& out, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}

void append_float(std::string& out, float x) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}

void append_optional(std::string& out, double x) {
  if (!std::isnan(x)) append_double(out, x);
}

}  // namespace volskin
