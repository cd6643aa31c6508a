// Output files of a study and of a merge (see rows.hpp).
#include "rows.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <ostream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "egress/io/errors.hpp"
#include "io/number.hpp"
#include "study/csv.hpp"
#include "study/support.hpp"

namespace egress::study::detail {

using nlohmann::ordered_json;

std::string wall_text(double seconds) { return io::format_double(std::round(seconds * 1e6) / 1e6); }

bool parse_long(const std::string& s, long& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parse_number(const std::string& s, double& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

void remove_quietly(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

std::string dir_text(const fs::path& dir) {
  std::string s = dir.generic_string();
  if (s.empty() || s.back() != '/') s += '/';
  return s;
}

ordered_json counts_json(const OutcomeCounts& counts) {
  ordered_json j = ordered_json::object();
  for (int i = 0; i < kOutcomeCount; ++i) {
    j[outcome_names()[static_cast<std::size_t>(i)]] = counts[static_cast<std::size_t>(i)];
  }
  return j;
}

RowSink::RowSink(const fs::path& dir, const std::vector<std::string>& header,
                 const std::vector<MapSpec>& maps, bool complete,
                 std::vector<std::unique_ptr<Analysis>> analyses)
    : summary_(dir / (complete ? "summary.csv" : "summary.partial.csv")),
      timings_(dir / (complete ? "timings.csv" : "timings.partial.csv")),
      width_(header.size()),
      maps_(maps),
      analyses_(std::move(analyses)) {
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  outcome_ = column("outcome");
  egress_time_ = column("egress_time_s");
  if (outcome_ >= width_ || egress_time_ >= width_) {
    throw std::runtime_error("summary header lacks outcome or egress_time_s");
  }
  text_.clear();
  append_record(text_, header);
  summary_.write(text_);
  timings_.write("run_id,wall_time_s\n");
}

void RowSink::add(const std::vector<std::string>& fields, const std::string& wall_time) {
  if (fields.size() != width_) throw std::runtime_error("row of the wrong width");
  text_.clear();
  append_record(text_, fields);
  summary_.write(text_);
  text_.clear();
  append_record(text_, {fields[0], wall_time});
  timings_.write(text_);
  const std::string& outcome = fields[outcome_];
  const int k = outcome_index(outcome);
  if (k >= 0) ++counts_[static_cast<std::size_t>(k)];
  ++rows_;
  double t = 0.0;
  const bool egressed = outcome == "egressed" && parse_number(fields[egress_time_], t);
  maps_.add(fields, egressed, t);
  for (auto& a : analyses_) a->add(fields);
}

void RowSink::commit() {
  summary_.commit();
  timings_.commit();
}

std::vector<std::string> write_maps(const fs::path& dir, MapSet& maps, std::ostream& log) {
  std::vector<std::string> files;
  if (maps.empty()) return files;
  maps.finish();
  fs::create_directories(dir / "maps");
  for (const GoNoGoMap* m : maps.maps()) {
    const std::string f1 = "maps/" + m->file_stem() + ".csv";
    const std::string f2 = "maps/" + m->file_stem() + ".median_egress_time_s.csv";
    io::write_atomically(dir / f1, m->fraction_csv());
    io::write_atomically(dir / f2, m->median_time_csv());
    // The run count of every cell (not in the manifest's map_files, which lists the maps).
    io::write_atomically(dir / ("maps/" + m->file_stem() + ".runs.csv"), m->runs_csv());
    files.push_back(f1);
    files.push_back(f2);
    log << "\n" << m->text_table();
  }
  log << "\n";
  return files;
}

std::vector<std::string> write_analyses(const fs::path& dir,
                                        std::vector<std::unique_ptr<Analysis>>& analyses,
                                        ordered_json& manifest, std::ostream& log) {
  std::vector<std::string> files;
  for (auto& a : analyses) {
    io::write_atomically(dir / a->file_name(), a->csv());
    files.push_back(a->file_name());
    manifest[a->manifest_key()] = a->manifest_figures();
    log << a->log_text();
  }
  return files;
}

}  // namespace egress::study::detail
