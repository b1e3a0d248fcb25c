// Shortest round-trip decimal formatting: the text reads back to exactly the
// same double (or float). std::to_chars does the work, without locale or printf.
#pragma once

#include <string>

namespace volskin {

/// Appends the shortest decimal form of `x` that parses back to `x`.
void append_double(std::string& out, double x);
/// Appends the shortest decimal form of `x` that parses back to `x` as a float.
void append_float(std::string& out, float x);
/// append_double, or nothing for NaN (an empty CSV field).
void append_optional(std::string& out, double x);

}  // namespace volskin
