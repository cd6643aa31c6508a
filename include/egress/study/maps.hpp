// Go/no-go maps: for a pair of factors (a, b), per cell (level of a, level of b) over all other
// factors, the egress fraction and the median egress time of the egressed runs.
//
// Built from summary rows in run_id order, so a map is exactly a recount of summary.csv. Levels
// are the factor columns' text in summary.csv, in order of first appearance by run_id. Cells:
// egress fraction = runs with outcome "egressed" / all runs of the cell (every outcome,
// numerical_failure included), shortest round-trip; median = middle egress_time_s of the
// egressed runs (mean of the two middle ones for an even count); empty when a cell has no runs
// (fraction) or no egressed run (median).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace egress::study {

struct MapSpec {
  std::string column_a, column_b;  ///< factor column names (summary.csv header)
  int index_a = 0, index_b = 0;    ///< their positions in a summary row
};

class GoNoGoMap {
 public:
  explicit GoNoGoMap(MapSpec spec) : spec_(std::move(spec)) {}

  /// One summary row (fields in summary.csv order).
  void add(const std::vector<std::string>& row, bool egressed, double egress_time_s);

  const MapSpec& spec() const { return spec_; }
  /// File name stem "<colA>__<colB>" (characters other than A-Z a-z 0-9 . - _ become '_').
  std::string file_stem() const;
  /// Pivot CSV: header "<colA>\<colB>", levels of b...; one row per level of a.
  std::string fraction_csv() const;
  std::string median_time_csv() const;
  /// Small fixed-width tables (fraction, then median egress time) for the log.
  std::string text_table() const;

 private:
  struct Cell {
    long runs = 0, egressed = 0;
    std::vector<double> egress_times;
  };
  std::string cell_fraction(int a, int b) const;
  std::string cell_median(int a, int b) const;
  bool median(int a, int b, double& value) const;
  template <typename CellText>
  std::string pivot_csv(CellText text) const;

  MapSpec spec_;
  std::vector<std::string> levels_a_, levels_b_;
  std::map<std::string, int> index_a_, index_b_;
  std::map<std::pair<int, int>, Cell> cells_;
};

}  // namespace egress::study
