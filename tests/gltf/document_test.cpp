// The glTF seam (gltf/document.h, document_edit.h, json_view.h): what the
// writers ask the document, and that going through it changes no byte.
#include <doctest/doctest.h>

#include <filesystem>

#include "core/file_util.h"
#include "formats/rig/rig_writer.h"
#include "gltf/document.h"
#include "gltf/document_edit.h"
#include "gltf/json_view.h"
#include "gltf/reader.h"
#include "output/glb_sequence.h"
#include "output/gltf_out_support.h"
#include "test_support.h"
#include "volskin/gltf.h"

using namespace volskin;
namespace fs = std::filesystem;

namespace {

// elbow.gltf with asset and mesh extras of every JSON type the parser keeps.
std::string elbow_with_extras(const std::string& dir) {
  std::string text = read_file(test::testdata("elbow.gltf"));
  const std::string extras = R"("extras": {"i": 3, "r": 1.0, "x": 0.1, "big": 1e300, "s": "t",)"
                             R"( "a": [1, 2.5, "u", {"b": true, "f": false}], "o": {"n": -2}},)";
  const size_t asset = text.find("\"asset\"");
  REQUIRE(asset != std::string::npos);
  text.insert(text.find('{', asset) + 1, extras);
  const size_t mesh = text.find("\"primitives\"");
  REQUIRE(mesh != std::string::npos);
  text.insert(mesh, extras);
  for (const char* f : {"elbow.bin"})
    if (fs::exists(test::testdata(f)))
      fs::copy_file(test::testdata(f), dir + "/" + f, fs::copy_options::overwrite_existing);
  const std::string path = dir + "/elbow_extras.gltf";
  write_file_atomic(path, text);
  return path;
}

}  // namespace

TEST_CASE("document: extras read and written back through JSON serialise to the same bytes") {
  const std::string path = elbow_with_extras(test::scratch_dir("document_extras"));
  const std::shared_ptr<GltfDocument> doc = read_gltf_document(path);
  const nlohmann::json extras = asset_extras(*doc);
  REQUIRE(extras.is_object());
  CHECK(extras["i"].is_number_integer());
  CHECK(extras["r"].is_number_float());
  CHECK(extras["a"][3]["b"] == true);
  DocumentEdit plain(*doc), through_json(*doc);
  set_asset_extras(through_json, asset_extras(through_json));
  for (size_t m = 0; m < through_json.mesh_count(); ++m)
    set_mesh_extras(through_json, int(m), mesh_extras(through_json, int(m)));
  CHECK(mesh_extras(through_json, 0) == extras);
  const std::string bin(doc->buffer_bytes(), '\0');
  CHECK(plain.write_glb(bin, "volskin") == through_json.write_glb(bin, "volskin"));
}

TEST_CASE("document: a data: URI image is embedded from the loader's own parse, even loaded from memory") {
  const std::string dir = test::scratch_dir("document_data_uri");
  const std::string file = gltf_test::cesium_with_data_uri_image(dir);
  // A path that names no file: nothing can read the input again.
  const std::string elsewhere = dir + "/not_on_disk.gltf";
  const Character ch = load_character_from_memory(read_file(file), elsewhere);
  REQUIRE(ch.document);
  REQUIRE(ch.document->image_count() == 1);
  CHECK_FALSE(ch.document->image_in_buffer_view(0));
  const RigWriter rig(ch, 0, {ch.clips[0].start, ch.clips[0].end});
  CHECK(rig.warnings().empty());
  const GlbSequenceWriter frames(ch);
  CHECK(frames.warnings().empty());
  CHECK(frames.size() > 209908);  // the JPEG (209,908 bytes) is in the frame
}

TEST_CASE("document: the OBJ writer's material facts") {
  const std::shared_ptr<GltfDocument> doc = read_gltf_document(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  REQUIRE(doc->material_count() == 1);
  const MaterialFacts m = doc->material(0);
  CHECK(m.base_color.size() == 4);
  CHECK(m.has_base_texture);
  CHECK(m.base_image == 0);
  CHECK(doc->primitive_material(0, 0) == 0);
  CHECK(doc->skin_count() == 1);
  CHECK(doc->animation_count() == 1);
}
