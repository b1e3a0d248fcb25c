// The shape issue's pieces: the self-intersection count, the bend factor, the
// signed shares of the region constraint, the misplaced measure, and where the
// volume goes back on real characters (region vs part, bend vs rest weighting).
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "correction/bend.h"
#include "correction/contact.h"
#include "correction/corrector_impl.h"
#include "correction/joint_regions.h"
#include "mesh/self_intersections.h"
#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/frame_evaluator.h"
#include "volskin/gltf.h"

using namespace volskin;

namespace {

BakeSummary bake_shape(const Character& ch, const std::string& dir, VolumeConstraint constraint, bool bend,
                       const std::string& animation = "") {
  BakeOptions opt;
  opt.output_dir = test::scratch_dir(dir);
  opt.format = OutputFormat::None;
  opt.quality = true;
  opt.animation = animation;
  opt.skinning.method = SkinningMethod::Lbs;
  opt.correction.method = CorrectionMethod::Smooth;
  opt.correction.constraint = constraint;
  opt.correction.follow_bend = bend;
  return bake(ch, opt);
}

// The mean misplaced over the frames where plain LBS loses at least half the
// clip's worst loss (as scripts/tools/quality_table.py reports it).
double mean_misplaced(const BakeSummary& s) {
  double worst = 0, sum = 0;
  size_t n = 0;
  for (const FrameRow& r : s.rows) worst = std::max(worst, -r.skinned_drift);
  for (const FrameRow& r : s.rows)
    if (-r.skinned_drift >= 0.5 * worst && !std::isnan(r.quality.misplaced)) sum += r.quality.misplaced, ++n;
  return n ? sum / double(n) : NAN;
}

}  // namespace

TEST_CASE("self-intersections: crossing triangles count once, neighbours and apart ones not at all") {
  // Triangle 0 in z = 0; triangle 1 pierces it vertically; triangle 2 shares
  // vertex 0 with triangle 0 and lies in its plane next to it; triangle 3 far away.
  const double pos[] = {0, 0, 0,  2, 0, 0,  0, 2, 0,                  // 0 1 2
                        0.5, 0.5, -1,  0.5, 0.5, 1,  1.5, 0.5, 0,     // 3 4 5
                        -2, 0, 0,  -1, -1, 0,                         // 6 7
                        10, 10, 10,  11, 10, 10,  10, 11, 10};        // 8 9 10
  const uint32_t tris[] = {0, 1, 2, 3, 4, 5, 0, 6, 7, 8, 9, 10};
  CHECK(count_self_intersections(tris, 4, pos) == 1);
  CHECK(count_self_intersections(tris, 1, pos) == 0);
  const uint32_t apart[] = {0, 1, 2, 8, 9, 10};
  CHECK(count_self_intersections(apart, 2, pos) == 0);
}

TEST_CASE("region shares: each region gets back its own change, the rest in proportion, summing to the part's") {
  const double deficit[] = {3, -1, 0};
  double share[3];
  share_deficit(deficit, 3, 4, 1e-12, share);
  CHECK(share[0] + share[1] + share[2] == doctest::Approx(4));
  CHECK(share[1] < 0);  // a region that gained gives it back
  CHECK(share[2] == 0);
  CHECK(share[0] == doctest::Approx(3 + 2 * 3.0 / 4));
  const double none[] = {0, 0};
  double equal[2];
  share_deficit(none, 2, 1, 1e-12, equal);
  CHECK(equal[0] == doctest::Approx(0.5));
}

TEST_CASE("bend factor: 1 - cos of the main joints' relative rotation, a floor where nothing bends") {
  const Character ch = load_character(test::testdata("arm.glb"));
  const Topology topo = build_topology(ch);
  std::vector<double> gamma(topo.welded_count(), 1.0);
  const Component& c = topo.components[topo.closed_components.at(0)];
  const SmoothSystem sys(topo, c, gamma, 10);
  const BendPairs pairs = make_bend_pairs(ch, topo, sys);
  REQUIRE(pairs.pairs.size() >= 2);
  Pose pose = make_pose(ch);
  sample_clip(ch, ch.clips.empty() ? nullptr : &ch.clips[0], 0, pose);
  evaluate_skeleton(ch, pose);
  std::vector<double> beta(sys.free().size()), pair_beta(pairs.pairs.size()), tmp(sys.free().size());
  bend_factors(pairs, sys, pose, 0, beta.data(), pair_beta.data(), tmp.data());
  for (double b : pair_beta) CHECK(b < 1e-9);  // the clip starts straight
  const Clip& clip = ch.clips.at(0);
  sample_clip(ch, &clip, clip.end, pose);  // the elbow at 80 degrees, the wrist straight
  evaluate_skeleton(ch, pose);
  bend_factors(pairs, sys, pose, 0, beta.data(), pair_beta.data(), tmp.data());
  double most = 0, least = 2;
  for (size_t p = 0; p < pairs.pairs.size(); ++p)
    if (pairs.pairs[p].first != pairs.pairs[p].second) most = std::max(most, pair_beta[p]), least = std::min(least, pair_beta[p]);
  MESSAGE("arm at 80 deg: the main-joint pairs' 1 - cos from " << least << " to " << most);
  CHECK(most == doctest::Approx(1 - std::cos(80 * M_PI / 180)).epsilon(0.05));
  CHECK(least < 1e-6);  // the straight wrist
  for (size_t i = 0; i < beta.size(); ++i) CHECK(beta[i] >= 1e-4);
}

