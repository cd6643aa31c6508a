// Plausibility warnings of a design's runs, printed before a study or a driver search runs.
// A warning that many runs share (same file and JSON path, same text but for its numbers) is
// printed once with the number of runs it concerns and the first of them; invalid runs are
// left to the runner's report.
#pragma once

#include <algorithm>
#include <cstddef>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "egress/io/errors.hpp"
#include "egress/study/design.hpp"
#include "io/sheet.hpp"

namespace egress::apps {

/// At most this many runs are checked (evenly spread over the design beyond it).
inline constexpr long kMaxWarningRuns = 20000;

inline void print_design_warnings(const study::Design& design, const std::string& program,
                                  std::ostream& log) {
  const long n = study::run_count(design);
  const long checked = std::min(n, kMaxWarningRuns);
  struct Seen {
    std::string first_line;
    long first_run = 0;
    long count = 0;
  };
  std::map<std::string, Seen> seen;  // by "FILE: PATH" and the text of the warning
  std::vector<std::string> order;
  for (long k = 0; k < checked; ++k) {
    const long run_id = checked == n ? k : static_cast<long>(static_cast<double>(k) * n / checked);
    try {
      const io::ResolvedRun run = study::expand_run(design, run_id);
      const RunInputs inputs = io::parse_run(run);
      for (const std::string& line : io::warning_lines(run, inputs)) {
        // "warning: FILE: PATH: value V: TEXT": the key is the text up to the value and the
        // rest without its digits (one warning of a path, whatever the value; two warnings of
        // one path stay two).
        const std::size_t v = line.find(": value ");
        std::string key = line.substr(0, v == std::string::npos ? line.size() : v);
        if (v != std::string::npos) {
          key += '\n';
          for (std::size_t i = v; i < line.size(); ++i) {
            if (line[i] < '0' || line[i] > '9') key += line[i];
          }
        }
        auto [it, fresh] = seen.try_emplace(key, Seen{line, run_id, 0});
        if (fresh) order.push_back(key);
        ++it->second.count;
      }
    } catch (const io::InputError&) {
      // reported by the runner with its run id
    }
  }
  for (const std::string& key : order) {
    const Seen& s = seen[key];
    log << program << ": " << s.first_line;
    if (n > 1) {
      log << " (run " << s.first_run << "; " << s.count << " of " << checked << " runs"
          << (checked < n ? " checked" : "") << ")";
    }
    log << "\n";
  }
}

}  // namespace egress::apps
