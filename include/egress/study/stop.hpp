// The stop flag of the long calls (a study, an optimisation, a batch of runs): SIGINT and
// SIGTERM set it while a StopSignalGuard is installed, and the runners stop scheduling work
// when it is set. Public for programs and bindings that run batches themselves (the Python
// module turns a stop into KeyboardInterrupt).
#pragma once

namespace egress::study {

/// Installs SIGINT/SIGTERM handlers for its lifetime and clears the stop flag; the previous
/// handlers are restored when it goes. The handler only sets a lock-free flag; SA_RESETHAND:
/// a second signal takes the default action.
class StopSignalGuard {
 public:
  StopSignalGuard();
  ~StopSignalGuard();
  StopSignalGuard(const StopSignalGuard&) = delete;
  StopSignalGuard& operator=(const StopSignalGuard&) = delete;

 private:
  struct Saved;
  Saved* saved_;
};

/// True once a signal arrived (or request_stop was called) since the guard was installed.
bool stop_requested();
/// Sets the stop flag (testing hooks: "stop after N" behaves exactly as a signal).
void request_stop();
/// Clears the stop flag (as installing a StopSignalGuard does).
void clear_stop_request();

}  // namespace egress::study
