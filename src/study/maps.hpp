// Go/no-go maps: for a pair of factors (a, b), per cell (level of a, level of b) over all other
// factors, the egress fraction and the median egress time of the egressed runs.
//
// Built from summary rows in run_id order, so a map is exactly a recount of summary.csv. Levels
// are the factor columns' text in summary.csv, in order of first appearance by run_id. Cells:
// egress fraction = runs with outcome "egressed" / all runs of the cell (every outcome,
// numerical_failure included), shortest round-trip; median = middle egress_time_s of the
// egressed runs (mean of the two middle ones for an even count); empty when a cell has no runs
// (fraction) or no egressed run (median).
//
// Conditioning (docs/study.md, "Maps"): a map may keep only the rows whose other factors have
// chosen levels (`where`), or be drawn once per level of a third factor (`facet`). An axis of a
// sampled factor (lhs, sobol, uncertain, sensitivity) is cut into quantile bins: `bins` equal
// shares of the map's rows, levels "[lo, hi)" in ascending order.
#pragma once

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace egress::study {

struct MapSpec {
  std::string column_a, column_b;  ///< factor column names (summary.csv header)
  int index_a = 0, index_b = 0;    ///< their positions in a summary row
  int bins_a = 0, bins_b = 0;      ///< quantile bins of an axis (0: its levels)
  std::string facet_column;        ///< "" or a third factor: one map per level of it
  int facet_index = -1;
  /// Keep only rows whose column (name, position) has one of these texts.
  struct Where {
    std::string column;
    int index = 0;
    std::vector<std::string> levels;
  };
  std::vector<Where> where;

  /// As recorded in manifest.json ({"a", "b"} plus "bins_a", "bins_b", "facet", "where").
  nlohmann::ordered_json to_json() const;
  /// From the manifest, with column positions looked up in `header`; std::runtime_error if a
  /// column is not in it.
  static MapSpec from_json(const nlohmann::ordered_json& j, const std::vector<std::string>& header);
};

class GoNoGoMap {
 public:
  explicit GoNoGoMap(MapSpec spec, std::string facet_level = "", bool has_facet = false)
      : spec_(std::move(spec)), facet_level_(std::move(facet_level)), has_facet_(has_facet) {}

  /// One summary row (fields in summary.csv order).
  void add(const std::vector<std::string>& row, bool egressed, double egress_time_s);
  /// Binned axes: cuts the quantile bins and counts the rows (after the last add).
  void finish();

  const MapSpec& spec() const { return spec_; }
  /// File name stem "<colA>__<colB>" (characters other than A-Z a-z 0-9 . - _ become '_'),
  /// "<colA>__<colB>__<facet>_<level>" for a facet's map.
  std::string file_stem() const;
  /// Pivot CSV: header "<colA>\<colB>", levels of b...; one row per level of a.
  std::string fraction_csv() const;
  std::string median_time_csv() const;
  /// The number of runs of each cell (0 for a pair of levels without runs), same layout.
  std::string runs_csv() const;
  /// Small fixed-width tables (fraction, then median egress time) for the log.
  std::string text_table() const;

 private:
  struct Cell {
    long runs = 0, egressed = 0;
    std::vector<double> egress_times;
  };
  struct Pending {
    std::string a, b;
    bool egressed;
    double t;
  };
  void count(const std::string& a, const std::string& b, bool egressed, double t);
  std::string cell_fraction(int a, int b) const;
  std::string cell_median(int a, int b) const;
  bool median(int a, int b, double& value) const;
  template <typename CellText>
  std::string pivot_csv(CellText text) const;

  MapSpec spec_;
  std::string facet_level_;
  bool has_facet_ = false;
  std::vector<std::string> levels_a_, levels_b_;
  std::map<std::string, int> index_a_, index_b_;
  std::map<std::pair<int, int>, Cell> cells_;
  std::vector<Pending> pending_;  ///< binned maps: rows until finish()
};

/// The maps of a study: one per spec, or one per level of its facet (in order of first
/// appearance by run id), in spec order.
class MapSet {
 public:
  MapSet() = default;
  explicit MapSet(const std::vector<MapSpec>& specs);
  void add(const std::vector<std::string>& row, bool egressed, double egress_time_s);
  void finish();
  bool empty() const { return specs_.empty(); }
  /// The maps in output order (valid after finish()).
  std::vector<const GoNoGoMap*> maps() const;

 private:
  struct Entry {
    MapSpec spec;
    std::vector<std::string> facet_levels;
    std::map<std::string, std::unique_ptr<GoNoGoMap>> by_level;
    std::unique_ptr<GoNoGoMap> single;
  };
  std::vector<MapSpec> specs_;
  std::vector<std::unique_ptr<Entry>> entries_;
};

/// Quantile bin edges of `values` (sorted in place): bins + 1 edges at the k/bins quantiles
/// (nearest rank), repeated edges merged, so that each bin holds about len/bins values.
std::vector<double> quantile_edges(std::vector<double>& values, int bins);
/// The bin label "[lo, hi)" (the last bin "[lo, hi]"), numbers to 4 significant digits.
std::string bin_label(const std::vector<double>& edges, std::size_t bin);

}  // namespace egress::study
