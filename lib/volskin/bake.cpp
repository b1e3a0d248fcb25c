#include "volskin/bake.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include "volskin/errors.h"
#include "volskin/exact_volume.h"
#include "volskin/file_util.h"
#include "volskin/glb_sequence.h"
#include "volskin/rig_writer.h"
#include "volskin/float_format.h"
#include "volskin/normals.h"
#include "volskin/obj_writer.h"
#include "volskin/skinning.h"
#include "volskin/volume.h"

namespace volskin {

FrameEvaluator::FrameEvaluator(const Character& ch, const Topology& topo, const VolumeCorrector* corrector,
                               bool oracle, ReferenceVolume reference, const std::vector<double>& first_frame)
    : ch_(ch), topo_(topo), corrector_(corrector), reference_(reference), first_frame_(first_frame),
      pose_(make_pose(ch)) {
  positions_.resize(size_t(ch.vertex_count()) * 3);
  normals_.resize(positions_.size());
  welded_.resize(size_t(topo.welded_count()) * 3);
  morphed_rest_.resize(welded_.size());
  dets_.resize(size_t(ch.joint_count));
  exact_.assign(topo.closed_components.size(), NAN);
  components_.resize(topo.closed_components.size());
  closed_index_.assign(topo.components.size(), UINT32_MAX);
  for (size_t i = 0; i < topo.closed_components.size(); ++i) {
    closed_index_[topo.closed_components[i]] = uint32_t(i);
    shares_.push_back(joint_area_shares(ch, topo, topo.closed_components[i]));
  }
  for (uint32_t v = 0; v < ch.vertex_count(); ++v) {
    const uint32_t c = topo.welded_component[topo.weld[v]];
    if (c != UINT32_MAX && closed_index_[c] != UINT32_MAX) ++components_[closed_index_[c]].vertices;
  }
  if (corrector) workspace_ = std::make_unique<VolumeCorrector::Workspace>(corrector->make_workspace());
  if (oracle) oracle_ = std::make_unique<ExactVolume>(topo);
  if (reference == ReferenceVolume::FirstFrame && first_frame_.size() != topo.closed_components.size())
    throw std::logic_error("FrameEvaluator: first-frame reference needs one volume per closed component");
}

FrameEvaluator::~FrameEvaluator() = default;

void FrameEvaluator::set_float32_output(bool on) { float32_ = on; }

void FrameEvaluator::set_bind_deltas(bool on) {
  want_deltas_ = on;
  deltas_.assign(on ? positions_.size() : 0, 0.0);
  delta_vertices_.clear();
}

const std::vector<double>& FrameEvaluator::normals() {
  if (!normals_valid_) compute_normals(ch_, topo_, positions_.data(), normal_scratch_, normals_.data());
  normals_valid_ = true;
  return normals_;
}

double FrameEvaluator::morphed_rest_volume(const Component& c) {
  const Instance& inst = ch_.instances[size_t(c.instance)];
  const double* mw = pose_.morph_weights.data() + pose_.morph_offset[size_t(c.instance)];
  bool any = false;
  for (int t = 0; t < inst.morph_target_count; ++t) any |= mw[t] != 0;
  if (!any) return c.rest_volume;
  for (uint32_t k = 0; k < c.vertex_count; ++k) {
    const uint32_t w = topo_.component_vertices[c.first_vertex + k];
    const uint32_t lv = topo_.representative[w] - inst.first_vertex;
    double* p = morphed_rest_.data() + size_t(w) * 3;
    for (int a = 0; a < 3; ++a) p[a] = topo_.welded_rest[size_t(w) * 3 + size_t(a)];
    for (int t = 0; t < inst.morph_target_count; ++t) {
      if (mw[t] == 0) continue;
      const double* d = inst.morph_deltas.data() + (size_t(t) * inst.vertex_count + lv) * 3;
      for (int a = 0; a < 3; ++a) p[a] += mw[t] * d[a];
    }
  }
  return component_volume(topo_, c, morphed_rest_.data());
}

void FrameEvaluator::evaluate(const Clip* clip, double time, FrameRow& row) {
  normals_valid_ = false;
  sample_clip(ch_, clip, time, pose_);
  evaluate_skeleton(ch_, pose_);
  skin_positions(ch_, pose_, positions_.data());
  gather_welded(topo_, positions_.data(), welded_.data());
  joint_determinants(ch_, pose_, dets_.data());

  const size_t nc = topo_.closed_components.size();
  for (size_t i = 0; i < nc; ++i) {
    const size_t ci = topo_.closed_components[i];
    const Component& c = topo_.components[ci];
    ComponentRow& r = components_[i];
    r.skinned = component_volume(topo_, c, welded_.data());
    switch (reference_) {
      case ReferenceVolume::Scaled:
      case ReferenceVolume::Morphed: {
        double mean_det = shares_[i].empty() ? 1.0 : 0.0;
        for (const auto& [joint, share] : shares_[i]) mean_det += share * dets_[joint];
        // Morphed: blend shapes are deliberate shape changes, like scale keys,
        // so the reference follows the morphed bind mesh.
        r.target = (reference_ == ReferenceVolume::Morphed ? morphed_rest_volume(c) : c.rest_volume) * mean_det;
        break;
      }
      case ReferenceVolume::Bind: r.target = c.rest_volume; break;
      case ReferenceVolume::FirstFrame: r.target = first_frame_[i]; break;
    }
    r.skip = corrector_ ? corrector_->correct(ci, r.target, pose_, welded_.data(), *workspace_) : CorrectionSkip::None;
    r.max_displacement = r.sum_sq_displacement = 0;
  }

  // Every copy of a corrected welded vertex takes the corrected position, so
  // seams stay shut; vertices of open components keep their skinned positions.
  double max_d = 0, sum_sq = 0;
  for (uint32_t v : delta_vertices_) deltas_[size_t(v) * 3] = deltas_[size_t(v) * 3 + 1] = deltas_[size_t(v) * 3 + 2] = 0;
  delta_vertices_.clear();
  damped_ = 0;
  if (corrector_) {
    const uint32_t nv = ch_.vertex_count();
    for (uint32_t v = 0; v < nv; ++v) {
      const uint32_t w = topo_.weld[v];
      const uint32_t c = topo_.welded_component[w];
      if (c == UINT32_MAX || closed_index_[c] == UINT32_MAX) continue;
      double* p = positions_.data() + size_t(v) * 3;
      const double* q = welded_.data() + size_t(w) * 3;
      const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (want_deltas_ && d2 > 0) {
        const double u[3] = {dx, dy, dz};
        if (!bind_space_delta(ch_, pose_, v, u, deltas_.data() + size_t(v) * 3)) ++damped_;
        delta_vertices_.push_back(v);
      }
      p[0] = q[0], p[1] = q[1], p[2] = q[2];
      ComponentRow& r = components_[closed_index_[c]];
      r.sum_sq_displacement += d2;
      r.max_displacement = std::max(r.max_displacement, d2);
      sum_sq += d2;
      max_d = std::max(max_d, d2);
    }
    for (ComponentRow& r : components_) r.max_displacement = std::sqrt(r.max_displacement);
  }
  if (float32_) {
    // What a float32 file holds: measure that, not the doubles.
    round_to_float32(positions_.data(), positions_.size(), positions_.data());
    gather_welded(topo_, positions_.data(), welded_.data());
  }
  // The written frame's volume, once: unchanged from the skinned one when
  // nothing moved and nothing was rounded.
  for (size_t i = 0; i < nc; ++i)
    components_[i].corrected = corrector_ || float32_
                                   ? component_volume(topo_, topo_.components[topo_.closed_components[i]], welded_.data())
                                   : components_[i].skinned;

  row.time = time;
  row.rest_volume = row.target_volume = row.skinned_volume = row.corrected_volume = 0;
  for (size_t i = 0; i < nc; ++i) {
    row.rest_volume += topo_.components[topo_.closed_components[i]].rest_volume;
    row.target_volume += components_[i].target;
    row.skinned_volume += components_[i].skinned;
    row.corrected_volume += components_[i].corrected;
  }
  row.max_displacement = std::sqrt(max_d);
  row.rms_displacement = ch_.vertex_count() ? std::sqrt(sum_sq / ch_.vertex_count()) : 0;
  const bool measurable = row.target_volume != 0 && nc > 0;
  row.skinned_drift = measurable ? row.skinned_volume / row.target_volume - 1 : NAN;
  row.corrected_drift = measurable ? row.corrected_volume / row.target_volume - 1 : NAN;
  if (oracle_) {
    // The written coordinates are these numbers exactly: shortest round-trip
    // text for OBJ, float32 (rounded above) for glb.
    row.exact_volume = oracle_->compute(welded_.data(), exact_.data());
    row.exact_drift = measurable ? row.exact_volume / row.target_volume - 1 : NAN;
    for (size_t i = 0; i < nc; ++i) components_[i].exact = exact_[i];
  } else {
    row.exact_volume = row.exact_drift = NAN;
  }
}

namespace {

std::string frame_name(size_t k, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "frame_%04zu.%s", k, ext);
  return buf;
}

const char* skip_reason(CorrectionSkip s) {
  switch (s) {
    case CorrectionSkip::TooLarge: return "need a volume change beyond --max-change; left uncorrected";
    case CorrectionSkip::SignFlip: return "are turned inside out by the skinning (volume changes sign); left uncorrected";
    case CorrectionSkip::NoFreedom: return "have no vertex free to move (zero volume gradient); left uncorrected";
    default: return nullptr;
  }
}

std::string csv_quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// V / V_target - 1 as CSV text; empty where the target is 0.
std::string drift(double v, double target) {
  std::string s;
  if (target != 0) append_double(s, v / target - 1);
  return s;
}

}  // namespace

