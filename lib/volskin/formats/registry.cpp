// The one list of output formats, and what the rest of the library asks of
// it: a format by name or value, its sink, the names for messages and help.
#include "formats/registry.h"

#include "core/strings.h"
#include "volskin/errors.h"

namespace volskin {

// Each format's descriptor, defined in its folder (formats/<name>/descriptor.cpp).
extern const FormatDescriptor kObjFormat, kGlbFormat, kRigFormat, kVatFormat, kPc2Format, kMddFormat;

namespace {

class NoSink : public FrameSink {
public:
  SinkNeeds needs() const override { return {}; }
  void write(const FrameView&, std::string&) override {}
  std::string output() const override { return ""; }
};

std::unique_ptr<FrameSink> make_no_sink(const SinkSpec&) { return std::make_unique<NoSink>(); }

// --format none: the report alone.
const FormatDescriptor kNoneFormat{
    .name = "none",
    .format = OutputFormat::None,
    .help = "report only",
    .output_label = "",
    .make_sink = make_no_sink,
};

}  // namespace

const std::vector<const FormatDescriptor*>& formats() {
  static const std::vector<const FormatDescriptor*> list{
      &kObjFormat, &kGlbFormat, &kRigFormat, &kVatFormat, &kPc2Format, &kMddFormat, &kNoneFormat,
  };
  return list;
}

const FormatDescriptor* find_format(const std::string& name) {
  for (const FormatDescriptor* d : formats())
    if (name == d->name) return d;
  return nullptr;
}

const FormatDescriptor& format_of(OutputFormat f) {
  for (const FormatDescriptor* d : formats())
    if (d->format == f) return *d;
  throw InternalError("format_of: OutputFormat " + std::to_string(int(f)) + " has no descriptor");
}

const FormatDescriptor* frame_file_format(const std::string& path) {
  for (const FormatDescriptor* d : formats())
    for (const char* ext : {d->frame_file, d->frame_file_alias})
      if (ext && ends_with(path, ext)) return d;
  return nullptr;
}

std::vector<std::string> frame_file_extensions(bool parts) {
  std::vector<std::string> exts;
  for (const FormatDescriptor* d : formats()) {
    if (d->frame_file) exts.push_back(d->frame_file);
    if (parts && d->part_file) exts.push_back(d->part_file);
  }
  return exts;
}

std::unique_ptr<FrameSink> make_sink_in_axes(const SinkSpec& spec, const SinkMaker& make) {
  if (spec.axes.identity() || format_of(spec.format).own_axes || !spec.character ||
      (spec.format == OutputFormat::None && !make))
    return make ? make(spec) : make_frame_sink(spec);
  return make_axes_sink(spec, make);
}

std::string format_names(bool (*pred)(const FormatDescriptor&), const char* word) {
  std::vector<std::string> names;
  for (const FormatDescriptor* d : formats())
    if (pred(*d)) names.push_back(d->name);
  std::string text;
  for (size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? std::string(" ") + word + " " : ", ") + names[i];
  return text;
}

std::unique_ptr<FrameSink> make_frame_sink(const SinkSpec& spec) {
  if (spec.format != OutputFormat::None && !spec.character)
    throw InternalError("make_frame_sink: the sink needs the character");
  return format_of(spec.format).make_sink(spec);
}

std::vector<std::string> output_format_names() {
  std::vector<std::string> names;
  for (const FormatDescriptor* d : formats()) names.push_back(d->name);
  return names;
}

OutputFormat output_format(const std::string& name) {
  if (const FormatDescriptor* d = find_format(name)) return d->format;
  throw OptionError("format", "'" + name + "' is not a format: " + format_names([](const FormatDescriptor&) {
                                return true;
                              }, "or"));
}

std::string output_format_name(OutputFormat f) { return format_of(f).name; }

std::string output_label(OutputFormat f) { return format_of(f).output_label; }

bool clips_in_one_file(OutputFormat f) { return format_of(f).clips_in_one_file; }

std::string output_formats_help() {
  std::string text;
  const std::vector<const FormatDescriptor*>& all = formats();
  for (size_t i = 0; i < all.size(); ++i)
    text += std::string(i == 0 ? "" : i + 1 == all.size() ? " or " : ", ") + all[i]->name + " (" + all[i]->help + ")";
  return text;
}

}  // namespace volskin
