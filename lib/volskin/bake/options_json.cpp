// BakeOptions to and from JSON: one list of fields (visit_fields) that the
// writer and the reader both walk, so that they cannot disagree.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <type_traits>

#include "formats/registry.h"
#include "volskin/bake_options.h"
#include "volskin/errors.h"
#include "volskin/option_names.h"

using nlohmann::json;

namespace volskin {
namespace {

// Every field written, by its path in the JSON object: concern, then member.
template <class Visit>
void visit_fields(BakeOptions& o, Visit&& v) {
  v("model", "skinning.method", o.skinning.method);
  v("model", "skinning.cor_sigma", o.skinning.cor_sigma);
  v("model", "skinning.cor_subdivision", o.skinning.cor_subdivision);
  v("model", "skinning.cor_slide", o.skinning.cor_slide);
  v("model", "correction.method", o.correction.method);
  v("model", "correction.weighting", o.correction.weighting);
  v("model", "correction.p", o.correction.p);
  v("model", "correction.q", o.correction.q);
  v("model", "correction.smooth_iterations", o.correction.smooth_iterations);
  v("model", "correction.max_change", o.correction.max_change);
  v("model", "correction.mu", o.correction.mu);
  v("model", "correction.normal_smoothing", o.correction.normal_smoothing);
  v("model", "correction.gamma_attribute", o.correction.gamma_attribute);
  v("model", "correction.constraint", o.correction.constraint);
  v("model", "correction.follow_bend", o.correction.follow_bend);
  v("model", "correction.spare_creases", o.correction.spare_creases);
  v("model", "correction.contact", o.correction.contact);
  v("model", "reference", o.reference);
  v("model", "strict", o.strict);
  v("model", "close_holes", o.close_holes);
  v("model", "exact_check", o.exact_check);
  v("model", "quality", o.quality);
  v("model", "threads", o.threads);
  v("selection", "animation", o.animation);
  v("selection", "fps", o.fps);
  v("selection", "first_frame", o.first_frame);
  v("selection", "last_frame", o.last_frame);
  v("selection", "start_time", o.start_time);
  v("selection", "end_time", o.end_time);
  v("selection", "frames", o.frames);
  v("output", "output_dir", o.output_dir);
  v("output", "format", o.format);
  v("output", "rig_storage", o.rig_storage);
  v("output", "vat.encoding", o.vat.encoding);
  v("output", "vat.precision", o.vat.precision);
  v("output", "vat.normals", o.vat.normals);
  v("output", "vat.max_width", o.vat.max_width);
  v("output", "vat.power_of_two", o.vat.power_of_two);
  v("output", "axes.z_up", o.axes.z_up);
  v("output", "axes.scale", o.axes.scale);
  v("output", "report_path", o.report_path);
  v("output", "component_report_path", o.component_report_path);
  v("output", "in_memory", o.in_memory);
  v("output", "force", o.force);
  v("output", "rig_baked_clip_only", o.rig_baked_clip_only);
  v("output", "embed_images", o.embed_images);
  v("output", "dry_run", o.dry_run);
  v("limits", "max_frames", o.max_frames);
  v("limits", "max_vertex_frames", o.max_vertex_frames);
  v("limits", "max_output_bytes", o.max_output_bytes);
  v("limits", "max_vertices", o.max_vertices);
  v("limits", "max_instancing", o.max_instancing);
}

// A field's place: {"model": {"correction": {"p": ...}}}.
json::json_pointer pointer(const char* concern, const char* member) {
  std::string path = std::string("/") + concern + "/" + member;
  for (char& c : path)
    if (c == '.') c = '/';
  return json::json_pointer(path);
}

template <class T>
json to_value(const T& value) {
  if constexpr (std::is_same_v<T, OutputFormat>)
    return format_of(value).name;
  else if constexpr (std::is_enum_v<T>)
    return option_name(value);
  else if constexpr (std::is_same_v<T, double>)
    return std::isnan(value) ? json() : json(value);  // NaN: open
  else if constexpr (std::is_same_v<T, size_t>)
    return value == SIZE_MAX ? json() : json(value);  // SIZE_MAX: to the end
  else
    return value;
}

struct Reader {
  const json& j;
  const std::string& source;
  std::set<std::string> known;

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw InputError(source, field, problem);
  }

  template <class T>
  void operator()(const char* concern, const char* member, T& value) {
    const json::json_pointer at = pointer(concern, member);
    known.insert(at.to_string());
    if (!j.contains(at)) return;
    const json& x = j.at(at);
    const std::string field = std::string(concern) + "." + member;
    if constexpr (std::is_same_v<T, OutputFormat>) {
      const FormatDescriptor* f = x.is_string() ? find_format(x.get<std::string>()) : nullptr;
      if (!f) fail(field, "is not a format volskin writes");
      value = f->format;
    } else if constexpr (std::is_enum_v<T>) {
      const T* e = x.is_string() ? find_option_value<T>(x.get<std::string>()) : nullptr;
      if (!e) fail(field, "is not one of " + option_name_list<T>());
      value = *e;
    } else if constexpr (std::is_same_v<T, bool>) {
      if (!x.is_boolean()) fail(field, "is not true or false");
      value = x.get<bool>();
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!x.is_string()) fail(field, "is not a string");
      value = x.get<std::string>();
    } else if constexpr (std::is_same_v<T, double>) {
      if (!x.is_number() && !x.is_null()) fail(field, "is not a number (or null: none)");
      value = x.is_null() ? NAN : x.get<double>();
    } else if constexpr (std::is_same_v<T, std::vector<size_t>>) {
      if (!x.is_array()) fail(field, "is not an array of frame numbers");
      value.clear();
      for (const json& k : x) {
        if (!k.is_number_unsigned()) fail(field, "holds a value that is not a frame number");
        value.push_back(k.get<size_t>());
      }
    } else {
      static_assert(std::is_integral_v<T>);
      if (std::is_same_v<T, size_t> && x.is_null()) {
        value = T(SIZE_MAX);
        return;
      }
      const bool fits = x.is_number_unsigned() || (std::is_signed_v<T> && x.is_number_integer());
      if (!fits) fail(field, "is not a whole number");
      if (x.is_number_unsigned() ? x.get<uint64_t>() > uint64_t(std::numeric_limits<T>::max())
                                 : x.get<int64_t>() < int64_t(std::numeric_limits<T>::min()))
        fail(field, "is out of range");
      value = x.get<T>();
    }
  }

  // Members no field reads: a misspelt option must not be dropped silently.
  void check_unknown(const json& node, const std::string& at) const {
    if (!node.is_object() || known.count(at)) return;
    for (const auto& [key, value] : node.items()) {
      const std::string path = at + "/" + key;
      bool prefix = known.count(path) > 0;
      for (const std::string& k : known) prefix |= k.rfind(path + "/", 0) == 0;
      if (!prefix) {
        std::string field = path.substr(1);
        for (char& c : field)
          if (c == '/') c = '.';
        fail(field, "is not an option volskin knows");
      }
      check_unknown(value, path);
    }
  }
};

}  // namespace

std::string options_to_json(const BakeOptions& options) {
  BakeOptions o = options;
  json j = json::object();
  visit_fields(o, [&j](const char* concern, const char* member, const auto& value) {
    j[pointer(concern, member)] = to_value(value);
  });
  return j.dump();
}

BakeOptions options_from_json(const std::string& text, const std::string& source) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(source, "", "is not a JSON object of bake options");
  BakeOptions o;
  Reader reader{j, source, {}};
  visit_fields(o, reader);
  reader.check_unknown(j, "");
  return o;
}

}  // namespace volskin