BakeSummary bake(const Character& ch, const BakeOptions& opt, const ProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (!(opt.fps > 0) || !std::isfinite(opt.fps) || opt.fps > 10000)
    throw InputError("", "--fps", "must be a positive number of frames per second (at most 10000)");
  const CorrectionOptions& co = opt.correction;
  if (!(co.p > 0) || !(co.q > 0) || !std::isfinite(co.p) || !std::isfinite(co.q))
    throw InputError("", "--p/--q", "joint weighting exponents must be positive numbers");
  if (co.smooth_iterations < 0 || co.smooth_iterations > 1000)
    throw InputError("", "--smooth", "must be between 0 and 1000 iterations");
  if (!(co.max_change > 0)) throw InputError("", "--max-change", "must be a positive fraction");
  const bool writes_frames = opt.format != OutputFormat::None;
  if ((opt.format == OutputFormat::Glb || opt.format == OutputFormat::Rig) && !opt.model)
    throw std::invalid_argument("bake: glb and rig output need BakeOptions::model (the parsed input)");
  if (opt.output_dir.empty() && (writes_frames || opt.report_path.empty()))
    throw InputError("", "-o", "an output folder is required");

  BakeSummary summary;
  const Clip* clip = find_clip(ch, opt.animation);
  summary.clip_name = clip ? clip->name : "";
  // Checked before anything is allocated: a clip may span 1e30 s.
  const double frame_count = clip ? (clip->end - clip->start) * opt.fps + 1 : 1;
  if (!(frame_count <= 1000000))
    throw InputError(ch.source, "animations", "'" + (clip ? clip->name : std::string()) + "' at " +
                                                  std::to_string(opt.fps) + " fps is " + std::to_string(frame_count) +
                                                  " frames, more than volskin bakes in one go (1000000)");
  const std::vector<double> times = clip ? frame_times(clip->start, clip->end, opt.fps) : std::vector<double>{0.0};
  summary.frames = times.size();
  if (!clip) summary.warnings.push_back("the file has no animation: baking the rest pose (one frame)");

  const Topology topo = build_topology(ch, opt.close_holes);
  const bool correcting = co.method != CorrectionMethod::None;
  for (const Component& c : topo.components) {
    if (c.cap_triangles)
      summary.warnings.push_back("component " + c.label + ": holes capped with " + std::to_string(c.cap_triangles) +
                                 " virtual triangles for its volume (--close-holes; not written out)");
    if (c.closed) {
      if (c.rest_volume < 0)
        summary.warnings.push_back("component " + c.label + " is inside out (negative volume " +
                                   std::to_string(c.rest_volume) + "); its signed volume is kept");
      continue;
    }
    if (opt.strict)
      throw InputError(ch.source, "meshes", "open component " + c.label + ": " + c.open_reason +
                                                " (--strict: every component must be closed)");
    summary.warnings.push_back("open component " + c.label + ": " + c.open_reason +
                               (correcting ? "; left uncorrected and not in the volumes" : "; not in the volumes"));
  }
  if (topo.closed_components.empty())
    summary.warnings.push_back("no closed component: volumes and drifts are left empty");
  if (topo.degenerate_triangles)
    summary.warnings.push_back(std::to_string(topo.degenerate_triangles) +
                               " degenerate triangles (a repeated vertex after welding) carry no volume");
  for (const std::string& w : ch.warnings) summary.warnings.push_back(w);

  std::unique_ptr<VolumeCorrector> corrector;
  if (correcting) {
    corrector = std::make_unique<VolumeCorrector>(ch, topo, co);
    for (const std::string& w : corrector->warnings()) summary.warnings.push_back(w);
  }

  std::vector<double> first_frame;
  if (opt.reference == ReferenceVolume::FirstFrame) {
    FrameEvaluator probe(ch, topo, nullptr, false);
    FrameRow row;
    probe.evaluate(clip, times.front(), row);
    for (const ComponentRow& r : probe.components()) first_frame.push_back(r.skinned);
  }

  if (!opt.output_dir.empty()) prepare_output_dir(opt.output_dir, opt.force);
  summary.report_path = opt.report_path.empty()
                            ? (std::filesystem::path(opt.output_dir) / "volume.csv").string()
                            : opt.report_path;

  std::unique_ptr<ObjWriter> obj;
  std::unique_ptr<GlbSequenceWriter> glb;
  std::unique_ptr<RigWriter> rig;
  if (opt.format == OutputFormat::Obj) obj = std::make_unique<ObjWriter>(ch);
  if (opt.format == OutputFormat::Glb) {
    glb = std::make_unique<GlbSequenceWriter>(*opt.model, ch, opt.input_path);
    for (const std::string& w : glb->warnings()) summary.warnings.push_back(w);
  }
  if (opt.format == OutputFormat::Rig) {
    const int clip_index = clip ? int(clip - ch.clips.data()) : -1;
    rig = std::make_unique<RigWriter>(*opt.model, ch, opt.input_path, clip_index, times);
    for (const std::string& w : rig->warnings()) summary.warnings.push_back(w);
  }
  const size_t nc = topo.closed_components.size();
  summary.rows.resize(times.size());
  std::vector<ComponentRow> component_rows(opt.component_report_path.empty() ? 0 : times.size() * nc);
  std::vector<CorrectionSkip> skips(times.size() * nc, CorrectionSkip::None);
  unsigned threads = opt.threads ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = unsigned(std::min<size_t>(threads, times.size()));

  std::atomic<size_t> next{0}, done{0}, damped{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex mutex;
  auto work = [&] {
    try {
      FrameEvaluator eval(ch, topo, corrector.get(), opt.oracle, opt.reference, first_frame);
      eval.set_float32_output(glb != nullptr);
      eval.set_bind_deltas(rig != nullptr);
      std::string buffer;
      for (size_t k; !stop && (k = next.fetch_add(1)) < times.size();) {
        if (opt.cancel && opt.cancel->load()) throw Interrupted("interrupted");
        FrameRow& row = summary.rows[k];
        row.frame = k;
        eval.evaluate(clip, times[k], row);
        for (size_t i = 0; i < nc; ++i) {
          skips[k * nc + i] = eval.components()[i].skip;
          if (!component_rows.empty()) component_rows[k * nc + i] = eval.components()[i];
        }
        if (obj) {
          std::string header = "# volskin frame " + std::to_string(k) + " time ";
          append_double(header, times[k]);
          header += '\n';
          obj->format(eval.positions().data(), eval.normals().data(), header, buffer);
          write_file_atomic((std::filesystem::path(opt.output_dir) / frame_name(k, "obj")).string(), buffer);
        }
        if (glb) {
          glb->format(eval.positions().data(), eval.normals().data(), buffer);
          write_file_atomic((std::filesystem::path(opt.output_dir) / frame_name(k, "glb")).string(), buffer);
        }
        if (rig) rig->set_frame(k, eval.bind_deltas().data());
        damped += eval.damped_deltas();
        const size_t finished = ++done;
        if (progress) {
          std::lock_guard<std::mutex> lock(mutex);
          progress(finished, times.size());
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  if (damped)
    summary.warnings.push_back(std::to_string(damped.load()) +
                               " vertex-frames have a near-singular blended skinning matrix (a joint scaled to nearly 0): "
                               "their morph deltas use a damped least-squares inverse and may not replay exactly");
  if (rig) {
    summary.rig_path = (std::filesystem::path(opt.output_dir) /
                        (std::filesystem::path(opt.input_path).stem().string() + ".glb")).string();
    write_file_atomic(summary.rig_path, rig->finish(opt.rig_storage));
  }

  // Frames where a component could not be corrected, one warning per component and reason.
  for (size_t i = 0; i < nc; ++i) {
    std::map<CorrectionSkip, std::vector<size_t>> by_reason;
    for (size_t k = 0; k < times.size(); ++k)
      if (skip_reason(skips[k * nc + i])) by_reason[skips[k * nc + i]].push_back(k);
    for (const auto& [reason, frames] : by_reason) {
      std::string list;
      for (size_t j = 0; j < frames.size() && j < 10; ++j) list += (j ? ", " : "") + std::to_string(frames[j]);
      if (frames.size() > 10) list += ", ...";
      summary.warnings.push_back("component " + topo.components[topo.closed_components[i]].label + ": " +
                                 std::to_string(frames.size()) + " frames (" + list + ") " + skip_reason(reason));
    }
  }

  for (const FrameRow& r : summary.rows) {
    if (!std::isnan(r.skinned_drift)) summary.max_abs_skinned_drift = std::max(summary.max_abs_skinned_drift, std::abs(r.skinned_drift));
    if (!std::isnan(r.corrected_drift)) summary.max_abs_drift = std::max(summary.max_abs_drift, std::abs(r.corrected_drift));
    if (!std::isnan(r.exact_drift)) summary.max_abs_exact_drift = std::max(summary.max_abs_exact_drift, std::abs(r.exact_drift));
  }
  write_file_atomic(summary.report_path, format_report(summary.rows));
  if (!opt.component_report_path.empty()) {
    std::string s =
        "frame,time,component,label,target_volume,skinned_volume,corrected_volume,skinned_drift,corrected_drift,"
        "exact_volume,exact_drift,max_displacement,rms_displacement\n";
    for (size_t k = 0; k < times.size(); ++k)
      for (size_t i = 0; i < nc; ++i) {
        const ComponentRow& r = component_rows[k * nc + i];
        s += std::to_string(k) + ',';
        append_double(s, times[k]);
        s += ',' + std::to_string(topo.closed_components[i]) + ',' + csv_quoted(topo.components[topo.closed_components[i]].label) + ',';
        append_double(s, r.target);
        s += ',';
        append_double(s, r.skinned);
        s += ',';
        append_double(s, r.corrected);
        s += ',' + drift(r.skinned, r.target) + ',' + drift(r.corrected, r.target) + ',';
        append_optional(s, r.exact);
        s += ',' + (std::isnan(r.exact) ? std::string() : drift(r.exact, r.target)) + ',';
        append_double(s, r.max_displacement);
        s += ',';
        append_double(s, r.vertices ? std::sqrt(r.sum_sq_displacement / r.vertices) : 0.0);
        s += '\n';
      }
    write_file_atomic(opt.component_report_path, s);
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace volskin
