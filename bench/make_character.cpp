// Writes a generated rigged, animated character (.glb) for benchmarks, so that
// volskin bakes and Blender evaluate the same file:
//   PARTS closed tubes along +X (each one primitive of one mesh, with a UV seam
//   and uvs), ~VERTICES vertices in all, bound to a chain of JOINTS
//   joints (two influences blended around each joint, four slots), every inner
//   joint bending about Z over SECONDS seconds (LINEAR keys every 0.1 s).
// Usage: volskin_make_character OUT.glb VERTICES [PARTS [SECONDS [JOINTS]]]
//   (defaults: 1 part, 2 s, 4 joints). Prints the vertex and triangle counts.
// No NORMAL attribute: volskin recomputes normals anyway, and Blender's importer
// would turn input normals into custom split normals, which Blender 3.4
// recomputes every frame at ~15x the cost of the armature deform itself.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "output/glb_builder.h"

using json = nlohmann::json;

namespace {

struct Part {
  std::vector<float> pos, uv, weights;
  std::vector<uint8_t> joints;
  std::vector<uint32_t> tris;
};

// One tube from x = 0 to 2, radius r, centred on (y0, z0): rings x (segments + 1)
// side vertices (the last column repeats the first: a UV seam) and two cap centres.
Part tube(int rings, int segments, double r, double y0, double z0, int joint_count) {
  Part p;
  const int cols = segments + 1;
  auto add = [&](double x, double y, double z, double u, double v) {
    p.pos.insert(p.pos.end(), {float(x), float(y), float(z)});
    p.uv.insert(p.uv.end(), {float(u), float(v)});
    // Joint j sits at x_j = 2 j / J; around each inner joint the weight blends
    // from j - 1 to j over a fifth of a segment on either side.
    const double seg = 2.0 / joint_count, h = 0.2 * seg;
    int j = std::clamp(int(std::floor(x / seg + 0.5)), 0, joint_count - 1);
    const double xj = j * seg;
    if (j == 0 || x > xj + h) {
      p.joints.insert(p.joints.end(), {uint8_t(j), 0, 0, 0});
      p.weights.insert(p.weights.end(), {1.0f, 0, 0, 0});
      return;
    }
    const double t = std::clamp((x - (xj - h)) / (2 * h), 0.0, 1.0), w = t * t * (3 - 2 * t);
    p.joints.insert(p.joints.end(), {uint8_t(j - 1), uint8_t(j), 0, 0});
    p.weights.insert(p.weights.end(), {float(1 - w), float(w), 0, 0});
  };
  for (int i = 0; i < rings; ++i)
    for (int s = 0; s < cols; ++s) {
      // Trigonometry in float, as the modelling tools that write float32 glTF do
      // (in double, cos(pi / 2) = 6e-17 would give slivers of tiny coordinates).
      const double x = 2.0 * i / (rings - 1);
      const float phi = float(2 * M_PI * (s % segments) / segments);
      add(x, y0 + r * std::cos(phi), z0 + r * std::sin(phi), double(s) / segments, double(i) / (rings - 1));
    }
  const uint32_t c0 = uint32_t(rings * cols), c1 = c0 + 1;
  add(0, y0, z0, 0.5, 0);
  add(2, y0, z0, 0.5, 1);
  auto id = [&](int i, int s) { return uint32_t(i * cols + s); };
  for (int i = 0; i + 1 < rings; ++i)
    for (int s = 0; s < segments; ++s)
      p.tris.insert(p.tris.end(), {id(i, s), id(i, s + 1), id(i + 1, s + 1), id(i, s), id(i + 1, s + 1), id(i + 1, s)});
  for (int s = 0; s < segments; ++s) {
    p.tris.insert(p.tris.end(), {c0, id(0, s + 1), id(0, s)});
    p.tris.insert(p.tris.end(), {c1, id(rings - 1, s), id(rings - 1, s + 1)});
  }
  return p;
}

int accessor(json& doc, volskin::GlbBuilder& b, const void* data, size_t bytes, int component, size_t count,
             const char* type, int target) {
  const int view = b.add_view(data, bytes, target);
  doc["accessors"].push_back({{"bufferView", view}, {"componentType", component}, {"count", count}, {"type", type}});
  return int(doc["accessors"].size()) - 1;
}

void add_primitive(json& doc, volskin::GlbBuilder& b, const Part& p) {
  const size_t n = p.pos.size() / 3;
  json prim;
  const int pos = accessor(doc, b, p.pos.data(), p.pos.size() * 4, 5126, n, "VEC3", 34962);
  std::vector<float> lo(3, INFINITY), hi(3, -INFINITY);
  for (size_t v = 0; v < n; ++v)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p.pos[v * 3 + k]), hi[k] = std::max(hi[k], p.pos[v * 3 + k]);
  doc["accessors"][pos]["min"] = lo;
  doc["accessors"][pos]["max"] = hi;
  prim["attributes"]["POSITION"] = pos;
  prim["attributes"]["TEXCOORD_0"] = accessor(doc, b, p.uv.data(), p.uv.size() * 4, 5126, n, "VEC2", 34962);
  prim["attributes"]["JOINTS_0"] = accessor(doc, b, p.joints.data(), p.joints.size(), 5121, n, "VEC4", 34962);
  prim["attributes"]["WEIGHTS_0"] = accessor(doc, b, p.weights.data(), p.weights.size() * 4, 5126, n, "VEC4", 34962);
  prim["indices"] = accessor(doc, b, p.tris.data(), p.tris.size() * 4, 5125, p.tris.size(), "SCALAR", 34963);
  doc["meshes"][0]["primitives"].push_back(prim);
}

