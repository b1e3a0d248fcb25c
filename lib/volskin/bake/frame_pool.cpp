#include "bake/frame_pool.h"

#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "volskin/errors.h"

namespace volskin {

void run_frames(size_t count, unsigned threads, const std::function<FrameJob()>& make_job,
                const std::atomic<bool>* cancel, const std::function<void(size_t)>& after_frame, size_t window) {
  std::atomic<size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex mutex;
  // With a window: which frames finished, and the first one that has not.
  // The worker holding that frame never waits, so the others always resume.
  std::vector<char> finished(window ? count : 0);
  size_t oldest = 0;
  std::condition_variable frame_done;
  auto work = [&] {
    try {
      const FrameJob job = make_job();
      for (size_t k; !stop && (k = next.fetch_add(1)) < count;) {
        if (window) {
          std::unique_lock<std::mutex> lock(mutex);
          frame_done.wait(lock, [&] { return stop || k < oldest + window; });
          if (stop) break;
        }
        if (cancel && cancel->load()) throw Interrupted("interrupted");
        job(k);
        const size_t finished_count = ++done;
        if (after_frame || window) {
          std::lock_guard<std::mutex> lock(mutex);
          if (window) {
            finished[k] = 1;
            while (oldest < count && finished[oldest]) ++oldest;
            frame_done.notify_all();
          }
          if (after_frame) after_frame(finished_count);
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
      frame_done.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace volskin
