#include "bake/output_guard.h"

#include <filesystem>

#include "gltf/document.h"
#include "formats/registry.h"
#include "output/bake_folder.h"
#include "volskin/errors.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

std::string percent_decoded(const std::string& s) {
  std::string out;
  auto hex = [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; };
  for (size_t i = 0; i < s.size(); ++i)
    if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) && hex(s[i + 2])) {
      out += char(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  return out;
}

void add_uri(const fs::path& folder, const std::string& uri, std::vector<std::string>& files) {
  if (uri.empty() || uri.rfind("data:", 0) == 0 || uri.find('\0') != std::string::npos) return;
  files.push_back((folder / uri).string());
  files.push_back((folder / percent_decoded(uri)).string());
}

// Would the bake of `opt` write a file named `name` into its output folder?
bool written_name(const std::string& name, const Character& ch, const BakeOptions& opt) {
  if (name == kReportFileName || name == kBakeRecordFileName) return true;
  const FormatDescriptor& format = format_of(opt.format);
  return format.writes_file && format.writes_file(name, ch);
}

}  // namespace

std::vector<std::string> input_files(const Character& ch) {
  std::vector<std::string> files{ch.source};
  if (!ch.document) return files;
  const fs::path folder = fs::path(ch.source).parent_path();
  for (const std::string& uri : ch.document->buffer_uris()) add_uri(folder, uri, files);
  for (const std::string& uri : ch.document->image_uris()) add_uri(folder, uri, files);
  return files;
}

void check_outputs_not_inputs(const Character& ch, const BakeOptions& opt, const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (const std::string& in : inputs) {
    for (const std::string* report : {&opt.report_path, &opt.component_report_path})
      if (!report->empty() && fs::equivalent(*report, in, ec))
        throw OptionError("report", *report + " is the input " + in + ": the bake would overwrite its own input");
    if (opt.output_dir.empty() || !fs::exists(in, ec)) continue;
    const fs::path file(in);
    if (fs::equivalent(file.parent_path().empty() ? "." : file.parent_path(), opt.output_dir, ec) &&
        written_name(file.filename().string(), ch, opt))
      throw OptionError("output_dir", opt.output_dir + " holds the input " + in +
                                          ", which this bake would overwrite: choose another output folder");
  }
}

}  // namespace volskin
