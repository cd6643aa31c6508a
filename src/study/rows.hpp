// Internal to the study library: the pieces shared by a study and a merge of shards. Atomic
// output files, the row sink that writes summary.csv and timings.csv in run id order and feeds
// the maps and analyses, the shard slice, small text helpers.
#pragma once

#include <filesystem>
#include <fstream>
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "study/analysis.hpp"
#include "study/maps.hpp"
#include "study/progress.hpp"

namespace egress::study::detail {

namespace fs = std::filesystem;

/// Wall time text: microseconds are plenty, and keep timings.csv readable.
std::string wall_text(double seconds);
bool parse_long(const std::string& s, long& v);
bool parse_number(const std::string& s, double& v);
void remove_quietly(const fs::path& p);
/// "dir/" with forward slashes.
std::string dir_text(const fs::path& dir);
nlohmann::ordered_json counts_json(const OutcomeCounts& counts);

/// Takes rows in run_id order: writes summary(.partial).csv and timings(.partial).csv, counts
/// outcomes, fills the go/no-go maps and the analyses (limits, probability, sensitivity).
class RowSink {
 public:
  RowSink(const fs::path& dir, const std::vector<std::string>& header,
          const std::vector<MapSpec>& maps, bool complete,
          std::vector<std::unique_ptr<Analysis>> analyses = {});
  void add(const std::vector<std::string>& fields, const std::string& wall_time);
  void commit();
  const OutcomeCounts& counts() const { return counts_; }
  long rows() const { return rows_; }
  MapSet& maps() { return maps_; }
  std::vector<std::unique_ptr<Analysis>>& analyses() { return analyses_; }

 private:
  io::AtomicFile summary_, timings_;
  std::size_t width_, outcome_ = 0, egress_time_ = 0;
  std::string text_;
  OutcomeCounts counts_{};
  long rows_ = 0;
  MapSet maps_;
  std::vector<std::unique_ptr<Analysis>> analyses_;
};

/// Writes the map files (maps/<stem>.csv, maps/<stem>.median_egress_time_s.csv) and logs the
/// tables; returns the file names relative to dir.
std::vector<std::string> write_maps(const fs::path& dir, MapSet& maps, std::ostream& log);

/// Writes every analysis' file (limits.csv, probability.csv, sensitivity.csv) and logs its
/// summary; returns the file names relative to dir and fills `manifest` with their figures.
std::vector<std::string> write_analyses(const fs::path& dir,
                                        std::vector<std::unique_ptr<Analysis>>& analyses,
                                        nlohmann::ordered_json& manifest, std::ostream& log);

/// The run ids of shard K/N: K-1, K-1+N, K-1+2N, ... below total.
struct Slice {
  long total = 0, first = 0, stride = 1, size = 0;
  Slice(long total_runs, int index, int count)
      : total(total_runs),
        first(index - 1),
        stride(count),
        size(total_runs > first ? (total_runs - first + count - 1) / count : 0) {}
  long id(long i) const { return first + i * stride; }
  /// Position of run_id in the slice, or -1.
  long position(long run_id) const {
    if (run_id < first || run_id >= total || (run_id - first) % stride != 0) return -1;
    return (run_id - first) / stride;
  }
};

}  // namespace egress::study::detail
