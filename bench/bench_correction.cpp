// Measures what the correction issue asks to report:
//  1. cost of a corrected frame against a plain skinning frame, on a generated
//     100k-vertex elbow (ratios measured in one run);
//  2. how the joint weighting exponents (p, q) localise the displacement on the
//     bundled elbow (share of |u| on vertices with w_max < 0.9, max and RMS |u|).
// Usage: volskin_bench [ELBOW_GLTF] [RINGS SEGMENTS [CHARACTER]] (RINGS 0: localisation only)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "volskin/bake.h"
#include "volskin/frame_evaluator.h"
#include "volskin/correction.h"
#include "volskin/gltf.h"
#include "rig/skinner.h"
#include "rig/skinning.h"
#include "volskin/topology.h"

using namespace volskin;
using Clock = std::chrono::steady_clock;

namespace {

// A closed cylinder along +X (length 2, radius 0.25) with rings x segments side
// vertices and two cap centres, bound to two joints blended around x = 1, bent
// 0 -> 120 deg about Z over 1 s: the bundled elbow at any resolution.
Character big_elbow(int rings, int segments) {
  Character ch;
  ch.source = "generated";
  ch.nodes.resize(3);
  ch.nodes[0].name = "mesh";
  ch.nodes[0].mesh = 0;
  ch.nodes[0].skin = 0;
  ch.nodes[1].name = "upper";
  ch.nodes[1].children = {2};
  ch.nodes[2].name = "lower";
  ch.nodes[2].parent = 1;
  ch.nodes[2].translation = {1, 0, 0};
  ch.node_order = {0, 1, 2};
  Skin skin;
  skin.joints = {1, 2};
  Mat4 lower_ibm = identity4();
  lower_ibm[12] = -1;
  skin.inverse_bind = {identity4(), lower_ibm};
  ch.skins.push_back(skin);
  ch.joint_count = 2;
  ch.mesh_names = {"elbow"};
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double x = 2.0 * r / (rings - 1), phi = 2 * M_PI * s / segments;
      ch.rest_positions.insert(ch.rest_positions.end(), {x, 0.25 * std::cos(phi), 0.25 * std::sin(phi)});
    }
  const uint32_t c0 = uint32_t(rings * segments), c1 = c0 + 1;
  ch.rest_positions.insert(ch.rest_positions.end(), {0, 0, 0, 2, 0, 0});
  auto id = [&](int r, int s) { return uint32_t(r * segments + (s % segments)); };
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s)
      ch.triangles.insert(ch.triangles.end(), {id(r, s), id(r, s + 1), id(r + 1, s + 1), id(r, s), id(r + 1, s + 1), id(r + 1, s)});
  for (int s = 0; s < segments; ++s) {
    ch.triangles.insert(ch.triangles.end(), {c0, id(0, s + 1), id(0, s)});
    ch.triangles.insert(ch.triangles.end(), {c1, id(rings - 1, s), id(rings - 1, s + 1)});
  }
  const uint32_t n = ch.vertex_count();
  ch.rest_normals.assign(size_t(n) * 3, 0.0);
  ch.uvs.assign(size_t(n) * 2, 0.0f);
  ch.has_uv.assign(n, 0);
  ch.has_normal.assign(n, 0);
  ch.influences_per_vertex = 2;
  for (uint32_t v = 0; v < n; ++v) {
    const double x = ch.rest_positions[v * 3];
    const double t = std::min(1.0, std::max(0.0, (x - 0.8) / 0.4));
    const double w = t * t * (3 - 2 * t);
    ch.influence_joints.insert(ch.influence_joints.end(), {0, 1});
    ch.influence_weights.insert(ch.influence_weights.end(), {1 - w, w});
  }
  Instance inst;
  inst.node = 0, inst.mesh = 0, inst.skin = 0;
  inst.vertex_count = n;
  inst.triangle_count = ch.triangle_count();
  ch.instances.push_back(inst);
  PrimitiveRange prim;
  prim.instance = 0, prim.mesh = 0, prim.primitive = 0;
  prim.vertex_count = n;
  prim.triangle_count = inst.triangle_count;
  ch.primitives.push_back(prim);
  Clip clip;
  clip.name = "bend";
  Channel c;
  c.node = 2;
  c.path = ChannelPath::Rotation;
  c.width = 4;
  for (int k = 0; k <= 4; ++k) {
    const double a = M_PI / 180 * 30 * k;
    c.times.push_back(0.25 * k);
    c.values.insert(c.values.end(), {0, 0, std::sin(a / 2), std::cos(a / 2)});
  }
  clip.channels.push_back(c);
  clip.start = 0, clip.end = 1;
  ch.clips.push_back(clip);
  return ch;
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void evaluator_cost(const char* label, const Character& ch, int rounds);

