// Reading glTF accessors into doubles, with every range checked first: byte
// strides, sparse substitution, normalised integers, missing buffer views.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace volskin {

class GltfDocument;

struct AccessorData {
  int components = 0;          // per element: 1 (SCALAR) .. 16 (MAT4)
  size_t count = 0;            // elements
  int component_type = 0;      // glTF componentType (5120..5126)
  bool normalized = false;
  std::vector<double> values;  // count * components, normalised integers mapped to [0,1] / [-1,1]
};

/// Upper bound on the numbers (elements x components) in one accessor: a file
/// that declares more is refused before anything is allocated (1 GiB of doubles).
constexpr size_t kMaxAccessorElements = size_t(1) << 27;

/// What accessor `index` declares, from its metadata alone (nothing is read or
/// allocated), so that counts can be checked against each other before a large
/// accessor is expanded: its element count and how many of its elements the
/// file holds (all of them with a bufferView, else only the sparse ones: the
/// rest are implicit zeros).
struct AccessorShape {
  size_t count = 0;
  size_t held = 0;
  int components = 0;  // per element (0: a type volskin does not read, MAT2/MAT3)
};

/// Throws InputError naming `usage` when accessor `index` does not exist or
/// declares no elements or more than kMaxAccessorElements numbers.
AccessorShape accessor_shape(const tinygltf::Model& model, int index, const std::string& file,
                             const std::string& usage);

/// Reads accessor `index`. `usage` names where it is referenced (a glTF field
/// path such as "meshes[0].primitives[1].attributes.POSITION") for messages.
/// Throws InputError naming `file` and the accessor on any out-of-range offset,
/// bad type, non-finite float or malformed sparse block.
AccessorData read_accessor(const tinygltf::Model& model, int index, const std::string& file,
                           const std::string& usage);
/// The same of the document's model, naming its path.
AccessorData read_accessor(const GltfDocument& doc, int index, const std::string& usage);

}  // namespace volskin