// Joints 1..J-1 bend about Z: angle_j(t) = 1 rad * sin(pi t + j), keys every 0.1 s.
void add_animation(json& doc, volskin::GlbBuilder& b, int joint_count, double seconds) {
  const int keys = std::max(2, int(std::lround(seconds * 10)) + 1);
  std::vector<float> times(static_cast<size_t>(keys));
  for (int k = 0; k < keys; ++k) times[size_t(k)] = float(seconds * k / (keys - 1));
  const int input = accessor(doc, b, times.data(), times.size() * 4, 5126, times.size(), "SCALAR", 0);
  doc["accessors"][input]["min"] = {times.front()};
  doc["accessors"][input]["max"] = {times.back()};
  json anim = {{"name", "bend"}};
  for (int j = 1; j < joint_count; ++j) {
    std::vector<float> q;
    for (float t : times) {
      const double a = std::sin(M_PI * t + j);
      q.insert(q.end(), {0, 0, float(std::sin(a / 2)), float(std::cos(a / 2))});
    }
    const int output = accessor(doc, b, q.data(), q.size() * 4, 5126, times.size(), "VEC4", 0);
    anim["samplers"].push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
    anim["channels"].push_back(
        {{"sampler", j - 1}, {"target", {{"node", 1 + j}, {"path", "rotation"}}}});
  }
  doc["animations"].push_back(anim);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s OUT.glb VERTICES [PARTS [SECONDS [JOINTS]]]\n", argv[0]);
    return 2;
  }
  const long vertices = std::atol(argv[2]);
  const int parts = argc > 3 ? std::atoi(argv[3]) : 1, joints = argc > 5 ? std::atoi(argv[5]) : 4;
  const double seconds = argc > 4 ? std::atof(argv[4]) : 2;
  if (vertices < 20 || parts < 1 || parts > 10000 || joints < 2 || joints > 255 || !(seconds > 0)) {
    std::fprintf(stderr, "bad arguments\n");
    return 2;
  }
  json doc = {{"asset", {{"version", "2.0"}, {"generator", "volskin_make_character"}}}, {"scene", 0}};
  doc["scenes"] = {{{"nodes", {0, 1}}}};
  doc["nodes"].push_back({{"name", "body"}, {"mesh", 0}, {"skin", 0}});
  std::vector<float> ibm;
  json skin_joints = json::array();
  for (int j = 0; j < joints; ++j) {
    json node = {{"name", "joint" + std::to_string(j)}};
    if (j > 0) node["translation"] = {2.0 / joints, 0, 0};
    if (j + 1 < joints) node["children"] = {2 + j};
    doc["nodes"].push_back(node);
    skin_joints.push_back(1 + j);
    for (int k = 0; k < 16; ++k) ibm.push_back(k % 5 == 0 ? 1.0f : 0.0f);
    ibm[size_t(j) * 16 + 12] = float(-2.0 * j / joints);
  }
  volskin::GlbBuilder b;
  doc["meshes"] = {{{"name", "tubes"}, {"primitives", json::array()}}};
  const double per_part = double(vertices) / parts;
  const int segments = std::clamp(int(std::lround(std::sqrt(per_part / 2))), 6, 512);
  const int rings = std::max(2, int(std::lround((per_part - 2) / (segments + 1))));
  const int grid = int(std::ceil(std::sqrt(double(parts))));
  const double radius = parts == 1 ? 0.25 : 0.1;
  size_t nv = 0, nt = 0;
  for (int p = 0; p < parts; ++p) {
    const Part part = tube(rings, segments, radius, 0.3 * (p % grid), 0.3 * (p / grid), joints);
    nv += part.pos.size() / 3, nt += part.tris.size() / 3;
    add_primitive(doc, b, part);
  }
  const int ibm_acc = accessor(doc, b, ibm.data(), ibm.size() * 4, 5126, size_t(joints), "MAT4", 0);
  doc["skins"] = {{{"joints", skin_joints}, {"inverseBindMatrices", ibm_acc}, {"skeleton", 1}}};
  add_animation(doc, b, joints, seconds);
  b.pad();
  doc["buffers"] = {{{"byteLength", b.bin().size()}}};
  for (const auto& v : b.views()) {
    json view = {{"buffer", 0}, {"byteOffset", v.offset}, {"byteLength", v.length}};
    if (v.target) view["target"] = v.target;
    doc["bufferViews"].push_back(view);
  }
  const std::string glb = volskin::GlbBuilder::container(doc.dump(), b.bin());
  std::ofstream(argv[1], std::ios::binary).write(glb.data(), std::streamsize(glb.size()));
  std::printf("%s: %zu vertices, %zu triangles, %d primitives, %d joints, %g s\n", argv[1], nv, nt, parts, joints,
              seconds);
  return 0;
}
