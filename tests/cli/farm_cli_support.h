// What the farm's CLI tests share: plan a farm, run its tasks.
#pragma once

#include <doctest/doctest.h>

#include <string>

#include "test_support.h"

namespace test {

inline std::string quoted(const std::string& s) { return "\"" + s + "\""; }

/// Plans `inputs` into `farm` in chunks of `chunk`; returns the task count.
inline size_t plan_farm(const std::string& inputs, const std::string& farm, size_t chunk, const std::string& extra = "") {
  std::string out;
  REQUIRE(run_cli("plan " + inputs + " -o " + quoted(farm) + " --chunk " + std::to_string(chunk) + " " + extra, &out) == 0);
  return std::stoul(out);
}

/// Runs tasks 0 .. tasks - 1 of the farm's plan, each expected to succeed.
inline void run_farm_tasks(const std::string& farm, size_t tasks) {
  for (size_t i = 0; i < tasks; ++i) {
    std::string out;
    CHECK_MESSAGE(run_cli("bake -q --task " + std::to_string(i) + " " + quoted(farm + "/plan.jsonl"), &out) == 0, out);
  }
}

}  // namespace test
