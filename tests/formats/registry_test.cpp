// The format registry: one descriptor per OutputFormat, each complete for
// what it declares, and the names the CLI and plans use.
#include <doctest/doctest.h>

#include <set>
#include <string>
#include <vector>

#include "formats/registry.h"
#include "volskin/errors.h"

using namespace volskin;

namespace {

// Whether a descriptor's function is there (doctest cannot print a function pointer).
template <class F>
bool given(F f) {
  return f != nullptr;
}

}  // namespace

TEST_CASE("format registry: every OutputFormat has one descriptor, found by its name") {
  std::set<std::string> names;
  std::set<int> values;
  for (const FormatDescriptor* d : formats()) {
    CHECK(names.insert(d->name).second);
    CHECK(values.insert(int(d->format)).second);
    CHECK(find_format(d->name) == d);
    CHECK(&format_of(d->format) == d);
    CHECK(given(d->make_sink));
    CHECK(std::string(d->help) != "");
    CHECK(output_format(d->name) == d->format);
    CHECK(output_format_name(d->format) == d->name);
  }
  for (OutputFormat f : {OutputFormat::Obj, OutputFormat::Glb, OutputFormat::Rig, OutputFormat::None, OutputFormat::Vat,
                         OutputFormat::Pc2, OutputFormat::Mdd})
    CHECK(values.count(int(f)) == 1);
  CHECK(find_format("exr") == nullptr);
  CHECK_THROWS_AS(output_format("exr"), OptionError);
  CHECK(std::string(formats().back()->name) == "none");
  CHECK(output_format_names() == std::vector<std::string>{"obj", "glb", "rig", "vat", "pc2", "mdd", "none"});
}

TEST_CASE("format registry: what a descriptor declares, it provides") {
  for (const FormatDescriptor* d : formats()) {
    CAPTURE(d->name);
    if (d->frames != FrameRule::Any) CHECK(std::string(d->frames_refusal) != "");
    // Parts written by a farm's tasks are assembled at the merge, and the merge can tell they are there.
    CHECK(given(d->make_part_sink) == given(d->assemble));
    CHECK(given(d->make_part_sink) == given(d->has_parts));
    if (d->assemble_clips) CHECK(given(d->assemble));
    // A format with files: the output guard knows them, diff reads them.
    if (d->format != OutputFormat::None) {
      CHECK(given(d->writes_file));
      CHECK(given(d->open_folder));
    }
  }
  CHECK(format_names([](const FormatDescriptor& d) { return d.farm_refusal == nullptr; }, "or") ==
        "obj, glb, rig, vat or none");
  CHECK(format_names([](const FormatDescriptor& d) { return d.needs_document; }, "and") == "glb, rig and vat");
}

TEST_CASE("format registry: frame files, farm parts and the one file of several clips") {
  std::set<std::string> extensions;
  for (const FormatDescriptor* d : formats()) {
    // A format with frame files reads them back and opens one given alone; no two share an extension.
    CHECK(given(d->frame_file) == given(d->read_frame));
    CHECK(given(d->frame_file) == given(d->open_file));
    CHECK(given(d->frame_file) == (std::string(d->frame_label) != ""));
    if (d->frame_file_alias) CHECK(given(d->frame_file));
    for (const char* ext : {d->frame_file, d->frame_file_alias, d->part_file})
      if (ext) CHECK(extensions.insert(ext).second);
    // Parts come with a part sink; several clips in one file with their assembly.
    CHECK(given(d->part_file) == given(d->make_part_sink));
    CHECK(d->clips_in_one_file == given(d->assemble_clips));
    CHECK(clips_in_one_file(d->format) == d->clips_in_one_file);
    CHECK(output_label(d->format) == d->output_label);
  }
  CHECK(output_label(OutputFormat::None) == "");
  CHECK(output_label(OutputFormat::Rig) == "rig");
  CHECK(output_label(OutputFormat::Obj) == "frames in");
  CHECK(frame_file_extensions(false) == std::vector<std::string>{".obj", ".glb"});
  CHECK(frame_file_extensions(true) == std::vector<std::string>{".obj", ".glb", ".rigdelta", ".vatframe"});
  CHECK(frame_file_format("a/frame_0001.obj") == &format_of(OutputFormat::Obj));
  CHECK(frame_file_format("still.gltf") == &format_of(OutputFormat::Glb));
  CHECK(frame_file_format("frame_0001.rigdelta") == nullptr);
  CHECK(frame_file_format("volume.csv") == nullptr);
}
