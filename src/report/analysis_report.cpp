// The study report's sections of a limit search, an uncertain design and a sensitivity design,
// each from its file when present: limit curves (analysis_limits.cpp), the probability map
// (analysis_probability.cpp), Sobol' index bars (analysis_sensitivity.cpp); then the
// conditioned and binned maps (study_binned_maps.cpp).
#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;

std::string analysis_sections(const fs::path& dir, const fs::path& figs,
                              std::vector<std::string>& notes) {
  std::string html;
  // A sensitivity design's critical values (limits.csv by Saltelli point) are drawn in its
  // section (their histogram), not as limit curves over thousands of points.
  const bool by_point =
      fs::exists(dir / "limits.csv") && read_table(dir / "limits.csv").col("matrix") >= 0;
  if (fs::exists(dir / "limits.csv") && !by_point) html += limit_section(dir, figs, notes);
  if (fs::exists(dir / "probability.csv")) html += probability_section(dir, figs);
  if (fs::exists(dir / "sensitivity.csv")) html += sensitivity_section(dir, figs);
  html += conditioned_maps_section(dir, figs);
  return html;
}

}  // namespace egress::report
