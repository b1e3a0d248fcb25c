#include "formats/rig/rig_axes.h"

#include <cmath>
#include <set>

#include "gltf/document_edit.h"
#include "volskin/errors.h"

namespace volskin {

void add_axes_root(DocumentEdit& m, const OutputAxes& axes) {
  if (axes.identity()) return;
  std::set<int> parented;
  for (size_t s = 0; s < m.scene_count(); ++s) {
    NodeSpec root;
    root.name = "volskin_axes";
    if (axes.z_up) root.rotation = {std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)};  // +90 degrees about X
    if (axes.scale != 1) root.scale = {axes.scale, axes.scale, axes.scale};
    root.children = m.scene_nodes(s);
    for (int n : root.children)
      if (!parented.insert(n).second)
        throw OutputError("rig: --up/--scale: nodes[" + std::to_string(n) +
                          "] is a root of two scenes and cannot have two parents");
    m.set_scene_nodes(s, {m.add_node(root)});
  }
}

}  // namespace volskin
