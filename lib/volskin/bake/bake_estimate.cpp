#include "bake/bake_estimate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "volskin/errors.h"


namespace volskin {
namespace {

// Writing, per byte (formatting included: shortest round-trip text for OBJ,
// the texture's encoding for VAT), as if on one thread; and CGAL's exact volume of a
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

// The mean of the samples after the first (which also warms the buffers), or the first alone.
double typical(const std::vector<double>& samples) {
  if (samples.size() < 2) return samples.empty() ? 0 : samples[0];
  double sum = 0;
  for (size_t i = 1; i < samples.size(); ++i) sum += samples[i];
  return sum / double(samples.size() - 1);
}

// One frame's evaluation on one thread, and of it the fast exact volume's.
double measure_frame_seconds(const EstimateInputs& in, size_t& sampled, double& exact) {
  EvaluatorOptions eo = in.eo;
  eo.keep_lbs = eo.keep_base = in.opt.quality;
  FrameEvaluator eval(in.ch, in.topo, in.corrector, eo);
  FrameRow row;
  std::vector<double> seconds, exact_seconds;
  const Clock::time_point start = Clock::now();
  for (size_t k : sample_frames(in.times.size(), in.opt.exact_check == ExactCheck::Cgal)) {
    const Clock::time_point t0 = Clock::now();
    const double exact_before = eval.exact_seconds();
    try {
      eval.evaluate(in.clip, in.times[k], row);
      if (in.sink.needs().normals) eval.normals();  // as the bake's workers do for the sink
    } catch (const InputError&) {
      break;  // bad input in a frame: the bake finds it, in frame order, and says which
    }
    seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    exact_seconds.push_back(eval.exact_seconds() - exact_before);
    if (std::chrono::duration<double>(Clock::now() - start).count() > 0.3) break;
  }
  sampled = seconds.size();
  exact = typical(exact_seconds);
  return in.opt.quality ? 2 * typical(seconds) : typical(seconds);  // --quality evaluates the previous frame again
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
  const double write = double(e.bytes) / kWriteBytesPerSecond;  // one disk, and rig and vat finish on one thread
  double cgal = 0;
  if (in.opt.exact_check == ExactCheck::Fast && !in.topo.closed_components.empty())
    cgal = kCgalPerFastExact * exact * std::min<double>(3, double(frames));  // measured: it does not gain from threads
  e.seconds = in.setup_seconds + std::ceil(double(frames) / threads) * e.frame_seconds + write + cgal;
  return e;
}

BakeSummary estimate_bake(const Character& ch, BakeOptions options) {
  options.dry_run = true;
  options.on_start = nullptr;
  return bake(ch, options);
}

}  // namespace volskin