TEST_CASE("the default bake is LBS + smooth, one constraint per part, rest-time weighting, holes closed") {
  const BakeOptions o;
  CHECK(o.skinning.method == SkinningMethod::Lbs);
  CHECK(o.correction.method == CorrectionMethod::Smooth);
  CHECK(o.correction.constraint == VolumeConstraint::Part);
  CHECK_FALSE(o.correction.follow_bend);
  CHECK(o.correction.contact == ContactMode::Spare);
  CHECK(o.close_holes);
}

TEST_CASE("misplaced volume: the region constraint puts the volume back where it was lost, part does not") {
  if (!test::shared_assets_available("misplaced volume on CesiumMan and the Fox")) return;
  const Character man = load_character(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  const double region = mean_misplaced(bake_shape(man, "shape_man_region", VolumeConstraint::Region, true));
  const double part = mean_misplaced(bake_shape(man, "shape_man_part", VolumeConstraint::Part, false));
  MESSAGE("CesiumMan misplaced: region + bend " << region << ", part " << part);
  CHECK(region < 0.5 * part);
  const Character fox = load_character(test::asset("Fox/glTF-Binary/Fox.glb"));
  const BakeSummary fox_region = bake_shape(fox, "shape_fox_region", VolumeConstraint::Region, true, "Run");
  const BakeSummary fox_part = bake_shape(fox, "shape_fox_part", VolumeConstraint::Part, false, "Run");
  MESSAGE("Fox Run misplaced: region + bend " << mean_misplaced(fox_region) << ", part " << mean_misplaced(fox_part));
  CHECK(mean_misplaced(fox_region) < mean_misplaced(fox_part));
  for (const BakeSummary* s : {&fox_region, &fox_part})
    for (const FrameRow& r : s->rows) CHECK(std::abs(r.exact_drift) < 1e-12);  // CGAL-checked frames included
}

// New inversions against plain LBS summed over the clip (frames before the
// last, as the table sums them), of a report-only bake with `opt` and quality on.
double clip_new_inversions(const Character& ch, const std::string& dir, BakeOptions opt) {
  opt.output_dir = test::scratch_dir(dir);
  opt.format = OutputFormat::None;
  opt.quality = true;
  const BakeSummary s = bake(ch, opt);
  double sum = 0;
  for (size_t k = 0; k + 1 < s.rows.size(); ++k) sum += s.rows[k].quality.new_inversions;
  if (opt.correction.method != CorrectionMethod::None)
    for (const FrameRow& r : s.rows) CHECK(std::abs(r.exact_drift) < 1e-12);
  return sum;
}

TEST_CASE("spared creases: the squeezed inside of CesiumMan's knees folds less than without") {
  if (!test::shared_assets_available("spared creases on CesiumMan")) return;
  const Character man = load_character(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  BakeOptions opt;
  const double spared = clip_new_inversions(man, "shape_creases_spared", opt);
  opt.correction.spare_creases = false;
  const double kept = clip_new_inversions(man, "shape_creases_kept", opt);
  MESSAGE("CesiumMan new inversions over the clip: creases spared " << spared << ", not " << kept);
  CHECK(spared < kept);
}

TEST_CASE("CoR centres slid to their vertex's level along the bone fold CesiumMan's knees less") {
  if (!test::shared_assets_available("CoR centre sliding on CesiumMan")) return;
  const Character man = load_character(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  BakeOptions opt;
  opt.skinning.method = SkinningMethod::Cor;
  opt.correction.method = CorrectionMethod::None;
  const double slid = clip_new_inversions(man, "shape_cor_slid", opt);
  opt.skinning.cor_slide = false;
  const double le_hodgins = clip_new_inversions(man, "shape_cor_le_hodgins", opt);
  MESSAGE("CesiumMan CoR new inversions over the clip: slid " << slid << ", Le & Hodgins' centres " << le_hodgins);
  CHECK(slid < 0.5 * le_hodgins);
}

// The bundled arm's one part as the smooth solver sees it (joint weighting,
// mu = 10), its contact planes, and its plain LBS frames in welded order.
struct ArmContact {
  Character ch = load_character(test::testdata("arm.glb"));
  Topology topo = build_topology(ch);
  std::vector<std::string> notes;
  std::vector<double> gamma = vertex_gamma(ch, topo, CorrectionOptions{}, notes);
  SmoothSystem sys{topo, topo.components[topo.closed_components.at(0)], gamma, 10};
  ContactPlanes planes = make_contact_planes(ch, topo, sys);
  FrameEvaluator plain{ch, topo, nullptr};

  // Plain LBS at `t` of the first clip, welded.
  std::vector<double> welded_lbs(double t) {
    FrameRow row;
    plain.evaluate(&ch.clips.at(0), t, row);
    std::vector<double> welded(size_t(topo.welded_count()) * 3);
    for (uint32_t w = 0; w < topo.welded_count(); ++w)
      for (int a = 0; a < 3; ++a) welded[w * 3 + uint32_t(a)] = plain.positions()[size_t(topo.representative[w]) * 3 + size_t(a)];
    return welded;
  }
};

TEST_CASE("contact: a vertex that crossed its joint's bisecting plane goes back on it and takes no share") {
  ArmContact arm;
  const Character& ch = arm.ch;
  const SmoothSystem& sys = arm.sys;
  const ContactPlanes& planes = arm.planes;
  REQUIRE(planes.joints.size() >= 1);  // the elbow (the wrist too)
  // The elbow at 80 degrees (the clip's end): LBS's inside pushes through.
  std::vector<double> welded = arm.welded_lbs(ch.clips.at(0).end);
  const std::vector<double> before = welded;
  const Pose& pose = arm.plain.pose();
  std::vector<double> scale(sys.free().size()), scratch(planes.joints.size() * 6);
  const size_t moved = contact_shares(planes, sys, pose, true, welded.data(), scale.data(), scratch.data());
  MESSAGE("arm at 80 deg: " << moved << " of " << sys.free().size() << " free vertices crossed their joint's plane");
  CHECK(moved > 0);
  // Projected again, nothing is across any more and nothing moves further.
  std::vector<double> again = welded, scale_again(scale.size());
  CHECK(contact_shares(planes, sys, pose, true, again.data(), scale_again.data(), scratch.data()) == 0);
  CHECK(again == welded);
  size_t zero = 0, changed = 0;
  for (size_t i = 0; i < sys.free().size(); ++i) {
    CHECK(scale[i] >= 0);
    CHECK(scale[i] <= 1);
    zero += scale[i] == 0;
    const uint32_t w = sys.free()[i];
    changed += welded[w * 3] != before[w * 3] || welded[w * 3 + 1] != before[w * 3 + 1] || welded[w * 3 + 2] != before[w * 3 + 2];
  }
  CHECK(changed == moved);  // only the crossed ones move
  CHECK(zero >= moved);     // and each of those (on the plane now) takes no share
  // The whole bake with contact keeps every frame's volume exact (CGAL-checked frames included).
  BakeOptions opt;
  opt.format = OutputFormat::None;
  for (ContactMode mode : {ContactMode::Spare, ContactMode::Plane}) {
    opt.output_dir = test::scratch_dir(mode == ContactMode::Spare ? "contact_arm_spare" : "contact_arm_plane");
    opt.correction.contact = mode;
    for (const FrameRow& r : bake(ch, opt).rows) CHECK(std::abs(r.exact_drift) < 1e-12);
  }
}

TEST_CASE("contact shares: a limb that does not bend keeps every share, one nearing the plane gives them up") {
  ArmContact arm;
  const Clip& clip = arm.ch.clips.at(0);
  std::vector<double> scale(arm.sys.free().size()), scratch(arm.planes.joints.size() * 6);
  auto shares_at = [&](double t) {
    std::vector<double> welded = arm.welded_lbs(t);
    const std::vector<double> before = welded;
    CHECK(contact_shares(arm.planes, arm.sys, arm.plain.pose(), false, welded.data(), scale.data(), scratch.data()) == 0);
    CHECK(welded == before);  // Spare moves nothing
    return scale;
  };
  const std::vector<double> straight = shares_at(clip.start);  // the clip starts straight
  for (double s : straight) CHECK(s == doctest::Approx(1).epsilon(1e-9));
  const std::vector<double> bent = shares_at(clip.end);
  size_t given_up = 0;
  for (double s : bent) given_up += s == 0;
  MESSAGE("arm at 80 deg: " << given_up << " of " << bent.size() << " free vertices give up their share");
  CHECK(given_up > 0);
  CHECK(given_up < bent.size() / 2);
}

TEST_CASE("contact at CesiumMan's knees: fewer folds than without, volume exact") {
  if (!test::shared_assets_available("contact on CesiumMan")) return;
  const Character man = load_character(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  BakeOptions opt;
  const double spare = clip_new_inversions(man, "shape_contact_spare", opt);  // the default
  opt.correction.contact = ContactMode::Off;
  const double without = clip_new_inversions(man, "shape_contact_off", opt);
  opt.correction.contact = ContactMode::Plane;
  const double plane = clip_new_inversions(man, "shape_contact_plane", opt);
  MESSAGE("CesiumMan new inversions over the clip: contact spare " << spare << ", plane " << plane << ", off " << without);
  CHECK(spare < without);
  CHECK(plane < without);
}
