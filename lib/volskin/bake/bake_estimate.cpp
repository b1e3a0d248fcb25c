#include "bake/bake_estimate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "volskin/errors.h"


namespace volskin {
namespace {

// Writing, per byte and worker (formatting included: shortest round-trip
// text for OBJ, the texture's encoding for VAT); and CGAL's exact volume of a
// frame as a multiple of the fast exact volume's, measured in the sample
// (volskin_bench_exact_volume: 822 in CPU time on a 200k-triangle sphere),
// which follows the machine's speed and load as the sample does.
constexpr double kWriteBytesPerSecond = 150e6;
constexpr double kCgalPerFastExact = 800;

using Clock = std::chrono::steady_clock;

// The frames sampled: up to kEstimateSamples, spread over the frames baked.
std::vector<size_t> sample_frames(size_t frames, bool cgal) {
  const size_t n = std::min(frames, cgal ? size_t(1) : kEstimateSamples);
  std::vector<size_t> picked;
  for (size_t i = 0; i < n; ++i) picked.push_back(n == 1 ? frames / 2 : i * (frames - 1) / (n - 1));
  return picked;
}

// One frame's evaluation on one thread: the mean of the samples after the
// first (which also warms the buffers), or the first alone.
double measure_frame_seconds(const EstimateInputs& in, size_t& sampled, double& exact) {
  EvaluatorOptions eo = in.eo;
  eo.keep_lbs = eo.keep_base = in.opt.quality;
  FrameEvaluator eval(in.ch, in.topo, in.corrector, eo);
  FrameRow row;
  double first = 0, rest = 0;
  sampled = 0;
  const Clock::time_point start = Clock::now();
  for (size_t k : sample_frames(in.times.size(), in.opt.exact_check == ExactCheck::Cgal)) {
    const Clock::time_point t0 = Clock::now();
    try {
      eval.evaluate(in.clip, in.times[k], row);
    } catch (const InputError&) {
      break;  // bad input in a frame: the bake finds it, in frame order, and says which
    }
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    (sampled ? rest : first) += s;
    ++sampled;
    if (std::chrono::duration<double>(Clock::now() - start).count() > 0.3) break;
  }
  exact = sampled ? eval.exact_seconds() / double(sampled) : 0;
  const double seconds = sampled > 1 ? rest / double(sampled - 1) : first;
  return in.opt.quality ? 2 * seconds : seconds;  // --quality evaluates the previous frame again
}

}  // namespace

BakeEstimate estimate_bake_cost(const EstimateInputs& in) {
  BakeEstimate e;
  const size_t frames = in.times.size();
  e.bytes = in.sink.estimated_bytes(frames);
  double exact = 0;  // of a frame, by the fast exact volume
  e.frame_seconds = measure_frame_seconds(in, e.sampled_frames, exact);
  unsigned threads = in.opt.threads ? in.opt.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = unsigned(std::clamp<size_t>(frames, 1, threads));
  const double write = double(e.bytes) / kWriteBytesPerSecond;
  const double per_frame = e.frame_seconds + (frames ? write / double(frames) : 0);
  double cgal = 0;
  if (in.opt.exact_check == ExactCheck::Fast && !in.topo.closed_components.empty())
    cgal = kCgalPerFastExact * exact * std::ceil(std::min<double>(3, double(frames)) / threads);
  e.seconds = in.setup_seconds + std::ceil(double(frames) / threads) * per_frame + cgal;
  return e;
}

BakeSummary estimate_bake(const Character& ch, BakeOptions options) {
  options.dry_run = true;
  options.on_start = nullptr;
  return bake(ch, options);
}

}  // namespace volskin
