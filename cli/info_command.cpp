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
  bool no_exact = false, close_holes = false;
};

}  // namespace

Command add_info(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* info = app.add_subcommand("info", "Describe a character: meshes, skins, animations, components");
  info->add_option("INPUT", args->input, "Rigged glTF 2.0 character (.gltf or .glb)")->required();
  info->add_flag("--no-exact", args->no_exact, "Skip CGAL's exact rest volumes");
  info->add_flag("--close-holes", args->close_holes, "Cap nearly-closed parts as bake --close-holes does");
  return [args] {
    const volskin::Character ch = volskin::load_character(args->input);
    const volskin::Topology topo = volskin::build_topology(ch, {.close_holes = args->close_holes});
    std::cout << volskin::describe(ch, topo, !args->no_exact);
    return 0;
  };
}

}  // namespace cli
