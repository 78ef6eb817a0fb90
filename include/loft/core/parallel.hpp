/// \file
/// \brief `loft::parallel_for` and `loft::parallel_tasks`: the std::thread loop splitters of loft
/// (batch evaluators, the per-plane and per-run tasks of the repair).
#ifndef LOFT_CORE_PARALLEL_HPP
#define LOFT_CORE_PARALLEL_HPP

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace loft {

/// The number of threads loft uses when a caller passes `threads <= 0`: the hardware
/// concurrency (at least 1).
inline int default_thread_count() noexcept {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

/// Calls `body(begin_i, end_i)` on contiguous chunks that cover `[begin, end)`, on up to
/// `threads` threads (`threads <= 0`: `default_thread_count()`). Chunks are at least `grain` long,
/// so small ranges run on the calling thread. The first exception thrown by a chunk is rethrown
/// on the calling thread after all chunks ended.
template <class Body>
void parallel_for(std::ptrdiff_t begin, std::ptrdiff_t end, Body&& body, int threads = 0,
                  std::ptrdiff_t grain = 1024) {
  if (end <= begin) return;
  if (threads <= 0) threads = default_thread_count();
  const std::ptrdiff_t n = end - begin;
  const std::ptrdiff_t max_chunks =
      std::max<std::ptrdiff_t>(1, n / std::max<std::ptrdiff_t>(1, grain));
  const std::ptrdiff_t chunks = std::min<std::ptrdiff_t>(threads, max_chunks);
  if (chunks <= 1) {
    body(begin, end);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(chunks));
  pool.reserve(static_cast<std::size_t>(chunks - 1));
  auto run = [&](std::ptrdiff_t c) {
    const std::ptrdiff_t b = begin + n * c / chunks, e = begin + n * (c + 1) / chunks;
    try {
      body(b, e);
    } catch (...) {
      errors[static_cast<std::size_t>(c)] = std::current_exception();
    }
  };
  for (std::ptrdiff_t c = 1; c < chunks; ++c) pool.emplace_back(run, c);
  run(0);
  for (auto& t : pool) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

/// Calls `task(t)` for `t` in `[0, count)` on up to `threads` threads (`threads <= 0`:
/// `default_thread_count()`), each thread taking the next task not yet taken (in increasing
/// order), so tasks of uneven cost balance (`parallel_for` instead splits a range into equal
/// contiguous chunks). With one thread or one task the tasks run in order on the calling thread.
///
/// Results do not depend on the thread count when every task writes only its own results (only
/// the schedule does). After a task throws no further task is started; the exception of the
/// lowest failing task is rethrown on the calling thread once the running tasks ended. Every task
/// below it had been started before it, so this is the exception a sequential loop would throw.
template <class Task>
void parallel_tasks(int count, Task&& task, int threads = 0) {
  if (count <= 0) return;
  if (threads <= 0) threads = default_thread_count();
  if (threads <= 1 || count == 1) {
    for (int t = 0; t < count; ++t) task(t);
    return;
  }
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(count));
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  auto work = [&]() {
    for (int t = next++; t < count && !failed; t = next++) {
      try {
        task(t);
      } catch (...) {
        errors[static_cast<std::size_t>(t)] = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  const int workers = std::min(threads, count);
  pool.reserve(static_cast<std::size_t>(workers - 1));
  for (int k = 1; k < workers; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace loft

#endif  // LOFT_CORE_PARALLEL_HPP
