// Plausibility warnings of a design's runs, printed before a study or a driver search runs.
// A warning that many runs share (same file and JSON path, same text but for its numbers) is
// printed once with the number of runs it concerns and the first of them; invalid runs are
// left to the runner's report. A limit search's runs beyond its scan depend on the outcomes, so
// its warnings are counted over the scan runs, the runs it makes whatever the outcomes.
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
  // The runs that will run: every run of the design, or a limit search's scan.
  std::vector<long> ids;
  const bool limit = study::is_limit_search(design);
  if (limit) {
    const long combos = study::combination_count(design);
    const long stride = long{1} << design.limit.bisections;
    for (long c = 0; c < combos; ++c) {
      for (long q = 0; q < design.limit.grid_points; q += stride)
        ids.push_back(c * design.limit.grid_points + q);
    }
  }
  const long n = limit ? static_cast<long>(ids.size()) : study::run_count(design);
  const long checked = std::min(n, kMaxWarningRuns);
  struct Seen {
    std::string first_line;
    long first_run = 0;
    long count = 0;
  };
  std::map<std::string, Seen> seen;  // by "FILE: PATH" and the text of the warning
  std::vector<std::string> order;
  for (long k = 0; k < checked; ++k) {
    const long at = checked == n ? k : static_cast<long>(static_cast<double>(k) * n / checked);
    const long run_id = limit ? ids[static_cast<std::size_t>(at)] : at;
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
      log << " (run " << s.first_run << "; " << s.count << " of " << checked
          << (limit ? " scan runs" : " runs") << (checked < n ? " checked" : "") << ")";
    }
    log << "\n";
  }
}

}  // namespace egress::apps
