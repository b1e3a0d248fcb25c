// The CLI's subcommands: each registers its options on the CLI11 app and, when
// parsed, calls the library and prints. Exit codes: 0 success, 2 bad input or
// usage, 1 internal error (main.cpp maps exceptions); diff as diff(1).
#pragma once

#include <CLI/CLI.hpp>

#include <atomic>
#include <functional>
#include <string>

#include "volskin/diff.h"

namespace cli {

/// A subcommand after parsing: runs it and returns the exit code.
using Command = std::function<int()>;

Command add_bake(CLI::App& app, const std::atomic<bool>& cancel);

/// True once a bake writes its output folder (from BakeOptions::on_start on):
/// a signal then stops it between frames (every frame file left complete),
/// and one after its report is written is left to the bake's next check. Before that -- loading, the rest-time set-up (CoR centres,
/// smoothing, factorisation, hole filling) -- nothing is written yet, and a
/// signal ends the process at once.
extern std::atomic<bool> g_bake_writing;
Command add_diff(CLI::App& app);
Command add_info(CLI::App& app);
Command add_plan(CLI::App& app);   // plan_command.cpp
Command add_merge(CLI::App& app);  // merge_command.cpp
Command add_report(CLI::App& app);  // report_command.cpp: the HTML page of a bake

/// The diff summary lines (shared by `diff` and `bake --check`).
void print_diff(const volskin::DiffResult& r, const volskin::DiffOptions& opt);

/// --tolerance-position, --tolerance-position-relative, --tolerance-volume on `app`.
void add_tolerance_options(CLI::App* app, volskin::DiffOptions& options);

/// The CLI's spelling of a library option name in messages ("fps" -> "--fps").
std::string flag_for_option(const std::string& option);

}  // namespace cli
