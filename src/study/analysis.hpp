// What a study computes from its summary rows besides the maps: the critical limits of a limit
// search (limits.csv), the egress probability per combination of an uncertain design
// (probability.csv) and the Sobol' indices of a sensitivity design (sensitivity.csv).
//
// Each is a pure recount of summary.csv rows in run id order, built from a JSON spec that the
// study records in manifest.json ("analysis"), so that `egress-study merge` computes the same
// bytes from the shards' rows as the unsharded study. Formats: docs/study.md.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace egress::study {

class Analysis {
 public:
  virtual ~Analysis() = default;
  /// One summary row (fields in summary.csv order), in run id order.
  virtual void add(const std::vector<std::string>& row) = 0;
  /// The output file name in the study folder, e.g. "limits.csv".
  virtual std::string file_name() const = 0;
  /// The file's contents (after the last add).
  virtual std::string csv() const = 0;
  /// Lines for the log, and figures for manifest.json (key, object).
  virtual std::string log_text() const = 0;
  virtual std::string manifest_key() const = 0;
  virtual nlohmann::ordered_json manifest_figures() const = 0;
};

/// The analysis a spec describes (null for a null spec); std::runtime_error if the spec is
/// malformed or names a column that is not in `header`.
std::unique_ptr<Analysis> make_analysis(const nlohmann::ordered_json& spec,
                                        const std::vector<std::string>& header);

/// Every analysis a spec describes (none for a null spec): make_analysis's, preceded, for a
/// sensitivity design whose output is a critical value, by the limit search's limits.csv (one
/// row per Saltelli point).
std::vector<std::unique_ptr<Analysis>> make_analyses(const nlohmann::ordered_json& spec,
                                                     const std::vector<std::string>& header);

/// The outcome classes of a limit search: 1 success, 0 failure.
bool is_success(const std::vector<std::string>& success, const std::string& outcome);

}  // namespace egress::study
