#include "options.h"

#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "volskin/errors.h"
#include "volskin/farm.h"

namespace py = pybind11;
using volskin::BakeOptions;

namespace volskin_py {
namespace {

template <class E>
E choice(const char* key, py::handle value, const std::vector<std::pair<const char*, E>>& names) {
  const std::string s = py::str(value);
  std::string listed;
  for (const auto& [name, e] : names) {
    if (s == name) return e;
    listed += std::string(listed.empty() ? "" : ", ") + name;
  }
  throw volskin::OptionError(key, "'" + s + "' is not one of " + listed);
}

bool on_off(const char* key, py::handle value, const char* on, const char* off) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  return choice<bool>(key, value, {{on, true}, {off, false}});
}

template <class T>
T number(const char* key, py::handle value) {
  const bool index = PyIndex_Check(value.ptr());  // int, numpy integers
  if (py::isinstance<py::bool_>(value) || !(index || PyFloat_Check(value.ptr())))
    throw volskin::OptionError(key,
                               "must be a number, not " + std::string(py::str(py::type::of(value).attr("__name__"))));
  if constexpr (std::is_integral_v<T>) {
    if (!index) throw volskin::OptionError(key, "must be a whole number");
    const auto v = py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr()));
    if (py::int_(0).attr("__gt__")(v).cast<bool>()) throw volskin::OptionError(key, "must not be negative");
    if (v.attr("bit_length")().cast<int>() > 8 * int(sizeof(T))) throw volskin::OptionError(key, "is too large");
    return v.cast<T>();
  } else {
    return py::reinterpret_borrow<py::object>(value).cast<T>();
  }
}

std::string text(py::handle value) { return value.is_none() ? "" : std::string(py::str(value)); }

using Setter = std::function<void(BakeOptions&, py::handle)>;
using Table = std::map<std::string, Setter>;

