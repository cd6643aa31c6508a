// What several benchmarks share: the runs of a bundled design, expanded as egress-study expands
// them.
#pragma once

#include <filesystem>
#include <vector>

#include "egress/io/load.hpp"
#include "egress/sim/simulate.hpp"
#include "egress/study/design.hpp"

namespace egress::bench {

/// Every run of the design at `design_file` (relative to the source tree), parsed.
inline std::vector<RunInputs> design_runs(const char* design_file) {
  const study::Design design =
      study::load_design(std::filesystem::path(EGRESS_SOURCE_DIR) / design_file);
  const long n = study::run_count(design);
  std::vector<RunInputs> runs;
  runs.reserve(static_cast<std::size_t>(n));
  for (long id = 0; id < n; ++id) runs.push_back(io::parse_run(study::expand_run(design, id)));
  return runs;
}

}  // namespace egress::bench
