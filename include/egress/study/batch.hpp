// The one parallel loop of the programs that run many runs: the study, its validation pass,
// the rounds of a limit search and the optimiser's evaluations all go through run_batch.
//
// run_batch(count, options, task, done): task(i) for i in [0, count) on `threads` threads
// (OpenMP, schedule(dynamic, chunk)); every item is run on its own, nothing is shared between
// items but what `done` touches. done(i, result, error) is called once per finished item,
// serialised (never two at a time), in completion order: `error` is null on success, else the
// message of the exception task(i) threw (the caller turns it into a row: a failing run never
// stops the batch). Once study::stop_requested() is true (SIGINT, SIGTERM, a testing hook),
// items not yet started are skipped: their `done` is never called. Determinism is the caller's:
// a result must be a function of its item only, and whatever `done` accumulates must not
// depend on the order of completion.
#pragma once

#include <any>
#include <functional>
#include <string>
#include <utility>

namespace egress::study {

struct BatchOptions {
  int threads = 0;  ///< 0: all cores (omp_get_max_threads(), so OMP_NUM_THREADS is honoured)
  int chunk = 1;    ///< items handed to a thread at a time (dynamic schedule)
  /// Called after each done(), serialised, with the items finished so far and the count: where
  /// a caller prints progress (study::Progress). It only reads; it never changes a result.
  std::function<void(long finished, long count)> progress;
};

struct BatchStats {
  long finished = 0;     ///< items whose done() was called
  bool stopped = false;  ///< the stop flag was set: some items may have been skipped
};

/// The number of threads `requested` means (0: all cores).
int batch_threads(int requested);

/// Type-erased core of run_batch.
BatchStats run_batch_any(long count, const BatchOptions& options,
                         const std::function<std::any(long)>& task,
                         const std::function<void(long, std::any*, const std::string*)>& done);

/// Runs task(i) for every i in [0, count) in parallel; done(i, &result, nullptr) or
/// done(i, nullptr, &message) per finished item, serialised (see the file comment).
template <typename Result, typename Task, typename Done>
BatchStats run_batch(long count, const BatchOptions& options, Task&& task, Done&& done) {
  return run_batch_any(
      count, options, [&task](long i) { return std::any(Result(task(i))); },
      [&done](long i, std::any* result, const std::string* error) {
        done(i, result != nullptr ? std::any_cast<Result>(result) : nullptr, error);
      });
}

}  // namespace egress::study