// The frame selection: frames="A:B" / "A:" / ":B" / "K" or a farm's "1-3,5", start=, end=.
void set_frames(BakeOptions& o, py::handle v) {
  const std::string spec = text(v);
  if (spec.empty()) return;
  if (spec.find_first_of("-,") != std::string::npos) {
    o.frames = volskin::parse_frame_spec(spec);
    return;
  }
  auto index = [&spec](const std::string& s) {
    size_t used = 0;
    unsigned long long k = 0;
    try {
      k = std::stoull(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (s.empty() || used != s.size() || s[0] == '-')
      throw volskin::OptionError("frames",
                                 "'" + spec + "' is not FIRST:LAST (frame indices, inclusive), FIRST:, :LAST or K");
    return size_t(k);
  };
  const size_t colon = spec.find(':');
  if (colon == std::string::npos) {
    o.first_frame = o.last_frame = index(spec);
    return;
  }
  if (colon > 0) o.first_frame = index(spec.substr(0, colon));
  if (colon + 1 < spec.size()) o.last_frame = index(spec.substr(colon + 1));
}

const Table& baker_table() {
  using namespace volskin;
  static const Table t = {
      {"animation", [](BakeOptions& o, py::handle v) { o.animation = text(v); }},
      {"fps", [](BakeOptions& o, py::handle v) { o.fps = number<double>("fps", v); }},
      {"skinning",
       [](BakeOptions& o, py::handle v) {
         o.skinning.method = choice<SkinningMethod>(
             "skinning", v, {{"lbs", SkinningMethod::Lbs}, {"dqs", SkinningMethod::Dqs}, {"cor", SkinningMethod::Cor}});
       }},
      {"cor_sigma", [](BakeOptions& o, py::handle v) { o.skinning.cor_sigma = number<double>("cor_sigma", v); }},
      {"cor_subdivision",
       [](BakeOptions& o, py::handle v) { o.skinning.cor_subdivision = number<double>("cor_subdivision", v); }},
      {"cor_slide", [](BakeOptions& o, py::handle v) { o.skinning.cor_slide = on_off("cor_slide", v, "on", "off"); }},
      {"correction",
       [](BakeOptions& o, py::handle v) {
         o.correction.method = choice<CorrectionMethod>("correction", v,
                                                        {{"smooth", CorrectionMethod::Smooth},
                                                         {"axis", CorrectionMethod::Axis},
                                                         {"normal", CorrectionMethod::Normal},
                                                         {"none", CorrectionMethod::None}});
       }},
      {"mu", [](BakeOptions& o, py::handle v) { o.correction.mu = number<double>("mu", v); }},
      {"normal_smoothing",
       [](BakeOptions& o, py::handle v) { o.correction.normal_smoothing = number<int>("normal_smoothing", v); }},
      {"constraint",
       [](BakeOptions& o, py::handle v) {
         o.correction.constraint = choice<VolumeConstraint>(
             "constraint", v, {{"part", VolumeConstraint::Part}, {"region", VolumeConstraint::Region}});
       }},
      {"bend", [](BakeOptions& o, py::handle v) { o.correction.follow_bend = on_off("bend", v, "on", "off"); }},
      {"creases",
       [](BakeOptions& o, py::handle v) {
         o.correction.spare_creases = choice<bool>("creases", v, {{"spare", true}, {"off", false}});
       }},
      {"weighting",
       [](BakeOptions& o, py::handle v) {
         o.correction.weighting = choice<Weighting>("weighting", v,
                                                    {{"joint", Weighting::Joint},
                                                     {"uniform", Weighting::Uniform},
                                                     {"attribute", Weighting::Attribute},
                                                     {"joint*attribute", Weighting::JointTimesAttribute}});
       }},
      {"gamma_attribute", [](BakeOptions& o, py::handle v) { o.correction.gamma_attribute = text(v); }},
      {"p", [](BakeOptions& o, py::handle v) { o.correction.p = number<double>("p", v); }},
      {"q", [](BakeOptions& o, py::handle v) { o.correction.q = number<double>("q", v); }},
      {"smooth", [](BakeOptions& o, py::handle v) { o.correction.smooth_iterations = number<int>("smooth", v); }},
      {"max_change", [](BakeOptions& o, py::handle v) { o.correction.max_change = number<double>("max_change", v); }},
      {"reference",
       [](BakeOptions& o, py::handle v) {
         o.reference = choice<ReferenceVolume>("reference", v,
                                               {{"scaled", ReferenceVolume::Scaled},
                                                {"morphed", ReferenceVolume::Morphed},
                                                {"bind", ReferenceVolume::Bind},
                                                {"first-frame", ReferenceVolume::FirstFrame}});
       }},
      {"oracle",
       [](BakeOptions& o, py::handle v) {
         o.exact_check = choice<ExactCheck>("oracle", v,
                                            {{"fast", ExactCheck::Fast},
                                             {"on", ExactCheck::Fast},
                                             {"cgal", ExactCheck::Cgal},
                                             {"off", ExactCheck::Off}});
       }},
      {"close_holes", [](BakeOptions& o, py::handle v) { o.close_holes = v.cast<bool>(); }},
      {"strict", [](BakeOptions& o, py::handle v) { o.strict = v.cast<bool>(); }},
      {"quality", [](BakeOptions& o, py::handle v) { o.quality = v.cast<bool>(); }},
      {"threads", [](BakeOptions& o, py::handle v) { o.threads = number<unsigned>("threads", v); }},
      {"max_frames", [](BakeOptions& o, py::handle v) { o.max_frames = number<size_t>("max_frames", v); }},
      {"max_vertex_frames",
       [](BakeOptions& o, py::handle v) { o.max_vertex_frames = number<uint64_t>("max_vertex_frames", v); }},
      {"max_output_bytes",
       [](BakeOptions& o, py::handle v) { o.max_output_bytes = number<uint64_t>("max_output_bytes", v); }},
      {"max_vertices", [](BakeOptions& o, py::handle v) { o.max_vertices = number<uint64_t>("max_vertices", v); }},
      {"max_instancing",
       [](BakeOptions& o, py::handle v) { o.max_instancing = number<uint32_t>("max_instancing", v); }},
  };
  return t;
}

const Table& bake_table() {
  using namespace volskin;
  static const Table t = {
      {"format",
       [](BakeOptions& o, py::handle v) {
         // The registry's formats, in --format's order (pc2 and mdd too).
         static const std::vector<std::string> names = output_format_names();
         std::vector<std::pair<const char*, OutputFormat>> table;
         for (const std::string& name : names) table.emplace_back(name.c_str(), output_format(name));
         o.format = choice<OutputFormat>("format", v, table);
       }},
      {"force", [](BakeOptions& o, py::handle v) { o.force = v.cast<bool>(); }},
      {"report", [](BakeOptions& o, py::handle v) { o.report_path = text(v); }},
      {"report_components", [](BakeOptions& o, py::handle v) { o.component_report_path = text(v); }},
      {"rig_targets",
       [](BakeOptions& o, py::handle v) {
         o.rig_storage = choice<MorphStorage>(
             "rig_targets", v,
             {{"sparse", MorphStorage::Sparse}, {"dense", MorphStorage::Dense}, {"smallest", MorphStorage::Smallest}});
       }},
      {"rig_clips",
       [](BakeOptions& o, py::handle v) {
         o.rig_baked_clip_only = choice<bool>("rig_clips", v, {{"all", false}, {"baked", true}});
       }},
      {"vat_encoding",
       [](BakeOptions& o, py::handle v) {
         o.vat.encoding = choice<VatEncoding>("vat_encoding", v,
                                              {{"offset", VatEncoding::Offset}, {"absolute", VatEncoding::Absolute}});
       }},
      {"vat_precision",
       [](BakeOptions& o, py::handle v) {
         o.vat.precision =
             choice<ExrPrecision>("vat_precision", v, {{"half", ExrPrecision::Half}, {"float", ExrPrecision::Float}});
       }},
      {"vat_normals", [](BakeOptions& o, py::handle v) { o.vat.normals = on_off("vat_normals", v, "on", "none"); }},
      {"vat_max_width", [](BakeOptions& o, py::handle v) { o.vat.max_width = number<uint32_t>("vat_max_width", v); }},
      {"vat_power_of_two", [](BakeOptions& o, py::handle v) { o.vat.power_of_two = v.cast<bool>(); }},
      {"frames", set_frames},
      {"start", [](BakeOptions& o, py::handle v) { o.start_time = v.is_none() ? NAN : number<double>("start", v); }},
      {"end", [](BakeOptions& o, py::handle v) { o.end_time = v.is_none() ? NAN : number<double>("end", v); }},
  };
  return t;
}

void apply(BakeOptions& o, const py::kwargs& kw, const Table& table, const char* function) {
  for (const auto& [key, value] : kw) {
    const std::string name = py::str(key);
    const auto it = table.find(name);
    if (it == table.end())
      throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" + name + "'");
    it->second(o, value);
  }
}

// The library's validate(), its OptionError renamed to the keyword.
void validate_named(const BakeOptions& o) {
  try {
    volskin::validate(o);
  } catch (const volskin::OptionError& e) {
    throw volskin::OptionError(keyword_for_option(e.option()), e.problem());
  }
}

}  // namespace

std::string keyword_for_option(const std::string& option) {
  static const std::map<std::string, std::string> special = {{"correction.p/q", "p/q"},
                                                             {"correction.smooth_iterations", "smooth"},
                                                             {"frames", "frames/start/end"},
                                                             {"report_path", "report"},
                                                             {"component_report_path", "report_components"}};
  if (const auto it = special.find(option); it != special.end()) return it->second;
  for (const char* prefix : {"correction.", "skinning."})
    if (option.rfind(prefix, 0) == 0) return option.substr(std::string(prefix).size());
  if (option.rfind("vat.", 0) == 0) return "vat_" + option.substr(4);
  return option;
}

BakeOptions baker_options(const py::kwargs& kw) {
  BakeOptions o;
  apply(o, kw, baker_table(), "Baker");
  BakeOptions check = o;
  check.in_memory = true;
  check.format = volskin::OutputFormat::None;
  validate_named(check);
  return o;
}

BakeOptions bake_call_options(BakeOptions o, const std::string& output_dir, const py::kwargs& kw) {
  apply(o, kw, bake_table(), "bake");
  o.output_dir = output_dir;
  validate_named(o);
  return o;
}

std::string baker_keywords_doc() {
  std::string s;
  for (const auto& [name, setter] : baker_table()) s += (s.empty() ? "" : ", ") + name;
  return s;
}

}  // namespace volskin_py
