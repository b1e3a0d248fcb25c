#include "usage_errors.h"

#include <algorithm>
#include <charconv>
#include <vector>

namespace cli {
namespace {

// "--format", "-o", ... of `app`, and the options every command has.
std::vector<std::string> flag_names(const CLI::App& app) {
  std::vector<std::string> names = {"--help", "-h"};
  for (const CLI::Option* o : app.get_options()) {
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
  }
  return names;
}

// " (did you mean X?)" for the closest of `names`, when it is close.
std::string suggestion(const std::string& given, const std::vector<std::string>& names) {
  std::string best;
  size_t best_d = std::string::npos;
  for (const std::string& n : names) {
    const size_t d = edit_distance(given, n);
    if (d < best_d) best_d = d, best = n;
  }
  const size_t limit = std::max<size_t>(2, given.size() / 3);
  return best_d <= limit ? " (did you mean " + best + "?)" : "";
}

bool is_number(const std::string& s) {
  double x;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string explain_usage_error(const CLI::App& app, int argc, char** argv) {
  if (argc < 2) return "";
  const std::string first = argv[1];
  std::vector<std::string> commands;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) commands.push_back(sub->get_name());
  if (first.empty() || first[0] != '-') {
    if (std::find(commands.begin(), commands.end(), first) != commands.end()) {
      const CLI::App* sub = app.get_subcommand(first);
      const std::vector<std::string> names = flag_names(*sub);
      for (int i = 2; i < argc; ++i) {
        std::string arg = argv[i];
        if (arg.size() < 2 || arg[0] != '-' || arg == "--" || is_number(arg)) continue;
        arg = arg.substr(0, arg.find('='));
        // -qq and the like: short flags combined.
        if (arg[1] != '-' && arg.size() > 2 &&
            std::all_of(arg.begin() + 1, arg.end(), [&](char c) {
              return std::find(names.begin(), names.end(), std::string("-") + c) != names.end();
            }))
          continue;
        if (std::find(names.begin(), names.end(), arg) == names.end())
          return "unknown option '" + arg + "' for 'volskin " + first + "'" + suggestion(arg, names) +
                 "; see volskin " + first + " --help";
      }
      return "";
    }
    std::string list;
    for (const std::string& c : commands) list += (list.empty() ? "" : ", ") + c;
    return "unknown command '" + first + "' (commands: " + list + ")" + suggestion(first, commands);
  }
  return "";
}

}  // namespace cli
