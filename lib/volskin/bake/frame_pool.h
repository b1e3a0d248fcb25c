// Frames in parallel: a small pool where each thread owns its worker state and
// takes the next frame index, so the work per frame is independent of which
// thread runs it (the output is the same for any thread count).
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>

namespace volskin {

/// The job of one thread: called with frame indices, one at a time.
using FrameJob = std::function<void(size_t)>;

/// Calls `make_job()` once on each of `threads` threads (the caller's among
/// them), then runs the jobs over frames 0..count-1, each frame once.
/// `after_frame(done)` is called after each frame, one call at a time. Stops
/// at the first exception, which is rethrown, or when `*cancel` becomes true
/// (throws Interrupted); the frames already finished are complete.
/// `window` > 0: frame k starts only once every frame before k - window + 1
/// has finished, so that at most `window` frames are in flight past the
/// oldest unfinished one (what a sink that writes in frame order buffers).
void run_frames(size_t count, unsigned threads, const std::function<FrameJob()>& make_job,
                const std::atomic<bool>* cancel, const std::function<void(size_t)>& after_frame,
                size_t window = 0);

}  // namespace volskin
