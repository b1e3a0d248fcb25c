#include "formats/rig/rig_axes.h"

#include <tiny_gltf.h>

#include <cmath>
#include <set>

#include "volskin/errors.h"

namespace volskin {

void add_axes_root(tinygltf::Model& m, const OutputAxes& axes) {
  if (axes.identity()) return;
  std::set<int> parented;
  for (tinygltf::Scene& scene : m.scenes) {
    tinygltf::Node root;
    root.name = "volskin_axes";
    if (axes.z_up) root.rotation = {std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)};  // +90 degrees about X
    if (axes.scale != 1) root.scale = {axes.scale, axes.scale, axes.scale};
    for (int n : scene.nodes)
      if (!parented.insert(n).second)
        throw OutputError("rig: --up/--scale: nodes[" + std::to_string(n) +
                          "] is a root of two scenes and cannot have two parents");
    root.children = scene.nodes;
    scene.nodes = {int(m.nodes.size())};
    m.nodes.push_back(std::move(root));
  }
}

}  // namespace volskin
