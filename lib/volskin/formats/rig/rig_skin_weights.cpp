// The rig's skin weights, normalised where the Khronos glTF-Validator would
// find them not normalised (ACCESSOR_WEIGHTS_NON_NORMALIZED): volskin skins
// with weights divided by their sum (build_meshes.cpp), so the rig writes
// those, as float32, and leaves every other primitive's weights as they were.
#include <cmath>
#include <map>

#include "core/strings.h"
#include "gltf/accessor.h"
#include "formats/rig/rig_edit.h"

namespace volskin {
namespace {

// The validator's test: the float32 sum of a vertex's non-zero weights is 1
// within 2e-7 per non-zero weight.
bool validator_normalised(const float* w, size_t n) {
  float sum = 0;
  size_t count = 0;
  for (size_t i = 0; i < n; ++i)
    if (w[i] != 0) {
      sum += w[i];
      ++count;
    }
  return count == 0 || std::abs(double(sum) - 1) <= double(count) * 2e-7;
}

// A vertex's weights (n of them, over all sets) divided by their sum, as
// float32, the largest adjusted when the float32 sum is still off.
void normalise(const double* in, size_t n, float* out) {
  double sum = 0;
  size_t largest = 0;
  for (size_t i = 0; i < n; ++i) {
    sum += in[i];
    if (in[i] > in[largest]) largest = i;
  }
  for (size_t i = 0; i < n; ++i) out[i] = sum > 0 ? float(in[i] / sum) : float(in[i]);
  if (sum > 0 && !validator_normalised(out, n)) {
    float s = 0;
    for (size_t i = 0; i < n; ++i) s += out[i];
    out[largest] += 1.0f - s;
  }
}

// New WEIGHTS_n accessors for `prim` when one of its vertices needs them,
// else an empty list.
std::vector<int> normalised_sets(const std::vector<int>& weight_sets, const std::string& pf, RigEdit& e) {
  std::vector<AccessorData> sets;
  for (size_t s = 0; s < weight_sets.size(); ++s)
    sets.push_back(read_accessor(e.m.input(), weight_sets[s], pf + ".attributes.WEIGHTS_" + std::to_string(s)));
  if (sets.empty()) return {};
  const size_t n = sets[0].count, width = 4 * sets.size();
  std::vector<double> in(width);
  std::vector<float> as_read(width), out(n * width);
  bool needed = false;
  for (size_t v = 0; v < n; ++v) {
    for (size_t s = 0; s < sets.size(); ++s)
      for (size_t c = 0; c < 4; ++c) in[s * 4 + c] = sets[s].values[v * 4 + c];
    for (size_t i = 0; i < width; ++i) as_read[i] = float(in[i]);
    needed = needed || !validator_normalised(as_read.data(), width);
    normalise(in.data(), width, out.data() + v * width);
  }
  if (!needed) return {};
  std::vector<int> accessors;
  std::vector<float> set(n * 4);
  for (size_t s = 0; s < sets.size(); ++s) {
    for (size_t v = 0; v < n; ++v)
      for (size_t c = 0; c < 4; ++c) set[v * 4 + c] = out[v * width + s * 4 + c];
    accessors.push_back(e.floats(e.weights, set.data(), n, 4, false));
  }
  return accessors;
}

}  // namespace

void normalise_skin_weights(const Character& ch, RigEdit& e) {
  std::map<std::vector<int>, std::vector<int>> done;  // input WEIGHTS_n accessors -> the normalised ones
  for (const PrimitiveRange& r : ch.primitives) {
    const int mesh = e.mesh_of[size_t(r.instance)];
    std::vector<int> key;
    for (int s = 0, a; (a = e.m.attribute(mesh, r.primitive, "WEIGHTS_" + std::to_string(s))) >= 0; ++s)
      key.push_back(a);
    auto it = done.find(key);
    if (it == done.end()) {
      const std::string pf = field_index("meshes", size_t(r.mesh)) + "." + field_index("primitives", size_t(r.primitive));
      it = done.emplace(key, normalised_sets(key, pf, e)).first;
    }
    for (size_t s = 0; s < it->second.size(); ++s)
      e.m.set_attribute(mesh, r.primitive, "WEIGHTS_" + std::to_string(s), it->second[s]);
  }
}

}  // namespace volskin
