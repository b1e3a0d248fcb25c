// Usage errors that name what went wrong: an unknown subcommand names itself
// and the commands there are, a misspelled flag gets "did you mean --format?"
// (CLI11 only says "The following arguments were not expected").
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace cli {

/// The message for a failed parse of `argv` by `app` when it is an unknown
/// subcommand or option ("unknown option '--fromat' for 'volskin bake' (did
/// you mean --format?)"); empty when it is another kind of error.
std::string explain_usage_error(const CLI::App& app, int argc, char** argv);

/// Levenshtein distance, for the suggestions.
size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace cli
