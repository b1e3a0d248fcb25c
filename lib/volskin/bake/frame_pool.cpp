#include "bake/frame_pool.h"

#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "volskin/errors.h"

namespace volskin {

void run_frames(size_t count, unsigned threads, const std::function<FrameJob()>& make_job,
                const std::atomic<bool>* cancel, const std::function<void(size_t)>& after_frame) {
  std::atomic<size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex mutex;
  auto work = [&] {
    try {
      const FrameJob job = make_job();
      for (size_t k; !stop && (k = next.fetch_add(1)) < count;) {
        if (cancel && cancel->load()) throw Interrupted("interrupted");
        job(k);
        const size_t finished = ++done;
        if (after_frame) {
          std::lock_guard<std::mutex> lock(mutex);
          after_frame(finished);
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
}

}  // namespace volskin
