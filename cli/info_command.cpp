// `volskin info`: describe a character as volskin sees it.
#include <iostream>
#include <memory>

#include "commands.h"
#include "volskin/gltf.h"
#include "volskin/info.h"
#include "volskin/topology.h"

namespace cli {
namespace {

struct InfoArgs {
  std::string input;
  bool no_exact = false, close_holes = true, json = false, summary = false, quiet = false;
  volskin::LoadLimits limits;
};

}  // namespace

Command add_info(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* info = app.add_subcommand("info", "Describe a character: meshes, skins, animations, components");
  info->add_option("INPUT", args->input, "Rigged glTF 2.0 character (.gltf or .glb)")->required();
  info->add_flag("--no-exact", args->no_exact, "Skip CGAL's exact rest volumes");
  info->add_flag("--close-holes,!--no-close-holes", args->close_holes,
                 "Cap nearly-closed parts as bake does (default on, as bake's)");
  info->add_option("--max-vertices", args->limits.max_vertices,
                   "Refuse a file whose skinned nodes hold more vertices than this in all (default 2^24)");
  info->add_option("--max-instancing", args->limits.max_instancing,
                   "Refuse a file whose skinned nodes instance its vertices more times than this, beyond 65536 "
                   "vertices in all (default 16)");
  auto* json = info->add_flag("--json", args->json, "The same content as one JSON object");
  info->add_flag("--summary", args->summary, "A few lines: counts, animations, parts, extent")->excludes(json);
  info->add_flag("-q,--quiet", args->quiet, "Print nothing but errors: the exit code says whether the file loads");
  return [args] {
    const volskin::Character ch = volskin::load_character(args->input, args->limits);
    const volskin::Topology topo = volskin::build_topology(ch, {.close_holes = args->close_holes});
    const volskin::InfoFormat format = args->json      ? volskin::InfoFormat::Json
                                       : args->summary ? volskin::InfoFormat::Summary
                                                       : volskin::InfoFormat::Text;
    if (!args->quiet) std::cout << volskin::describe(ch, topo, !args->no_exact, format);
    return 0;
  };
}

}  // namespace cli
