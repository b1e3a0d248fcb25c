#include "test_support.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace fs = std::filesystem;

namespace test {

std::string testdata(const std::string& name) { return std::string(VOLSKIN_TESTDATA) + "/" + name; }
std::string asset(const std::string& relative) { return std::string(VOLSKIN_SHARED_ASSETS) + "/" + relative; }

bool shared_assets_available(const std::string& what) {
  if (fs::is_directory(VOLSKIN_SHARED_ASSETS)) return true;
  std::cout << "SKIPPED: " << what << ": " << VOLSKIN_SHARED_ASSETS
            << " is absent (a user's clone has no ../shared)\n";
  return false;
}

std::string scratch_dir(const std::string& name) {
  const fs::path p = fs::path(VOLSKIN_SCRATCH) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string scratch_path(const std::string& name) { return (fs::path(VOLSKIN_SCRATCH) / name).string(); }

int run_cli(const std::string& args, std::string* output) {
  const std::string cmd = std::string("\"") + VOLSKIN_CLI + "\" " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

volskin::Character rigid_character(const std::vector<double>& positions, const std::vector<uint32_t>& triangles) {
  volskin::Character ch;
  ch.source = "inline";
  ch.nodes.resize(2);
  ch.nodes[0].name = "joint";
  ch.nodes[1].name = "mesh";
  ch.nodes[1].mesh = 0;
  ch.nodes[1].skin = 0;
  ch.node_order = {0, 1};
  volskin::Skin skin;
  skin.joints = {0};
  skin.inverse_bind = {volskin::identity4()};
  ch.skins.push_back(skin);
  ch.joint_count = 1;
  ch.mesh_names = {"mesh"};
  const uint32_t n = uint32_t(positions.size() / 3);
  volskin::Instance inst;
  inst.node = 1;
  inst.mesh = 0;
  inst.skin = 0;
  inst.vertex_count = n;
  inst.triangle_count = uint32_t(triangles.size() / 3);
  ch.instances.push_back(inst);
  volskin::PrimitiveRange prim;
  prim.instance = 0;
  prim.mesh = 0;
  prim.primitive = 0;
  prim.vertex_count = n;
  prim.triangle_count = inst.triangle_count;
  ch.primitives.push_back(prim);
  ch.rest_positions = positions;
  ch.rest_normals.assign(positions.size(), 0.0);
  ch.uvs.assign(size_t(n) * 2, 0.0f);
  ch.has_uv.assign(n, 0);
  ch.has_normal.assign(n, 0);
  ch.triangles = triangles;
  ch.influences_per_vertex = 1;
  ch.influence_joints.assign(n, 0);
  ch.influence_weights.assign(n, 1.0);
  return ch;
}

void add_joint_clip(volskin::Character& ch, volskin::ChannelPath path, std::vector<double> times,
                    std::vector<double> values) {
  volskin::Channel c;
  c.node = 0;
  c.path = path;
  c.width = path == volskin::ChannelPath::Rotation ? 4 : 3;
  c.times = std::move(times);
  c.values = std::move(values);
  volskin::Clip clip;
  clip.start = c.times.front();
  clip.end = c.times.back();
  clip.channels.push_back(std::move(c));
  ch.clips.push_back(std::move(clip));
}

void box(double x0, double y0, double z0, double x1, double y1, double z1, std::vector<double>& p,
         std::vector<uint32_t>& t) {
  const uint32_t b = uint32_t(p.size() / 3);
  for (int i = 0; i < 8; ++i) {
    p.push_back(i & 1 ? x1 : x0);
    p.push_back(i & 2 ? y1 : y0);
    p.push_back(i & 4 ? z1 : z0);
  }
  // Outward (counter-clockwise seen from outside) faces.
  const uint32_t f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (auto& tri : f)
    for (uint32_t k : tri) t.push_back(b + k);
}

}  // namespace test