void cost(int rings, int segments) {
  const Character ch = big_elbow(rings, segments);
  const Topology topo = build_topology(ch);
  std::printf("cost: generated elbow, %u vertices, %u triangles, %zu closed component\n", ch.vertex_count(),
              ch.triangle_count(), topo.closed_components.size());
  const auto times = frame_times(0, 1, 30);
  Pose pose = make_pose(ch);
  std::vector<double> pos(size_t(ch.vertex_count()) * 3), welded(size_t(topo.welded_count()) * 3);
  CorrectionOptions axis_opt, normal_opt;
  axis_opt.method = CorrectionMethod::Axis;
  normal_opt.method = CorrectionMethod::Normal;
  const VolumeCorrector axis(ch, topo, axis_opt), normal(ch, topo, normal_opt);
  VolumeCorrector::Workspace ws = axis.make_workspace();
  const double rest = topo.components[0].rest_volume;
  // Only the copies of vertices free to move need writing back.
  std::vector<uint32_t> moving;
  for (uint32_t v = 0; v < ch.vertex_count(); ++v)
    if (axis.gamma()[topo.weld[v]] > 0) moving.push_back(v);

  // Interleave the variants round by round so machine noise hits them alike.
  double t_plain = 0, t_axis = 0, t_normal = 0;
  const int rounds = 5;
  for (int round = 0; round < rounds; ++round) {
    for (int variant = 0; variant < 3; ++variant) {
      const auto start = Clock::now();
      for (double t : times) {
        sample_clip(ch, &ch.clips[0], t, pose);
        evaluate_skeleton(ch, pose);
        skin_positions(ch, pose, pos.data());
        if (variant == 0) continue;
        // What a corrected frame adds: gather to the welded mesh, solve, scatter back.
        gather_welded(topo, pos.data(), welded.data());
        (variant == 1 ? axis : normal).correct(topo.closed_components[0], rest, pose, welded.data(), ws);
        for (uint32_t v : moving)
          std::copy(welded.begin() + long(topo.weld[v]) * 3, welded.begin() + long(topo.weld[v]) * 3 + 3, pos.begin() + long(v) * 3);
      }
      (variant == 0 ? t_plain : variant == 1 ? t_axis : t_normal) += seconds_since(start);
    }
  }
  const double frames = double(rounds * times.size());
  std::printf("  plain LBS frame        %8.3f ms\n", 1e3 * t_plain / frames);
  std::printf("  LBS + axis correction  %8.3f ms   ratio %.2f\n", 1e3 * t_axis / frames, t_axis / t_plain);
  std::printf("  LBS + normal correction%8.3f ms   ratio %.2f\n", 1e3 * t_normal / frames, t_normal / t_plain);
  std::printf("  (%zu of %u vertices free to move with joint weighting p = q = %g)\n", moving.size(), ch.vertex_count(),
              axis_opt.p);
  evaluator_cost("generated elbow", ch, 5);
}

// Whole frames as `volskin bake --oracle off --format none` runs them: pose,
// skin, volumes, target, correction, displacement statistics.
void evaluator_cost(const char* label, const Character& ch, int rounds) {
  const Topology topo = build_topology(ch);
  CorrectionOptions axis_opt, normal_opt, smooth_opt;
  axis_opt.method = CorrectionMethod::Axis;
  normal_opt.method = CorrectionMethod::Normal;
  smooth_opt.method = CorrectionMethod::Smooth;
  auto start_setup = Clock::now();
  const VolumeCorrector axis(ch, topo, axis_opt), normal(ch, topo, normal_opt);
  const double setup_other = seconds_since(start_setup);
  start_setup = Clock::now();
  const VolumeCorrector smooth(ch, topo, smooth_opt);
  const double setup_smooth = seconds_since(start_setup);
  SkinningOptions cor_opt;
  cor_opt.method = SkinningMethod::Cor;
  start_setup = Clock::now();
  const Skinner cor(ch, cor_opt);
  const double setup_cor = seconds_since(start_setup);
  const EvaluatorOptions measured{.oracle = false};  // skin, correct, measure: no exact volume
  EvaluatorOptions with_cor = measured;
  with_cor.skinner = &cor;
  FrameEvaluator e_plain(ch, topo, nullptr, measured), e_axis(ch, topo, &axis, measured),
      e_normal(ch, topo, &normal, measured), e_smooth(ch, topo, &smooth, measured),
      e_default(ch, topo, &smooth, with_cor);
  const Clip& clip = ch.clips[0];
  const auto times = frame_times(clip.start, clip.end, 30);
  double t[5] = {0, 0, 0, 0, 0};
  FrameRow row;
  for (int round = 0; round < rounds; ++round) {
    FrameEvaluator* evals[5] = {&e_plain, &e_axis, &e_normal, &e_smooth, &e_default};
    for (int variant = 0; variant < 5; ++variant) {
      const auto start = Clock::now();
      for (double time : times) evals[variant]->evaluate(&clip, time, row);
      t[variant] += seconds_since(start);
    }
  }
  const double frames = double(rounds * times.size());
  std::printf("whole frame (skin + measure%s), %s, %u vertices:\n", "", label, ch.vertex_count());
  std::printf("  plain      %8.3f ms\n  axis       %8.3f ms   ratio %.2f\n  normal     %8.3f ms   ratio %.2f\n",
              1e3 * t[0] / frames, 1e3 * t[1] / frames, t[1] / t[0], 1e3 * t[2] / frames, t[2] / t[0]);
  std::printf("  smooth     %8.3f ms   ratio %.2f (the default: LBS + smooth, creases spared)\n"
              "  CoR+smooth %8.3f ms   ratio %.2f (the old default)\n",
              1e3 * t[3] / frames, t[3] / t[0], 1e3 * t[4] / frames, t[4] / t[0]);
  std::printf("  set-up: axis + normal %.3f s, smooth (factorisation) %.3f s, CoR centres %.3f s\n", setup_other,
              setup_smooth, setup_cor);
}

