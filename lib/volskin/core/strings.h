// Small string helpers shared across the library.
#pragma once

#include <cstring>
#include <string>

namespace volskin {

inline bool ends_with(const std::string& s, const char* suffix) {
  const size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

/// "array[i]": one step of a glTF field path.
inline std::string field_index(const char* array, size_t i) {
  return std::string(array) + "[" + std::to_string(i) + "]";
}

/// A CSV field in double quotes, inner quotes doubled (RFC 4180).
inline std::string csv_quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

}  // namespace volskin
