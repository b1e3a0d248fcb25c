#include "gltf/accessor.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "gltf/model.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

int component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

int component_count(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;  // MAT2/MAT3 have column padding rules; nothing skinning needs uses them
  }
}

// One component at `p`, decoded per glTF (normalised integers per the spec's
// formulas: max(c / 127, -1) for signed bytes, c / 255 for unsigned, ...).
template <class T>
T load(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

double decode(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return normalized ? std::max(load<int8_t>(p) / 127.0, -1.0) : load<int8_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? load<uint8_t>(p) / 255.0 : load<uint8_t>(p);
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return normalized ? std::max(load<int16_t>(p) / 32767.0, -1.0) : load<int16_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return normalized ? load<uint16_t>(p) / 65535.0 : load<uint16_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return load<uint32_t>(p);
    default: return load<float>(p);
  }
}

struct Span {
  const unsigned char* data;
  size_t size;
};

// The bytes of buffer view `view`, checked against its buffer.
Span view_bytes(const tinygltf::Model& model, int view, const std::string& file,
                const std::string& field) {
  if (view < 0 || size_t(view) >= model.bufferViews.size())
    throw InputError(file, field, "bufferView " + std::to_string(view) + " does not exist (" +
                                      std::to_string(model.bufferViews.size()) + " buffer views)");
  const auto& bv = model.bufferViews[size_t(view)];
  const std::string bvField = "bufferViews[" + std::to_string(view) + "]";
  if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size())
    throw InputError(file, bvField + ".buffer",
                     "buffer " + std::to_string(bv.buffer) + " does not exist (" +
                         std::to_string(model.buffers.size()) + " buffers)");
  const auto& data = model.buffers[size_t(bv.buffer)].data;
  if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
    throw InputError(file, bvField,
                     "byteOffset " + std::to_string(bv.byteOffset) + " + byteLength " +
                         std::to_string(bv.byteLength) + " exceeds buffers[" +
                         std::to_string(bv.buffer) + "] (" + std::to_string(data.size()) +
                         " bytes)");
  return {data.data() + bv.byteOffset, bv.byteLength};
}

void check_fits(size_t offset, size_t count, size_t stride, size_t elem, size_t available,
                const std::string& file, const std::string& field, const std::string& what) {
  // offset + (count - 1) * stride + elem <= available, without overflow.
  bool ok = offset <= available && elem <= available - offset;
  if (ok && count > 1) ok = (count - 1) <= (available - offset - elem) / stride;
  if (!ok)
    throw InputError(file, field,
                     what + " needs " + std::to_string(count) + " elements of " +
                         std::to_string(elem) + " bytes (stride " + std::to_string(stride) +
                         ") from byte " + std::to_string(offset) + ", but its buffer view has " +
                         std::to_string(available) + " bytes");
}

// The accessor's own elements (zeros without a bufferView, as the spec says).
void read_elements(const tinygltf::Model& model, const tinygltf::Accessor& acc, size_t elem, const std::string& file,
                   const std::string& where, AccessorData& out) {
  const int csize = component_size(acc.componentType);
  if (acc.bufferView >= 0) {
    const Span bytes = view_bytes(model, acc.bufferView, file, where + ".bufferView");
    const auto& bv = model.bufferViews[size_t(acc.bufferView)];
    size_t stride = bv.byteStride ? bv.byteStride : elem;
    if (bv.byteStride && (bv.byteStride < elem || bv.byteStride > 252))
      throw InputError(file, "bufferViews[" + std::to_string(acc.bufferView) + "].byteStride",
                       std::to_string(bv.byteStride) + " is not in [" + std::to_string(elem) +
                           ", 252] for " + where);
    check_fits(acc.byteOffset, out.count, stride, elem, bytes.size, file, where, "accessor");
    out.values.resize(out.count * size_t(out.components));
    for (size_t i = 0; i < out.count; ++i) {
      const unsigned char* p = bytes.data + acc.byteOffset + i * stride;
      for (int c = 0; c < out.components; ++c)
        out.values[i * size_t(out.components) + size_t(c)] =
            decode(p + size_t(c) * size_t(csize), acc.componentType, acc.normalized);
    }
  } else {
    out.values.assign(out.count * size_t(out.components), 0.0);  // the spec: zeros
  }
}

