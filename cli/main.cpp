// volskin command line: parses arguments, calls the library, prints.
// Exit codes: 0 success, 2 bad input or usage, 1 internal error, 130 interrupted.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <iostream>

#include "commands.h"
#include "usage_errors.h"
#include "volskin/errors.h"

namespace cli {
std::atomic<bool> g_bake_writing{false};
}

namespace {

std::atomic<bool> g_cancel{false};
// Set while `bake` runs: once it writes (cli::g_bake_writing) it stops at its
// next check (between frames), so every frame file left is complete. Any other
// time (loading, the rest-time set-up, other commands) a signal ends the
// process at once, with the same exit code: nothing is written then.
std::atomic<bool> g_bake_stops_itself{false};
// The exit code of a signal that ends the process at once: 75 (worth
// retrying) for `bake --task`, which a farm runs; 130 otherwise.
std::atomic<int> g_signal_exit{130};

extern "C" void on_signal(int) {
  g_cancel = true;
  if (g_bake_stops_itself && cli::g_bake_writing) return;
  static const char message[] = "\nvolskin: interrupted\n";
  static const char retry[] = "\nvolskin: interrupted (worth retrying: exit 75)\n";
  const bool task = g_signal_exit.load() == 75;
  ssize_t ignored = ::write(STDERR_FILENO, task ? retry : message, task ? sizeof retry - 1 : sizeof message - 1);
  (void)ignored;
  ::_exit(g_signal_exit.load());
}

// Installed before main() (after the libraries' own initialisers), so that
// SIGINT/SIGTERM exit 130 from as early as volskin's own code runs: only the
// dynamic loader's first milliseconds are not covered.
__attribute__((constructor)) void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // reads and writes carry on; the bake checks g_cancel
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int run(int argc, char** argv) {
  CLI::App app{"volskin: constant-volume baking of skinned glTF 2.0 characters"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "volskin 0.1.0");
  const cli::Command bake = cli::add_bake(app, g_cancel);
  const cli::Command diff = cli::add_diff(app);
  const cli::Command info = cli::add_info(app);
  const cli::Command plan = cli::add_plan(app);
  const cli::Command merge = cli::add_merge(app);
  const cli::Command report = cli::add_report(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0) {
      const std::string why = cli::explain_usage_error(app, argc, argv);
      if (!why.empty()) {
        std::cerr << "volskin: error: " << why << "\n";
        return 2;
      }
    }
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (app.got_subcommand("diff")) return diff();
  if (app.got_subcommand("info")) return info();
  if (app.got_subcommand("plan")) return plan();
  if (app.got_subcommand("merge")) return merge();
  if (app.got_subcommand("report")) return report();
  // Ctrl-C stops between frames: every frame file is complete or absent.
  g_bake_stops_itself = true;
  if (g_cancel) throw volskin::Interrupted("interrupted");
  return bake();
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 2; i < argc && std::string(argv[1]) == "bake"; ++i)
    if (std::string(argv[i]).rfind("--task", 0) == 0) g_signal_exit = 75;
  // For `diff`, 1 means "differs" (as diff(1)): any failure is trouble, 2.
  const bool diffing = argc > 1 && std::string(argv[1]) == "diff";
  try {
    return run(argc, argv);
  } catch (const volskin::LimitError& e) {
    std::cerr << "volskin: error: " << e.what() << " (" << cli::flag_for_option(e.option()) << " raises the limit)\n";
    return 2;
  } catch (const volskin::OptionError& e) {
    std::cerr << "volskin: error: " << cli::flag_for_option(e.option()) << ": " << e.problem() << "\n";
    return 2;
  } catch (const volskin::InputError& e) {
    std::cerr << "volskin: error: " << e.what() << "\n";
    return 2;
  } catch (const volskin::Interrupted&) {
    std::cerr << "\nvolskin: interrupted; the frames written are complete, no report was written\n";
    return 130;
  } catch (const volskin::OutputError& e) {
    std::cerr << "volskin: error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "volskin: internal error: out of memory\n";
    return diffing ? 2 : 1;
  } catch (const std::exception& e) {
    std::cerr << "volskin: internal error: " << e.what() << "\n";
    return diffing ? 2 : 1;
  }
}
