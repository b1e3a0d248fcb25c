// The base skinnings through the public header alone (volskin/skinning.h): the
// one-off calls give the Skinner's positions bit for bit, on every frame of
// the bundled characters.
#include <doctest/doctest.h>

#include <vector>

#include "test_support.h"
#include "volskin/gltf.h"
#include "volskin/pose.h"
#include "volskin/skinning.h"

using namespace volskin;

TEST_CASE("skin_lbs, skin_dqs and skin_cor (with cor_centers) give the Skinner's positions") {
  for (const char* name : {"elbow.gltf", "twist.glb"}) {
    CAPTURE(name);
    const Character ch = load_character(test::testdata(name));
    const Clip* clip = find_clip(ch, "");
    REQUIRE(clip);
    const Skinner lbs(ch, {.method = SkinningMethod::Lbs}), dqs(ch, {.method = SkinningMethod::Dqs}),
        cor(ch, {.method = SkinningMethod::Cor});
    const std::vector<double> centers = cor_centers(ch);
    CHECK(centers == cor.centers());
    const Skinner cor_given(ch, {.method = SkinningMethod::Cor}, centers);
    Skinner::Workspace ws = dqs.make_workspace();
    Pose pose = make_pose(ch);
    const size_t n = ch.rest_positions.size();
    std::vector<double> a(n), b(n);
    for (double t : frame_times(clip->start, clip->end, 10)) {
      CAPTURE(t);
      sample_clip(ch, clip, t, pose);
      evaluate_skeleton(ch, pose);
      skin_lbs(ch, pose, a.data());
      lbs.skin(pose, ws, b.data());
      CHECK(a == b);
      skin_dqs(ch, pose, a.data());
      dqs.skin(pose, ws, b.data());
      CHECK(a == b);
      skin_cor(ch, pose, centers, a.data());
      cor.skin(pose, ws, b.data());
      CHECK(a == b);
      cor_given.skin(pose, ws, a.data());
      CHECK(a == b);
    }
  }
}
