// Merging shard output folders (see egress/study/runner.hpp, merge_shards; docs/study.md,
// "Shards and merge"). The rows of every shard are merged in run id order through the same
// row sink as a study, so summary.csv, the maps and the analyses equal the unsharded study's.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <ostream>
#include <set>
#include <stdexcept>

#include "egress/study/runner.hpp"
#include "egress/version.hpp"
#include "io/atomic_file.hpp"
#include "rows.hpp"
#include "study/csv.hpp"
#include "study/support.hpp"

namespace egress::study {

namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;
using namespace detail;

/// Refusal of a merge: exit 2 with this message.
struct Refused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One shard's summary.csv and timings.csv, read in lockstep.
struct ShardStream {
  fs::path dir;
  std::ifstream summary_in, timings_in;
  std::unique_ptr<CsvReader> summary, timings;
  std::vector<std::string> row, timing;
  long id = -1;
  bool has = false;

  void advance() {
    has = summary->next(row);
    if (!has) {
      if (summary->torn())
        throw std::runtime_error(dir.string() + "/summary.csv: torn last record");
      return;
    }
    if (!parse_long(row.at(0), id)) {
      throw std::runtime_error(dir.string() + "/summary.csv: run id '" + row[0] +
                               "' is not an integer");
    }
    if (!timings->next(timing) || timing.size() != 2 || timing[0] != row[0]) {
      throw std::runtime_error(dir.string() + "/timings.csv does not match summary.csv at run " +
                               row[0]);
    }
  }
};

ordered_json read_manifest(const fs::path& dir) {
  const fs::path p = dir / "manifest.json";
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(p.string() + ": cannot open (not a study output folder?)");
  try {
    return ordered_json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(p.string() + ": " + e.what());
  }
}

/// A limit search (a limit design, or a sensitivity design whose output is a critical value):
/// sharded by combination, its run ids sparse.
bool sharded_by_combination(const ordered_json& manifest) {
  if (manifest.value("design_kind", "") == "limit") return true;
  const ordered_json a = manifest.value("analysis", ordered_json());
  return a.is_object() && a.contains("limit");
}

/// Same design, every shard complete; a limit search (sharded by combination) needs every
/// shard K/N exactly once.
void check_manifests(const std::vector<fs::path>& shards, const std::vector<ordered_json>& ms) {
  const ordered_json& first = ms.front();
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const ordered_json& m = ms[i];
    for (const char* k : {"design_hash", "expanded_hash", "design_runs"}) {
      if (m.value(k, ordered_json()) != first.value(k, ordered_json())) {
        throw Refused(shards[i].string() + " comes from another design than " + shards[0].string() +
                      " (" + k + " " + m.value(k, ordered_json()).dump() + " vs " +
                      first.value(k, ordered_json()).dump() + ")");
      }
    }
    if (!m.value("complete", false)) {
      throw Refused(shards[i].string() + " is an incomplete shard: finish it with --resume first");
    }
  }
  if (!sharded_by_combination(first)) return;
  const int count = first.at("shard").at("count").get<int>();
  std::set<int> seen;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const int k = ms[i].at("shard").at("index").get<int>();
    if (ms[i].at("shard").at("count").get<int>() != count || !seen.insert(k).second) {
      throw Refused(shards[i].string() + ": shard " + std::to_string(k) +
                    " appears more than once, or the shards are of different counts");
    }
  }
  for (int k = 1; k <= count; ++k) {
    if (seen.count(k) == 0) {
      throw Refused("shard " + std::to_string(k) + "/" + std::to_string(count) +
                    " of the limit search is missing in the shards given");
    }
  }
}

std::vector<std::unique_ptr<ShardStream>> open_streams(const std::vector<fs::path>& shards,
                                                       std::vector<std::string>& header) {
  std::vector<std::unique_ptr<ShardStream>> streams;
  for (const fs::path& d : shards) {
    auto s = std::make_unique<ShardStream>();
    s->dir = d;
    s->summary_in.open(d / "summary.csv", std::ios::binary);
    s->timings_in.open(d / "timings.csv", std::ios::binary);
    if (!s->summary_in || !s->timings_in) {
      throw Refused(d.string() + " has no summary.csv and timings.csv");
    }
    s->summary = std::make_unique<CsvReader>(s->summary_in);
    s->timings = std::make_unique<CsvReader>(s->timings_in);
    std::vector<std::string> h, th;
    if (!s->summary->next(h) || !s->timings->next(th)) {
      throw Refused(d.string() + ": empty summary.csv or timings.csv");
    }
    if (header.empty()) header = h;
    if (h != header) {
      throw Refused(d.string() + "/summary.csv has other columns than " + shards[0].string() +
                    "/summary.csv");
    }
    s->advance();
    streams.push_back(std::move(s));
  }
  return streams;
}

