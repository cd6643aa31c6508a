// Shared by the programs that run many runs (egress-study, egress-optimize): the stop flag
// set by SIGINT/SIGTERM, atomic file writes, UTC timestamps, the text of a value in a CSV.
#pragma once

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "egress/io/output.hpp"
#include "egress/study/stop.hpp"

namespace egress::study {

// StopSignalGuard, stop_requested, request_stop, clear_stop_request: egress/study/stop.hpp.

/// Wall time since t0 [s].
double seconds_since(std::chrono::steady_clock::time_point t0);

/// A file as named in problems and manifests: the path, normalised, with '/' separators.
std::string file_label(const std::filesystem::path& path);

/// The bytes of a file ("" if it cannot be read; callers that must tell report it first).
std::string read_file_bytes(const std::filesystem::path& path);

/// The rule for a `name` that names an output folder results/<name>/: "" if valid, else the
/// rule broken.
std::string output_name_rule(const std::string& name);

/// `s` as one word of a POSIX shell command: as it is when it holds only A-Z a-z 0-9 and
/// "_./-+=:,@%", else in single quotes (a quote as '\'').
std::string shell_word(const std::string& s);

/// The "Report: PROGRAM DIR/" line that ends a study's or a search's log, runnable as printed.
std::string report_line(const std::string& report_program, const std::filesystem::path& dir);

/// A stream that discards what is written to it (the log of --quiet).
std::ostream& null_stream();

/// Current time, "YYYY-MM-DDTHH:MM:SSZ" (one definition, in io).
using io::utc_now;

/// The CSV text of a value: numbers shortest round-trip (integers as integers), strings as
/// they are, booleans true/false, null empty, objects their "name" if it is a string, else
/// (and arrays) compact JSON.
std::string value_text(const nlohmann::json& v);
std::string value_text(const nlohmann::ordered_json& v);

}  // namespace egress::study
