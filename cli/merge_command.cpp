// `volskin merge DIR`: the chunks of a farm plan's tasks joined into the bake
// folders a one-machine bake writes.
#include <cstdio>
#include <memory>

#include "bake_args.h"
#include "commands.h"
#include "volskin/farm.h"

namespace cli {

Command add_merge(CLI::App& app) {
  auto plan = std::make_shared<std::string>();
  CLI::App* merge = app.add_subcommand("merge", "Join the chunks of a farm plan (volskin plan) into its bake folders");
  merge->add_option("PLAN", *plan, "The plan's folder (the -o of volskin plan) or its plan.jsonl")->required();
  auto quiet = std::make_shared<bool>(false);
  merge->add_flag("-q,--quiet", *quiet, "Print nothing but errors");
  return [plan, quiet] {
    const std::vector<std::string> merged = volskin::merge_farm(*plan, task_options);
    if (*quiet) return 0;
    for (const std::string& folder : merged) std::printf("merged %s\n", folder.c_str());
    if (merged.empty()) std::printf("nothing to merge: every bake folder of %s is merged\n", plan->c_str());
    return 0;
  };
}

}  // namespace cli