/// Feeds the rows of every shard to the sink in run id order. Run ids must be 0 .. total - 1
/// each once; a limit search's ids are sparse (only the runs its search made), each at most once.
void merge_rows(std::vector<std::unique_ptr<ShardStream>>& streams, RowSink& sink, long total,
                bool sparse) {
  long expected = 0, last = -1;
  for (;;) {
    ShardStream* best = nullptr;
    for (auto& s : streams) {
      if (s->has && (best == nullptr || s->id < best->id)) best = s.get();
    }
    if (best == nullptr) break;
    if (sparse) {
      if (best->id == last)
        throw Refused("run " + std::to_string(last) +
                      " appears more than once in the shards given");
      last = best->id;
    } else if (best->id != expected) {
      throw Refused("run " + std::to_string(best->id < expected ? best->id : expected) +
                    (best->id < expected ? " appears more than once" : " is missing") +
                    " in the shards given");
    }
    sink.add(best->row, best->timing[1]);
    ++expected;
    best->advance();
  }
  if (!sparse && expected != total) {
    throw Refused("run " + std::to_string(expected) + " is missing in the shards given (" +
                  std::to_string(expected) + " of " + std::to_string(total) + " runs)");
  }
}

ordered_json merge_manifest(const std::vector<fs::path>& shards,
                            const std::vector<ordered_json>& ms, long runs,
                            const OutcomeCounts& counts,
                            const std::vector<std::string>& map_files) {
  const ordered_json& first = ms.front();
  ordered_json m;
  m["tool"] = "egress-study merge";
  m["version"] = kVersion;
  m["git_commit"] = kGitCommit;
  for (const char* k : {"design_name", "design_file", "design_kind", "design_hash", "expanded_hash",
                        "seed", "design_runs", "design"}) {
    if (first.contains(k)) m[k] = first[k];
  }
  m["runs_total"] = runs;
  m["runs_done"] = runs;
  m["complete"] = true;
  m["counts_by_outcome"] = counts_json(counts);
  m["factor_columns"] = first.value("factor_columns", ordered_json::array());
  m["maps"] = first.value("maps", ordered_json::array());
  m["map_files"] = map_files;
  if (first.contains("analysis")) m["analysis"] = first["analysis"];
  m["shards"] = ordered_json::array();
  for (std::size_t i = 0; i < shards.size(); ++i) {
    ordered_json e;
    e["dir"] = shards[i].generic_string();
    for (const char* k : {"shard", "threads", "start_time_utc", "end_time_utc", "wall_time_s",
                          "git_commit", "command_line", "invocations"}) {
      if (ms[i].contains(k)) e[k] = ms[i][k];
    }
    m["shards"].push_back(e);
  }
  return m;
}

}  // namespace

StudyStatus merge_shards(const std::vector<fs::path>& shards, const fs::path& out,
                         std::ostream& log, const std::string& report_program) {
  const Clock::time_point t0 = Clock::now();
  const std::string start_time = utc_now();
  if (shards.empty()) {
    log << "egress-study merge: no shard folders given\n";
    return StudyStatus::refused;
  }
  try {
    std::vector<ordered_json> manifests;
    for (const fs::path& d : shards) manifests.push_back(read_manifest(d));
    check_manifests(shards, manifests);
    const ordered_json& first = manifests.front();
    const long total = first.at("design_runs").get<long>();
    std::vector<std::string> header;
    std::vector<std::unique_ptr<ShardStream>> streams = open_streams(shards, header);
    std::vector<MapSpec> specs;
    for (const auto& mj : first.value("maps", ordered_json::array())) {
      specs.push_back(MapSpec::from_json(mj, header));
    }
    std::vector<std::unique_ptr<Analysis>> analyses =
        make_analyses(first.value("analysis", ordered_json()), header);
    fs::create_directories(out);
    RowSink sink(out, header, specs, true, std::move(analyses));
    merge_rows(streams, sink, total, sharded_by_combination(first));
    sink.commit();
    const std::vector<std::string> map_files = write_maps(out, sink.maps(), log);
    ordered_json m = merge_manifest(shards, manifests, sink.rows(), sink.counts(), map_files);
    ordered_json figures = ordered_json::object();
    const std::vector<std::string> files = write_analyses(out, sink.analyses(), figures, log);
    if (!files.empty()) m["analysis_files"] = files;
    for (const auto& [k, v] : figures.items()) m[k] = v;
    m["start_time_utc"] = start_time;
    m["end_time_utc"] = utc_now();
    m["wall_time_s"] = std::round(seconds_since(t0) * 1e3) / 1e3;
    io::write_atomically(out / "manifest.json", m.dump(2) + "\n");
    log << "egress-study merge: " << shards.size() << " shards, " << sink.rows()
        << " runs: " << format_counts(sink.counts()) << "\n";
    log << "Results: " << dir_text(out) << " (summary.csv, manifest.json"
        << (map_files.empty() ? "" : ", maps/") << ")\n";
    log << report_line(report_program, out) << "\n";
    return StudyStatus::complete;
  } catch (const Refused& e) {
    log << "egress-study merge: " << e.what() << "\n";
    return StudyStatus::refused;
  } catch (const std::exception& e) {
    log << "egress-study merge: " << e.what() << "\n";
    return StudyStatus::refused;
  }
}

}  // namespace egress::study
