// The frame pool's window: workers never run more than `window` frames past
// the oldest unfinished one, and a failing or cancelled frame never leaves
// the others waiting.
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "bake/frame_pool.h"
#include "volskin/errors.h"

using namespace volskin;

namespace {

// Frames 0..count-1 where frame `slow` takes a while: what the other workers
// started meanwhile shows how far ahead they ran.
struct Recorder {
  std::mutex mutex;
  std::set<size_t> unfinished;
  size_t max_ahead = 0, runs = 0;
  explicit Recorder(size_t count) {
    for (size_t k = 0; k < count; ++k) unfinished.insert(k);
  }
  void start(size_t k) {
    std::lock_guard<std::mutex> lock(mutex);
    max_ahead = std::max(max_ahead, k - *unfinished.begin());
    ++runs;
  }
  void end(size_t k) {
    std::lock_guard<std::mutex> lock(mutex);
    unfinished.erase(k);
  }
};

}  // namespace

TEST_CASE("frame pool: with a window, no frame starts window or more frames past the oldest unfinished one") {
  for (size_t window : {size_t(1), size_t(4)}) {
    CAPTURE(window);
    Recorder r(40);
    auto job = [&]() -> FrameJob {
      return [&](size_t k) {
        r.start(k);
        if (k % 13 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(30));
        r.end(k);
      };
    };
    run_frames(40, 3, job, nullptr, {}, window);
    CHECK(r.runs == 40);
    CHECK(r.unfinished.empty());
    CHECK(r.max_ahead < window);
  }
  // Without one the others run ahead of a slow frame (nothing holds them).
  Recorder free_run(40);
  run_frames(
      40, 3,
      [&]() -> FrameJob {
        return [&](size_t k) {
          free_run.start(k);
          if (k == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
          free_run.end(k);
        };
      },
      nullptr, {});
  CHECK(free_run.max_ahead >= 4);
}

TEST_CASE("frame pool: a failing or cancelled frame does not leave windowed workers waiting") {
  auto failing = [&]() -> FrameJob {
    return [&](size_t k) {
      if (k == 2) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        throw std::runtime_error("frame 2 failed");
      }
    };
  };
  CHECK_THROWS_WITH_AS(run_frames(100, 3, failing, nullptr, {}, 2), "frame 2 failed", std::runtime_error);

  std::atomic<bool> cancel{false};
  auto cancelling = [&]() -> FrameJob {
    return [&](size_t k) {
      if (k == 5) cancel = true;
    };
  };
  CHECK_THROWS_AS(run_frames(100, 3, cancelling, &cancel, {}, 2), Interrupted);
}
