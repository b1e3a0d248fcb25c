// numpy views of volskin's arrays without copies: the array's base keeps the
// owner (a Character, a Frame) alive; views of a character are read-only.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <vector>

namespace volskin_py {

/// rows x cols of `data` (row-major), owned by `base`.
template <class T>
pybind11::array_t<T> view(const T* data, size_t rows, size_t cols, pybind11::handle base, bool writeable) {
  pybind11::array_t<T> a({rows, cols}, {cols * sizeof(T), sizeof(T)}, data, base);
  if (!writeable) a.attr("flags").attr("writeable") = false;
  return a;
}

template <class T>
pybind11::array_t<T> view(const std::vector<T>& v, size_t cols, pybind11::handle base, bool writeable) {
  return view(v.data(), v.size() / cols, cols, base, writeable);
}

}  // namespace volskin_py
