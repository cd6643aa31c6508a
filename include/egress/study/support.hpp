// Shared by the programs that run many runs (egress-study, egress-optimize): the stop flag
// set by SIGINT/SIGTERM, atomic file writes, UTC timestamps, the text of a value in a CSV.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace egress::study {

/// Installs SIGINT/SIGTERM handlers for its lifetime and clears the stop flag. The handler
/// only sets a lock-free flag; SA_RESETHAND: a second signal takes the default action.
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

/// Writes `text` to path atomically (path.tmp, then rename); std::runtime_error on failure.
void write_atomically(const std::filesystem::path& path, const std::string& text);

/// Current time, "YYYY-MM-DDTHH:MM:SSZ".
std::string utc_now();

/// The CSV text of a value: numbers shortest round-trip (integers as integers), strings as
/// they are, booleans true/false, null empty, objects their "name" if it is a string, else
/// (and arrays) compact JSON.
std::string value_text(const nlohmann::json& v);
std::string value_text(const nlohmann::ordered_json& v);

}  // namespace egress::study