void localisation(const std::string& elbow) {
  const Character ch = load_character(elbow);
  const Topology topo = build_topology(ch);
  const size_t width = size_t(ch.influences_per_vertex);
  std::vector<double> wmax(topo.welded_count(), 0.0);
  for (uint32_t w = 0; w < topo.welded_count(); ++w)
    for (size_t k = 0; k < width; ++k) wmax[w] = std::max(wmax[w], ch.influence_weights[topo.representative[w] * width + k]);
  FrameEvaluator plain(ch, topo, nullptr);
  FrameRow row;
  plain.evaluate(&ch.clips[0], 1.0, row);
  std::printf("\nlocalisation on %s at 120 deg (skinned drift %.4f):\n", elbow.c_str(), row.skinned_drift);
  std::printf("  %-7s %-9s %5s %5s %8s  %10s %10s\n", "method", "weighting", "p", "q", "share", "max |u|", "rms |u|");
  struct P { Weighting w; double p, q; };
  const P grid[] = {{Weighting::Uniform, 0, 0},  {Weighting::Joint, 0.2, 0.2}, {Weighting::Joint, 1, 1},
                    {Weighting::Joint, 1, 2},    {Weighting::Joint, 2, 2},     {Weighting::Joint, 5, 5},
                    {Weighting::Joint, 10, 10},  {Weighting::Joint, 15, 15}};
  for (CorrectionMethod m : {CorrectionMethod::Axis, CorrectionMethod::Normal})
    for (const P& g : grid) {
      CorrectionOptions co;
      co.method = m;
      co.weighting = g.w;
      if (g.w == Weighting::Joint) co.p = g.p, co.q = g.q;
      const VolumeCorrector corrector(ch, topo, co);
      FrameEvaluator eval(ch, topo, &corrector);
      FrameRow r;
      eval.evaluate(&ch.clips[0], 1.0, r);
      double near = 0, total = 0, mx = 0, sq = 0;
      for (uint32_t w = 0; w < topo.welded_count(); ++w) {
        const uint32_t v = topo.representative[w];
        double d2 = 0;
        for (int a = 0; a < 3; ++a) {
          const double d = eval.positions()[v * 3 + size_t(a)] - plain.positions()[v * 3 + size_t(a)];
          d2 += d * d;
        }
        total += std::sqrt(d2);
        if (wmax[w] < 0.9) near += std::sqrt(d2);
        mx = std::max(mx, std::sqrt(d2));
        sq += d2;
      }
      std::printf("  %-7s %-9s %5.1f %5.1f %8.4f  %10.6f %10.6f\n", m == CorrectionMethod::Axis ? "axis" : "normal",
                  g.w == Weighting::Joint ? "joint" : "uniform", g.p, g.q, near / total, mx,
                  std::sqrt(sq / topo.welded_count()));
    }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string elbow = argc > 1 ? argv[1] : "testdata/elbow.gltf";
  const int rings = argc > 3 ? std::atoi(argv[2]) : 500, segments = argc > 3 ? std::atoi(argv[3]) : 200;
  if (rings > 0) cost(rings, segments);  // 0: the localisation table only
  if (argc > 4) evaluator_cost(argv[4], load_character(argv[4]), 3);
  localisation(elbow);
  return 0;
}
