// One error base: everything the library throws is a volskin::Error (but
// std::bad_alloc), so that `catch (const volskin::Error&)` is enough.
#include <doctest/doctest.h>

#include <atomic>
#include <filesystem>
#include <functional>
#include <type_traits>

#include "core/file_util.h"
#include "formats/vat/vat_layout.h"
#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"

using namespace volskin;
namespace fs = std::filesystem;

static_assert(std::is_base_of_v<std::runtime_error, Error>);
static_assert(std::is_base_of_v<Error, InputError> && std::is_base_of_v<Error, OptionError> &&
              std::is_base_of_v<Error, LimitError> && std::is_base_of_v<Error, OutputError> &&
              std::is_base_of_v<Error, Interrupted> && std::is_base_of_v<Error, InternalError>);

namespace {

// `f` throws; a handler for volskin::Error catches it, and it is an E whose
// message contains `text`.
template <class E>
void caught_as_error(const std::function<void()>& f, const std::string& text) {
  bool caught = false;
  try {
    f();
  } catch (const Error& e) {
    caught = true;
    CHECK(dynamic_cast<const E*>(&e) != nullptr);
    CHECK(std::string(e.what()).find(text) != std::string::npos);
  }
  CHECK(caught);
}

Character unit_box() {
  std::vector<double> p;
  std::vector<uint32_t> t;
  test::box(0, 0, 0, 1, 1, 1, p, t);
  return test::rigid_character(p, t);
}

BakeOptions into(const std::string& dir) {
  BakeOptions opt;
  opt.output_dir = dir;
  opt.threads = 1;
  return opt;
}

}  // namespace

TEST_CASE("catching volskin::Error catches bad input, a bad option, a work limit, unwritable output, a cancel") {
  caught_as_error<InputError>([] { load_character(test::testdata("no_such_file.gltf")); }, "no_such_file.gltf");
  const Character box = unit_box();
  BakeOptions opt = into(test::scratch_path("error_base_fps"));
  opt.fps = 0;
  caught_as_error<OptionError>([&] { bake(box, opt); }, "fps");
  const Character elbow = load_character(test::testdata("elbow.gltf"));
  opt = into(test::scratch_path("error_base_limit"));
  opt.format = OutputFormat::None;
  opt.max_frames = 2;
  caught_as_error<LimitError>([&] { bake(elbow, opt); }, "frames");
  const std::string file = test::scratch_dir("error_base_output") + "/a_file";
  write_file_atomic(file, "not a folder");
  caught_as_error<OutputError>([&] { bake(box, into(file + "/frames")); }, "a_file");
  std::atomic<bool> cancel{true};
  opt = into(test::scratch_path("error_base_cancel"));
  opt.cancel = &cancel;
  caught_as_error<Interrupted>([&] { bake(box, opt); }, "interrupted");
}

TEST_CASE("internal errors are volskin::InternalError, with the messages they had") {
  // Glb output of a Character built in memory (no input document).
  const Character box = unit_box();
  BakeOptions opt = into(test::scratch_path("error_base_glb"));
  opt.format = OutputFormat::Glb;
  caught_as_error<InternalError>([&] { bake(box, opt); },
                                 "bake: glb, rig and vat output need the character's input document (load_character)");
  // Library internals used out of order.
  caught_as_error<InternalError>([] { make_vat_layout(10, 0); }, "make_vat_layout: no frames");
  caught_as_error<InternalError>([] { frame_times(0, 1e12, 1e3); }, "frame_times: too many frames");
}
