// Runs a long library call (a bake, a diff) on a worker thread with the GIL
// released, while the calling thread polls Python's signals every 50 ms: a
// KeyboardInterrupt sets the bake's cancel flag, the bake stops (frames written
// so far are complete) and the KeyboardInterrupt is raised. `on_poll` runs on
// the calling thread with the GIL held (progress callbacks into Python; what it
// raises cancels the call the same way).
#pragma once

#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <future>
#include <thread>

namespace volskin_py {

template <class F>
auto run_cancellable(F fn, std::atomic<bool>& cancel, const std::function<void()>& on_poll = {}) -> decltype(fn()) {
  using R = decltype(fn());
  std::packaged_task<R()> task(std::move(fn));
  std::future<R> result = task.get_future();
  std::exception_ptr python_error;  // raised by a signal handler or on_poll
  {
    pybind11::gil_scoped_release release;
    std::thread worker(std::move(task));
    while (result.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      pybind11::gil_scoped_acquire acquire;
      if (python_error) continue;
      try {
        if (PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
        if (on_poll) on_poll();
      } catch (...) {
        python_error = std::current_exception();
        cancel = true;
      }
    }
    worker.join();
  }
  if (python_error) std::rethrow_exception(python_error);  // before the bake's own Interrupted
  if (on_poll) on_poll();                                  // the last progress
  return result.get();
}

}  // namespace volskin_py
