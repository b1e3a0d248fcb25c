// The options of `volskin bake`, shared with `volskin plan` (which takes them
// all for its tasks) and `bake --task` (which reads them from a manifest).
#pragma once

#include <CLI/CLI.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bake_output.h"
#include "volskin/bake.h"
#include "volskin/diff.h"
#include "volskin/farm.h"

namespace cli {

struct BakeArgs {
  volskin::BakeOptions options;
  std::vector<std::string> inputs;
  std::string format = "obj", rig_storage = "sparse", oracle = "fast", rig_clips = "all";
  std::string vat_encoding = "offset", vat_precision = "half", vat_normals = "on";
  std::string up = "y";  // --up y|z
  std::string correction = "smooth", weighting = "joint", reference = "scaled", skinning = "lbs", constraint = "part", bend = "off", creases = "spare", cor_slide = "on", contact = "spare";
  std::string frames;  // "A:B", "A:", ":B" or "A", or a farm's "1-3,5,7-20:2"
  std::string check_golden;
  volskin::DiffOptions check;
  Verbosity verbosity;
  size_t task = SIZE_MAX;  // bake --task I MANIFEST: SIZE_MAX for none
  bool skip_existing = false;
  std::string html;          // bake --html FILE (empty with html_given: OUTPUT/report.html)
  bool html_given = false;
  std::vector<std::pair<std::string, std::string>> given;  // the options given (--name, value), for the page
};

/// The bake options (INPUT and -o among them) on `app`, stored in `a`.
void add_options(CLI::App* app, BakeArgs& a);

/// a.options from the parsed names (--format obj -> OutputFormat::Obj, --frames).
void to_options(BakeArgs& a);

/// The plan's bake arguments parsed as `volskin bake` would, for task `t`.
/// Throws InputError naming the manifest's line 1 when they do not parse.
volskin::BakeOptions task_options(const volskin::FarmPlan& plan, const volskin::FarmTask& t);

/// `volskin bake --task I MANIFEST`: task I of the plan with the plan's bake
/// options. Exit 0 done (or skipped with --skip-existing), 2 bad manifest or
/// task (InputError from here), 75 a failure worth retrying (cannot write,
/// interrupted).
int run_task(const BakeArgs& a, const std::atomic<bool>& cancel);

}  // namespace cli
