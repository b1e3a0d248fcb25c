// `import volskin`: load a character, bake it frame by frame or into the CLI's
// files, diff bakes. The library does the work (with the GIL released); this
// file only converts. docs/PYTHON_BLENDER.md, "Python".
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>

#include "arrays.h"
#include "baker.h"
#include "cancellable.h"
#include "convert.h"
#include "errors.h"
#include "options.h"
#include "volskin/diff.h"
#include "volskin/errors.h"
#include "volskin/info.h"
#include "volskin/version.h"

namespace py = pybind11;
using namespace volskin_py;

namespace {

using CharacterPtr = std::shared_ptr<LoadedCharacter>;

struct PyFrame {
  FrameResult result;
};

// baker.frames(clip, fps): one evaluator of its own, one frame per next().
struct FrameStream {
  std::shared_ptr<Baker> baker;
  const volskin::Clip* clip = nullptr;
  std::vector<double> times;
  std::unique_ptr<volskin::FrameEvaluator> eval;
  bool normals = true;
  size_t next = 0;
  std::mutex mutex;  // next() from two threads at once, with the GIL released
};

py::object frame_object(FrameResult&& r) {
  auto f = std::make_unique<PyFrame>();
  f->result = std::move(r);
  return py::cast(std::move(f));
}

const volskin::Clip* clip_arg(const Baker& b, const py::object& clip) {
  return b.clip(clip.is_none() ? b.options().animation : std::string(py::str(clip)));
}

using CharacterClass = py::class_<LoadedCharacter, CharacterPtr>;

// The rig's names (meshes, nodes, skins, clips), the welded parts, info().
void bind_character_lists(CharacterClass& cls);

void bind_character(py::module_& m) {
  CharacterClass cls(m, "Character", "A rigged glTF character as volskin loaded it (volskin.load).");
  bind_character_lists(cls);
  cls.def_property_readonly("source", [](const LoadedCharacter& c) { return c.ch.source; })
      .def_property_readonly("vertex_count", [](const LoadedCharacter& c) { return c.ch.vertex_count(); })
      .def_property_readonly("triangle_count", [](const LoadedCharacter& c) { return c.ch.triangle_count(); })
      .def_property_readonly(
          "rest_positions",
          [](py::object self) {
            const auto& c = self.cast<const LoadedCharacter&>();
            return view(c.ch.rest_positions, 3, self, false);
          },
          "N x 3 float64, glTF order (read-only, no copy)")
      .def_property_readonly(
          "rest_normals",
          [](py::object self) { return view(self.cast<const LoadedCharacter&>().ch.rest_normals, 3, self, false); })
      .def_property_readonly(
          "triangles",
          [](py::object self) { return view(self.cast<const LoadedCharacter&>().ch.triangles, 3, self, false); },
          "M x 3 uint32 vertex indices (read-only, no copy)");
}

void bind_character_lists(CharacterClass& cls) {
  cls.def_property_readonly("meshes", [](const LoadedCharacter& c) { return c.ch.mesh_names; })
      .def_property_readonly("nodes",
                             [](const LoadedCharacter& c) {
                               py::list names;
                               for (const auto& n : c.ch.nodes) names.append(n.name);
                               return names;
                             })
      .def_property_readonly("skins",
                             [](const LoadedCharacter& c) {
                               py::list skins;
                               for (const auto& s : c.ch.skins) {
                                 py::list joints;
                                 for (int j : s.joints) joints.append(c.ch.nodes[size_t(j)].name);
                                 skins.append(py::dict(py::arg("name") = s.name, py::arg("joints") = joints));
                               }
                               return skins;
                             })
      .def_property_readonly(
          "clips",
          [](const LoadedCharacter& c) {
            py::list clips;
            for (const auto& k : c.ch.clips)
              clips.append(py::dict(py::arg("name") = k.name, py::arg("start") = k.start, py::arg("end") = k.end,
                                    py::arg("channels") = k.channels.size()));
            return clips;
          })
      .def_property_readonly(
          "components",
          [](const LoadedCharacter& c) {
            py::list parts;
            for (const auto& comp : c.topo.components) parts.append(component_dict(comp));
            return parts;
          },
          "The welded parts (holes closed, as a bake does by default)")
      .def_property_readonly(
          "rest_volumes",
          [](const LoadedCharacter& c) {
            py::array_t<double> v(py::ssize_t(c.topo.closed_components.size()));
            for (size_t i = 0; i < c.topo.closed_components.size(); ++i)
              v.mutable_at(py::ssize_t(i)) = c.topo.components[c.topo.closed_components[i]].rest_volume;
            return v;
          },
          "Rest volume of each closed part")
      .def_property_readonly("warnings", [](const LoadedCharacter& c) { return c.ch.warnings; })
      .def(
          "info",
          [](const LoadedCharacter& c, bool exact, const std::string& format) {
            const auto f = format == "json"      ? volskin::InfoFormat::Json
                           : format == "summary" ? volskin::InfoFormat::Summary
                                                 : volskin::InfoFormat::Text;
            if (format != "json" && format != "summary" && format != "text")
              throw volskin::OptionError("format", "'" + format + "' is not one of text, summary, json");
            py::gil_scoped_release release;
            return volskin::describe(c.ch, c.topo, exact, f);
          },
          py::arg("exact") = true, py::arg("format") = "text", "volskin info's text (or 'summary', 'json')")
      .def("__repr__", [](const LoadedCharacter& c) {
        return "<volskin.Character '" + c.ch.source + "': " + std::to_string(c.ch.vertex_count()) + " vertices, " +
               std::to_string(c.ch.clips.size()) + " clips, " + std::to_string(c.topo.closed_components.size()) +
               " closed parts>";
      });
}

void bind_frame(py::module_& m) {
  py::class_<PyFrame>(m, "Frame", "One baked frame: positions, normals (N x 3 float64) and its report row.")
      .def_property_readonly("index", [](const PyFrame& f) { return f.result.index; })
      .def_property_readonly("time", [](const PyFrame& f) { return f.result.time; })
      .def_property_readonly(
          "positions", [](py::object self) { return view(self.cast<PyFrame&>().result.positions, 3, self, true); })
      .def_property_readonly("normals",
                             [](py::object self) { return view(self.cast<PyFrame&>().result.normals, 3, self, true); })
      .def_property_readonly(
          "row", [](const PyFrame& f) { return row_dict(f.result.row); }, "volume.csv's row for this frame")
      .def_property_readonly("components",
                             [](const PyFrame& f) {
                               py::list l;
                               for (const auto& r : f.result.components) l.append(component_row_dict(r));
                               return l;
                             })
      .def("__repr__", [](const PyFrame& f) {
        return "<volskin.Frame " + std::to_string(f.result.index) + " t=" + std::to_string(f.result.time) +
               " drift=" + std::to_string(f.result.row.corrected_drift) + ">";
      });

  py::class_<FrameStream>(m, "FrameStream", "Frames one at a time (Baker.frames)")
      .def("__iter__", [](py::object self) { return self; })
      .def("__len__", [](const FrameStream& s) { return s.times.size(); })
      .def("__next__", [](FrameStream& s) {
        FrameResult r;
        {
          py::gil_scoped_release release;
          std::lock_guard<std::mutex> lock(s.mutex);
          if (s.next < s.times.size()) {
            if (!s.eval) s.eval = s.baker->make_evaluator(s.clip);
            Baker::evaluate(*s.eval, s.clip, s.next, s.times[s.next], s.normals, r);
            ++s.next;
          } else {
            r.index = SIZE_MAX;
          }
        }
        if (r.index == SIZE_MAX) throw py::stop_iteration();
        return frame_object(std::move(r));
      });
}

py::dict run_bake(const Baker& b, const std::string& out, py::kwargs kw) {
  py::object progress = kw.contains("progress") ? py::object(kw["progress"]) : py::object(py::none());
  if (kw.contains("progress")) PyDict_DelItemString(kw.ptr(), "progress");
  const volskin::BakeOptions o = bake_call_options(b.options(), out, kw);
  std::atomic<bool> cancel{false};
  std::atomic<size_t> done{0}, total{0};
  size_t shown = SIZE_MAX;
  auto poll = [&]() {
    if (progress.is_none() || done.load() == shown || total.load() == 0) return;
    shown = done.load();
    progress(shown, total.load());
  };
  const volskin::BakeSummary s = run_cancellable(
      [&]() {
        return b.bake(o, cancel, [&](size_t d, size_t t) {
          total = t;
          done = d;
        });
      },
      cancel, poll);
  return summary_dict(s);
}

void bind_baker(py::module_& m) {
  const std::string doc = "Baker(character, **options): the CLI's bake options as keywords, with its defaults (" +
                          baker_keywords_doc() + "). The rest-time work (corrector, CoR centres) is done here, once.";
  py::class_<Baker, std::shared_ptr<Baker>>(m, "Baker", doc.c_str())
      .def(py::init([](CharacterPtr ch, py::kwargs kw) {
             const volskin::BakeOptions o = baker_options(kw);
             py::gil_scoped_release release;
             return std::make_shared<Baker>(std::move(ch), o);
           }),
           py::arg("character"))
      .def_property_readonly("character",
                             [](const Baker& b) { return std::const_pointer_cast<LoadedCharacter>(b.character_ptr()); })
      .def(
          "frame",
          [](Baker& b, double t, py::object clip, bool normals) {
            const volskin::Clip* c = clip_arg(b, clip);
            FrameResult r;
            {
              py::gil_scoped_release release;
              b.frame(c, t, normals, r);
            }
            return frame_object(std::move(r));
          },
          py::arg("time"), py::arg("clip") = py::none(), py::arg("normals") = true,
          "The frame at `time` seconds of `clip` (default: the Baker's animation)")
      .def(
          "times",
          [](const Baker& b, py::object clip, py::object fps) {
            return b.times(clip_arg(b, clip), fps.is_none() ? b.options().fps : fps.cast<double>());
          },
          py::arg("clip") = py::none(), py::arg("fps") = py::none(),
          "The clip's frame times at `fps`, as the CLI samples")
      .def(
          "frames",
          [](std::shared_ptr<Baker> b, py::object clip, py::object fps, bool normals) {
            auto s = std::make_unique<FrameStream>();
            s->clip = clip_arg(*b, clip);
            s->times = b->times(s->clip, fps.is_none() ? b->options().fps : fps.cast<double>());
            s->baker = std::move(b);
            s->normals = normals;
            return s;
          },
          py::arg("clip") = py::none(), py::arg("fps") = py::none(), py::arg("normals") = true,
          "Every frame of the clip's grid, one at a time (constant memory)")
      .def("bake", &run_bake, py::arg("output"),
           "Writes what `volskin bake -o OUTPUT` writes (format='obj'|'glb'|'rig'|'vat'|'none', force, report, "
           "rig_targets, frames, progress=callable(done, total), ...); returns the summary with its rows");
}

py::dict diff(const std::string& a, const std::string& b, double tp, double tpr, double tv, const std::string& csv) {
  volskin::DiffOptions o{tp, tpr, tv};
  volskin::validate(o);
  volskin::DiffResult r;
  {
    py::gil_scoped_release release;
    r = volskin::diff_bakes(a, b, o);
    if (!csv.empty()) volskin::write_diff_csv(csv, r);
  }
  return diff_dict(r);
}

}  // namespace

PYBIND11_MODULE(volskin, m) {
  m.doc() = "volskin: constant-volume skinning of glTF characters (docs/PYTHON_BLENDER.md)";
  m.attr("__version__") = VOLSKIN_VERSION_STRING;
  register_errors(m);
  bind_character(m);
  bind_frame(m);
  bind_baker(m);
  m.def(
      "load",
      [](const std::string& path) {
        py::gil_scoped_release release;
        return load(path);
      },
      py::arg("path"), "Loads a rigged glTF 2.0 character (.gltf or .glb); raises volskin.InputError naming the field");
  m.def("diff", &diff, py::arg("a"), py::arg("b"), py::arg("tolerance_position") = 1e-6,
        py::arg("tolerance_position_relative") = 0.0, py::arg("tolerance_volume") = 1e-6, py::arg("csv") = "",
        "volskin diff A B: two bake folders, reports, frame files or rigs");
}
