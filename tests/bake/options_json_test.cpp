// BakeOptions to JSON and back (bake_options.h), and a farm plan storing them.
#include <doctest/doctest.h>

#include <filesystem>

#include "test_support.h"
#include "volskin/bake_options.h"
#include "volskin/baker.h"
#include "volskin/errors.h"
#include "volskin/farm.h"
#include "volskin/gltf.h"
#include "volskin/option_names.h"

using namespace volskin;

namespace {

// Options with every concern away from its defaults.
BakeOptions unusual() {
  BakeOptions o;
  o.skinning.method = SkinningMethod::Cor;
  o.skinning.cor_sigma = 0.4;
  o.skinning.cor_slide = false;
  o.correction.method = CorrectionMethod::Normal;
  o.correction.weighting = Weighting::JointTimesAttribute;
  o.correction.p = 0.1 + 0.2;  // not a short decimal: read back to the same double
  o.correction.constraint = VolumeConstraint::Region;
  o.correction.contact = ContactMode::Plane;
  o.correction.gamma_attribute = "COLOR_0.r";
  o.reference = ReferenceVolume::FirstFrame;
  o.exact_check = ExactCheck::Cgal;
  o.threads = 3;
  o.animation = "Walk";
  o.fps = 24;
  o.start_time = 0.5;
  o.frames = {1, 2, 3, 9};
  o.output_dir = "out/walk";
  o.format = OutputFormat::Vat;
  o.vat.precision = ExrPrecision::Float;
  o.vat.max_width = 512;
  o.axes.z_up = true;
  o.axes.scale = 100;
  o.max_frames = 77;
  o.max_output_bytes = uint64_t(3) << 40;
  return o;
}

}  // namespace

TEST_CASE("options written to JSON read back to the same options") {
  const BakeOptions o = unusual();
  const BakeOptions back = options_from_json(options_to_json(o), "test");
  CHECK(options_to_json(back) == options_to_json(o));
  CHECK(back.correction.p == o.correction.p);
  CHECK(back.skinning.method == SkinningMethod::Cor);
  CHECK(back.correction.contact == ContactMode::Plane);
  CHECK(back.format == OutputFormat::Vat);
  CHECK(back.frames == o.frames);
  CHECK(std::isnan(back.end_time));
  CHECK(back.last_frame == SIZE_MAX);
  CHECK(back.max_output_bytes == o.max_output_bytes);
  CHECK(options_to_json(o) != options_to_json(BakeOptions{}));
  // Left out: the defaults.
  CHECK(options_to_json(options_from_json("{}", "test")) == options_to_json(BakeOptions{}));
  CHECK(options_from_json(R"({"model":{"correction":{"mu":3}}})", "test").correction.mu == 3);
}

TEST_CASE("options JSON that is wrong names the file and the member") {
  auto problem = [](const std::string& text) -> std::string {
    try {
      options_from_json(text, "plan.jsonl");
    } catch (const InputError& e) {
      CHECK(e.file() == "plan.jsonl");
      return e.field() + ": " + e.problem();
    }
    return "accepted";
  };
  CHECK(problem("[1]").find("not a JSON object") != std::string::npos);
  CHECK(problem(R"({"model":{"correction":{"mew":3}}})") == "model.correction.mew: is not an option volskin knows");
  CHECK(problem(R"({"modle":{}})") == "modle: is not an option volskin knows");
  CHECK(problem(R"({"model":{"correction":{"p":"two"}}})").find("model.correction.p") == 0);
  CHECK(problem(R"({"model":{"skinning":{"method":"lbz"}}})") ==
        "model.skinning.method: is not one of lbs, dqs or cor");
  CHECK(problem(R"({"output":{"format":"fbx"}})").find("output.format") == 0);
  CHECK(problem(R"({"model":{"threads":-1}})").find("model.threads") == 0);
  CHECK(problem(R"({"limits":{"max_instancing":5000000000}})") == "limits.max_instancing: is out of range");
  CHECK(problem(R"({"selection":{"frames":[1,-2]}})").find("selection.frames") == 0);
}

TEST_CASE("every value of an option enum has one written name") {
  CHECK(std::string(option_name(ExactCheck::Fast)) == "fast");  // "on" is read, not written
  CHECK(*find_option_value<ExactCheck>("on") == ExactCheck::Fast);
  CHECK(std::string(option_name(ReferenceVolume::FirstFrame)) == "first-frame");
  CHECK(find_option_value<SkinningMethod>("LBS") == nullptr);
}

TEST_CASE("a farm plan stores its bake options, and a library reads them back") {
  const std::string dir = test::scratch_dir("plan_options");
  BakeOptions o;
  o.output_dir = dir;
  o.correction.mu = 7;
  o.skinning.method = SkinningMethod::Dqs;
  o.last_frame = 9;
  FarmPlan plan = plan_farm({test::testdata("elbow.gltf")}, o, 4, {"--mu", "7", "--skinning", "dqs"});
  write_manifest(plan, false);
  const FarmPlan back = read_manifest(dir);
  REQUIRE(back.has_options);
  CHECK(options_to_json(back.options) == options_to_json(plan.options));
  CHECK(back.options.correction.mu == 7);
  CHECK(back.options.skinning.method == SkinningMethod::Dqs);
  CHECK(back.tasks.size() == 3);
}

TEST_CASE("a library bakes and merges a rig plan from its manifest alone, on one Baker") {
  const std::string dir = test::scratch_dir("plan_manifest_alone");
  BakeOptions o;
  o.output_dir = dir;
  o.format = OutputFormat::Rig;
  o.last_frame = 11;
  write_manifest(plan_farm({test::testdata("elbow.gltf")}, o, 4, {"--format", "rig"}), false);
  const FarmPlan plan = read_manifest(dir);
  REQUIRE(plan.has_options);
  REQUIRE(plan.tasks.size() == 3);
  const Character ch = load_character(plan.tasks[0].input);
  const Baker baker(ch, plan.options);
  for (const FarmTask& t : plan.tasks) CHECK(bake_task(baker, plan.options, t).frames == t.last + 1 - t.first);
  const std::vector<std::string> merged = merge_farm(dir);  // the manifest's options: no front end's
  REQUIRE(merged.size() == 1);
  CHECK(std::filesystem::exists(std::filesystem::path(merged[0]) / "volume.csv"));
}
