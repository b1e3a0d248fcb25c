// `volskin plan`: the bake options and inputs -> a farm plan (plan.jsonl) and
// its task count; `volskin bake --task I MANIFEST`: one task of it.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <set>

#include "bake_args.h"
#include "commands.h"
#include "volskin/errors.h"
#include "volskin/farm.h"
#include "volskin/gltf.h"

namespace cli {
namespace {

// The exit code of a failure a farm should retry (sysexits.h's EX_TEMPFAIL).
constexpr int kRetry = 75;

struct PlanArgs {
  BakeArgs bake;
  size_t chunk = 0;
};

// The bake options given to `plan`, as `volskin bake` arguments for its tasks:
// all but the inputs, the output, the frames, the clip and --force, which the
// plan turns into its tasks.
std::vector<std::string> task_args(const CLI::App& plan) {
  static const std::set<std::string> planned = {"--output", "--chunk", "--frames", "--start", "--end", "--animation",
                                                "--force",  "--help",  "--quiet",  "--quiet-warnings"};
  std::vector<std::string> args;
  for (const CLI::Option* opt : plan.get_options()) {
    if (opt->get_positional() || opt->count() == 0 || opt->get_lnames().empty()) continue;
    const std::string name = "--" + opt->get_lnames().front();
    if (planned.count(name)) continue;
    // --name=value for options and flags alike (a flag's results are "true"s).
    for (const std::string& value : opt->results()) args.push_back(name + "=" + value);
  }
  return args;
}

int run_plan(PlanArgs& a, const CLI::App& plan) {
  to_options(a.bake);
  if (!a.bake.check_golden.empty())
    throw volskin::OptionError("check", "a plan checks nothing: diff the merged folders against the golden");
  if (a.bake.options.dry_run)
    throw volskin::OptionError("dry_run", "a plan writes only its manifest: bake --dry-run estimates a bake");
  const volskin::FarmPlan p = volskin::plan_farm(a.bake.inputs, a.bake.options, a.chunk, task_args(plan));
  volskin::write_manifest(p, a.bake.options.force);
  if (a.bake.verbosity.summary()) std::printf("%s in %s\n", count_of(p.tasks.size(), "task").c_str(), p.manifest.c_str());
  return 0;
}

// The options a plan writes itself (its tasks' inputs, folders, frames) or
// refuses: never in a header's bake_args.
const std::set<std::string> kNotInBakeArgs = {"--output", "-o", "--frames", "--start", "--end", "--animation", "--force",
                                              "--check", "--report", "--report-components", "--task", "--skip-existing",
                                              "--dry-run", "--help", "-h"};

void check_bake_args(const volskin::FarmPlan& plan) {
  for (const std::string& a : plan.bake_args) {
    const std::string name = a.substr(0, a.find('='));
    if (a.rfind("--", 0) != 0 || kNotInBakeArgs.count(name))
      throw volskin::InputError(plan.manifest, "line 1", "bake_args: '" + a + "' is not an option a plan passes to its tasks");
  }
}

}  // namespace

volskin::BakeOptions task_options(const volskin::FarmPlan& plan, const volskin::FarmTask& t) {
  check_bake_args(plan);
  BakeArgs b;
  CLI::App app;
  add_options(&app, b);
  std::vector<std::string> args = plan.bake_args;
  args.insert(args.end(), {t.input, "-o", t.folder});
  std::reverse(args.begin(), args.end());  // CLI11 takes them from the back
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    throw volskin::InputError(plan.manifest, "line 1", std::string("bake_args: ") + e.what());
  }
  to_options(b);
  volskin::check_task_options(plan, t, b.options);
  return b.options;
}

namespace {

int bake_one_task(const BakeArgs& a, const std::atomic<bool>& cancel) {
  if (a.inputs.size() != 1) throw volskin::OptionError("task", "takes one plan: volskin bake --task I MANIFEST");
  const volskin::FarmPlan plan = volskin::read_manifest(a.inputs[0]);
  if (a.task >= plan.tasks.size())
    throw volskin::InputError(plan.manifest, "", "has tasks 0-" + std::to_string(plan.tasks.size() - 1) + ": no task " +
                                                     std::to_string(a.task));
  const volskin::FarmTask& t = plan.tasks[a.task];
  const std::string label = "task " + std::to_string(t.index) + ": ";
  if (a.skip_existing && volskin::task_done(t)) {
    if (a.verbosity.summary()) std::printf("%s%s is done, skipped\n", label.c_str(), t.chunk().c_str());
    return 0;
  }
  volskin::BakeOptions o = task_options(plan, t);
  o.cancel = &cancel;
  if (a.options.threads) o.threads = a.options.threads;
  const volskin::Character ch = volskin::load_character(t.input, {o.max_vertices, o.max_instancing});
  if (cancel) throw volskin::Interrupted("interrupted");
  const Verbosity& v = a.verbosity;
  Progress progress(v.progress() && ::isatty(STDERR_FILENO), label);
  o.on_start = [&](const volskin::BakeSummary& s) {
    g_bake_writing = true;
    print_start(s, v);
    print_estimate(o, s, v, label);
  };
  const volskin::BakeSummary s = volskin::bake_task(ch, o, t, [&](size_t done, size_t total) { progress(done, total); });
  print_end(o, s, v, label);
  return 0;
}

}  // namespace

int run_task(const BakeArgs& a, const std::atomic<bool>& cancel) {
  try {
    return bake_one_task(a, cancel);
  } catch (const volskin::OutputError& e) {
    std::cerr << "volskin: error: " << e.what() << " (worth retrying: exit 75)\n";
    return kRetry;
  } catch (const volskin::Interrupted&) {
    std::cerr << "\nvolskin: interrupted; the task's chunk was not written (worth retrying: exit 75)\n";
    return kRetry;
  }
}

Command add_plan(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* plan = app.add_subcommand("plan", "Plan a farm bake: tasks of at most --chunk frames in OUTPUT/plan.jsonl");
  add_options(plan, args->bake);
  plan->add_option("--chunk", args->chunk, "Frames a task bakes at most (REQUIRED)")->required();
  return [args, plan] { return run_plan(*args, *plan); };
}

}  // namespace cli
