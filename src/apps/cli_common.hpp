// Command-line pieces shared by the four programs: the same argument style (upper-case
// positional names), the same footer (exit codes, then the document) and the same checks.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "egress/version.hpp"

namespace egress::apps {

/// "--version" text: "PROGRAM VERSION (COMMIT)".
inline std::string version_text(const std::string& program) {
  return program + " " + egress::kVersion + " (" + egress::kGitCommit + ")";
}

/// The footer of every --help: exit codes, then where the formats are documented.
inline std::string footer(const std::string& exit_codes, const std::string& doc) {
  return "Exit codes: " + exit_codes + "\nDocumentation: " + doc + " (README.md for the overview).";
}

/// -j/--threads: a whole number >= 0 (0 = all cores), with a short message otherwise
/// (CLI11's NonNegativeNumber prints its upper bound, DBL_MAX, in full).
inline CLI::Validator thread_count() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        std::size_t used = 0;
        long long n = -1;
        try {
          n = std::stoll(s, &used);
        } catch (...) {
          used = 0;
        }
        if (used != s.size() || n < 0 || n > 4096) {
          return "must be a whole number of threads from 0 (all cores) to 4096, not '" + s + "'";
        }
        return "";
      },
      "N >= 0");
}

/// --max-evaluations and similar: a whole number >= 1.
inline CLI::Validator positive_count() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        std::size_t used = 0;
        long long n = 0;
        try {
          n = std::stoll(s, &used);
        } catch (...) {
          used = 0;
        }
        if (used != s.size() || n < 1) return "must be a whole number >= 1, not '" + s + "'";
        return "";
      },
      "N >= 1");
}

}  // namespace egress::apps