// Sparse substitution: the listed elements replaced by the sparse values.
void apply_sparse(const tinygltf::Model& model, const tinygltf::Accessor& acc, size_t elem, const std::string& file,
                  const std::string& where, AccessorData& out) {
  const int csize = component_size(acc.componentType);
  const std::string sf = where + ".sparse";
  if (acc.sparse.count < 1 || size_t(acc.sparse.count) > out.count)
    throw InputError(file, sf + ".count",
                     std::to_string(acc.sparse.count) + " is not in [1, " +
                         std::to_string(out.count) + "]");
  const size_t n = size_t(acc.sparse.count);
  const int itype = acc.sparse.indices.componentType;
  if (itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
      itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    throw InputError(file, sf + ".indices.componentType",
                     "must be an unsigned integer type, got " + std::to_string(itype));
  const Span ib = view_bytes(model, acc.sparse.indices.bufferView, file, sf + ".indices.bufferView");
  const Span vb = view_bytes(model, acc.sparse.values.bufferView, file, sf + ".values.bufferView");
  if (acc.sparse.indices.byteOffset < 0 || acc.sparse.values.byteOffset < 0)
    throw InputError(file, sf, "negative byteOffset");
  const size_t isz = size_t(component_size(itype));
  check_fits(size_t(acc.sparse.indices.byteOffset), n, isz, isz, ib.size, file, sf + ".indices",
             "sparse indices");
  check_fits(size_t(acc.sparse.values.byteOffset), n, elem, elem, vb.size, file, sf + ".values",
             "sparse values");
  double previous = -1;
  for (size_t k = 0; k < n; ++k) {
    const double target = decode(ib.data + size_t(acc.sparse.indices.byteOffset) + k * isz, itype, false);
    if (target <= previous || target >= double(out.count))
      throw InputError(file, sf + ".indices",
                       "index " + std::to_string(size_t(target)) + " at position " + std::to_string(k) +
                           (target >= double(out.count) ? " is out of range (count " + std::to_string(out.count) + ")"
                                                        : " does not strictly increase"));
    previous = target;
    const unsigned char* p = vb.data + size_t(acc.sparse.values.byteOffset) + k * elem;
    for (int c = 0; c < out.components; ++c)
      out.values[size_t(target) * size_t(out.components) + size_t(c)] =
          decode(p + size_t(c) * size_t(csize), acc.componentType, acc.normalized);
  }
}

}  // namespace

AccessorShape accessor_shape(const tinygltf::Model& model, int index, const std::string& file,
                             const std::string& usage) {
  if (index < 0 || size_t(index) >= model.accessors.size())
    throw InputError(file, usage,
                     "accessor " + std::to_string(index) + " does not exist (" +
                         std::to_string(model.accessors.size()) + " accessors)");
  const auto& acc = model.accessors[size_t(index)];
  const int components = component_count(acc.type);
  const std::string where = "accessors[" + std::to_string(index) + "] (" + usage + ")";
  if (acc.count == 0) throw InputError(file, where + ".count", "must be at least 1");
  if (components && acc.count > kMaxAccessorElements / size_t(components))
    throw InputError(file, where + ".count",
                     std::to_string(acc.count) + " elements is beyond the supported limit of " +
                         std::to_string(kMaxAccessorElements / size_t(components)) + " for this type");
  const size_t sparse = acc.sparse.isSparse && acc.sparse.count > 0 ? size_t(acc.sparse.count) : 0;
  return {acc.count, acc.bufferView >= 0 ? acc.count : std::min(sparse, acc.count), components};
}

AccessorData read_accessor(const tinygltf::Model& model, int index, const std::string& file,
                           const std::string& usage) {
  accessor_shape(model, index, file, usage);  // exists, count within the limit
  const auto& acc = model.accessors[size_t(index)];
  const std::string field = "accessors[" + std::to_string(index) + "]";
  const std::string where = field + " (" + usage + ")";

  AccessorData out;
  out.components = component_count(acc.type);
  const int csize = component_size(acc.componentType);
  if (out.components == 0)
    throw InputError(file, where + ".type", "unsupported accessor type " + std::to_string(acc.type));
  if (csize == 0)
    throw InputError(file, where + ".componentType",
                     "invalid componentType " + std::to_string(acc.componentType));
  out.count = acc.count;
  out.component_type = acc.componentType;
  out.normalized = acc.normalized;
  const size_t elem = size_t(csize) * size_t(out.components);

  read_elements(model, acc, elem, file, where, out);
  if (acc.sparse.isSparse) apply_sparse(model, acc, elem, file, where, out);

  if (acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
    for (size_t i = 0; i < out.values.size(); ++i)
      if (!std::isfinite(out.values[i]))
        throw InputError(file, where,
                         "element " + std::to_string(i / size_t(out.components)) + " component " +
                             std::to_string(i % size_t(out.components)) + " is " +
                             (std::isnan(out.values[i]) ? "NaN" : "infinite"));
  return out;
}

AccessorData read_accessor(const GltfDocument& doc, int index, const std::string& usage) {
  return read_accessor(model_of(doc), index, doc.path, usage);
}

}  // namespace volskin
