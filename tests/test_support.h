// Helpers shared by the tests: data paths from CMake, small meshes, skipping
// with a printed reason.
#pragma once

#include <string>
#include <vector>

#include "volskin/character.h"

namespace test {

// Shell: waits (at most 5 s) until process $pid catches SIGINT and SIGTERM
// (SigCgt in /proc/$pid/status): volskin installs its handlers before main(),
// but a loaded machine (or ASan's start-up) can take longer than any fixed
// sleep to get there, and a signal before it kills the process (143).
inline constexpr const char* kWaitForSignalHandlers =
    "for i in $(seq 1 500); do c=$(awk '/^SigCgt/ {print $2}' /proc/$pid/status 2>/dev/null); "
    "[ -z \"$c\" ] && break; [ $(( 0x$c & 0x4002 )) -eq $(( 0x4002 )) ] && break; sleep 0.01; done; ";


std::string testdata(const std::string& name);
std::string asset(const std::string& relative);  // under ../shared/assets
/// True when ../shared/assets exists; otherwise prints why `what` is skipped.
bool shared_assets_available(const std::string& what);
/// A fresh empty folder under the build tree.
std::string scratch_dir(const std::string& name);
/// The path scratch_dir(name) made, without clearing it.
std::string scratch_path(const std::string& name);
/// Runs the CLI with `args`; returns the exit code, stdout+stderr in `output`.
int run_cli(const std::string& args, std::string* output = nullptr);

/// A Character with one instance and one joint (identity) from raw triangles.
volskin::Character rigid_character(const std::vector<double>& positions, const std::vector<uint32_t>& triangles);

/// Appends a clip with one LINEAR channel on node 0 (the joint of
/// rigid_character); its key range is that of `times`.
void add_joint_clip(volskin::Character& ch, volskin::ChannelPath path, std::vector<double> times,
                    std::vector<double> values);

/// Axis-aligned box [x0,x1]x[y0,y1]x[z0,z1], outward-facing, 8 vertices.
void box(double x0, double y0, double z0, double x1, double y1, double z1, std::vector<double>& positions,
         std::vector<uint32_t>& triangles);

}  // namespace test
