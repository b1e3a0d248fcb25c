// A farm's files are checked before they are trusted: the folders a manifest
// names stay under the plan's folder, the inputs are the files planned, the
// header's options are those `plan` accepts.
#include "farm/farm_checks.h"

#include <cstdio>
#include <fstream>
#include <vector>

#include "core/file_util.h"
#include "formats/registry.h"
#include "volskin/errors.h"
#include "volskin/farm.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

std::string line_of(const FarmTask& t) { return "line " + std::to_string(t.index + 2); }

}  // namespace

std::string farm_folder_problem(const fs::path& root, const std::string& folder) {
  if (folder.empty()) return "'folder' is empty";
  if (folder.find('\0') != std::string::npos) return "'folder' holds a NUL byte";
  if (folder.size() > 1024) return "'folder' is longer than 1024 characters";
  if (fs::path(folder).is_absolute()) return "'folder' is an absolute path: a plan's folders are under its own folder";
  if (!strictly_under(root, root / folder)) return "'folder' " + folder + " is not under the plan's folder " + root.string();
  return "";
}

std::string file_fingerprint(const std::string& path, uint64_t& bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read the file");
  uint64_t h = 14695981039346656037ull;
  std::vector<char> buf(1 << 20);
  bytes = 0;
  while (in) {
    in.read(buf.data(), std::streamsize(buf.size()));
    const std::streamsize n = in.gcount();
    for (std::streamsize i = 0; i < n; ++i) h = (h ^ uint8_t(buf[size_t(i)])) * 1099511628211ull;
    bytes += uint64_t(n);
  }
  if (in.bad()) throw InputError(path, "", "cannot read the file");
  char text[40];
  std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return text;
}

void check_task_input(const FarmTask& t) {
  std::error_code ec;
  if (!fs::is_regular_file(t.input, ec))
    throw InputError(t.manifest, line_of(t), "the input " + t.input + " is not a file (plan again)");
  uint64_t bytes = 0;
  const std::string hash = file_fingerprint(t.input, bytes);
  if (bytes != t.input_bytes || hash != t.input_hash)
    throw InputError(t.manifest, line_of(t), "the input " + t.input + " has changed since the plan (" +
                                                 std::to_string(bytes) + " bytes " + hash + ", planned " +
                                                 std::to_string(t.input_bytes) + " bytes " + t.input_hash +
                                                 "): plan and bake again");
}

void check_task_paths(const FarmTask& t) {
  const fs::path folder(t.folder), chunks = folder / kChunksFolderName;
  for (const fs::path& p : {folder, chunks, fs::path(t.chunk())}) {
    std::error_code ec;
    if (fs::is_symlink(p, ec))
      throw InputError(t.manifest, line_of(t), p.string() + " is a symbolic link: a farm's folders are real folders");
    if (!strictly_under(t.farm, p))
      throw InputError(t.manifest, line_of(t), p.string() + " is not under the plan's folder " + t.farm);
  }
}

void check_task_options(const FarmPlan& plan, const FarmTask& t, const BakeOptions& o) {
  try {
    validate(o);
  } catch (const OptionError& e) {
    throw InputError(plan.manifest, "line 1", "bake_args: " + e.option() + ": " + e.problem());
  }
  if (!o.report_path.empty() || !o.component_report_path.empty())
    throw InputError(plan.manifest, "line 1", "bake_args: --report and --report-components are not a plan's options "
                                              "(each bake folder holds its volume.csv)");
  const std::string format = format_of(o.format).name;
  if (format != plan.format)
    throw InputError(plan.manifest, "line 1", "bake_args give the format " + format +
                                              ", the header's \"format\" is " + plan.format);
  if (t.last >= o.max_frames)
    throw InputError(plan.manifest, line_of(t), "'last' " + std::to_string(t.last) + " is past --max-frames (" +
                                                    std::to_string(o.max_frames) + ")");
}

}  // namespace volskin
