// The parallel loop (see egress/study/batch.hpp).
#include "egress/study/batch.hpp"

#include <omp.h>

#include <exception>

#include "study/support.hpp"

namespace egress::study {

int batch_threads(int requested) { return requested > 0 ? requested : omp_get_max_threads(); }

BatchStats run_batch_any(long count, const BatchOptions& options,
                         const std::function<std::any(long)>& task,
                         const std::function<void(long, std::any*, const std::string*)>& done) {
  BatchStats stats;
  std::exception_ptr done_error;  // done() threw: stop, and rethrow after the loop
  const int threads = batch_threads(options.threads);
  const int chunk = options.chunk > 0 ? options.chunk : 1;
#pragma omp parallel for schedule(dynamic, chunk) num_threads(threads)
  for (long i = 0; i < count; ++i) {
    if (stop_requested()) continue;
    std::any result;
    std::string error;
    bool failed = false;
    try {
      result = task(i);
    } catch (const std::exception& e) {
      failed = true;
      error = e.what();
    } catch (...) {
      failed = true;
      error = "unknown exception";
    }
#pragma omp critical(egress_batch_done)
    {
      ++stats.finished;
      try {
        done(i, failed ? nullptr : &result, failed ? &error : nullptr);
        if (options.progress) options.progress(stats.finished, count);
      } catch (...) {
        if (!done_error) done_error = std::current_exception();
        request_stop();
      }
    }
  }
  if (done_error) std::rethrow_exception(done_error);
  stats.stopped = stop_requested();
  return stats;
}

}  // namespace egress::study
