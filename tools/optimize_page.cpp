// optimize-page: writes the generated blocks of README.md and docs/optimize.md from the output
// folders of egress-optimize runs of the bundled searches, so that the figures they quote are
// those of a run (scripts/optimize-page.sh runs the searches and calls this; CI checks it).
//
//   optimize-page [--check] [--driver DIR] [--robust DIR] [--scan DIR --scan-file FILE] FILE...
//
// A block is the text between a line "<!-- generated: NAME -->" and the next line
// "<!-- end generated -->". Blocks: driver, driver-short (from --driver), robust,
// robust-short (--robust), scan (--scan). A block whose folder is not given is left as it
// is, except that the scan block records the hash of the file it was made from, and --check
// fails when that file has changed since (--scan-file names it). Exit 0: written, or current
// under --check; 1: not current (--check), the differing blocks named; 2: bad arguments or
// unreadable folders.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "egress/study/design.hpp"
#include "study/csv.hpp"
#include "study/support.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  return json::parse(in);
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// "12/16 = 0.750" and, for a sample, " [0.573, 0.878]".
std::string estimate_text(const json& e) {
  std::string s = std::to_string(e["successes"].get<long>()) + "/" +
                  std::to_string(e["scenarios"].get<long>()) + " = " +
                  fixed(e["p"].get<double>(), 3);
  if (!e["population"].get<bool>())
    s += " [" + fixed(e["lo"].get<double>(), 3) + ", " + fixed(e["hi"].get<double>(), 3) + "]";
  return s;
}

std::string list_text(const json& names) {
  if (names.empty()) return "none";
  std::string s;
  for (const json& n : names) s += (s.empty() ? "`" : ", `") + n.get<std::string>() + "`";
  return s;
}

std::string margin_text(const json& v) {
  return v.is_number() ? fixed(v.get<double>(), 2) + " m/s" : "-";
}

std::string counts_text(const json& m) {
  const json& e = m["evaluations"];
  return std::to_string(e["calls"].get<long>()) +
         " calls: " + std::to_string(e["search_simulated"].get<long>()) +
         " simulated search evaluations (budget " +
         std::to_string(m["algorithm"]["max_evaluations"].get<long>()) + "), " +
         std::to_string(e["cached"].get<long>()) + " answered from the cache (" +
         std::to_string(e["collapsed_ranges"].get<long>()) + " of them gear ranges collapsed), " +
         std::to_string(e["infeasible"].get<long>()) + " infeasible, " +
         std::to_string(e["validation_simulated"].get<long>()) + " validation and " +
         std::to_string(e["probe_simulated"].get<long>()) + " probe evaluations simulated; " +
         std::to_string(m["scenario_runs"].get<long>()) + " scenario runs";
}

/// The best of each gear combination (manifest), as a table.
std::string combinations_table(const json& m) {
  std::ostringstream o;
  o << "| gear combination | evaluations | best successes | best margin |\n|---|---|---|---|\n";
  for (const json& c : m["gear_combinations"]) {
    o << "| " << c["gears"].get<std::string>() << " | " << c["evaluations"].get<long>() << " | ";
    if (c.contains("best_successes")) {
      o << c["best_successes"].get<long>() << "/" << m["scenarios"].get<long>() << " | "
        << margin_text(c["best_margin_m_s"]) << " |\n";
    } else {
      o << "- | - |\n";
    }
  }
  return o.str();
}

std::string driver_block(const fs::path& dir, const std::string& file) {
  const json b = read_json(dir / "best.json");
  const json m = read_json(dir / "manifest.json");
  std::ostringstream o;
  o << "`./build/egress-optimize " << file << "`: " << m["scenarios"].get<long>() << " scenarios, "
    << m["gear_combinations"].size() << " gear combinations.\n\n";
  o << "| driver | egress | margin | mean egress time |\n|---|---|---|---|\n";
  o << "| baseline: " << b["baseline"]["driver"]["name"].get<std::string>() << " | "
    << estimate_text(b["baseline"]["training"]) << " | " << margin_text(b["baseline"]["margin_m_s"])
    << " | " << fixed(b["baseline"]["mean_egress_time_s"].get<double>(), 2) << " s |\n";
  o << "| recommended: " << b["driver"]["name"].get<std::string>() << " | "
    << estimate_text(b["training"]) << " | " << margin_text(b["margin_m_s"]) << " | "
    << fixed(b["mean_egress_time_s"].get<double>(), 2) << " s |\n\n";
  o << "- Scenario set: " << b["scenario_set"].get<std::string>() << ".\n";
  o << "- " << b["tied_count"].get<long>()
    << " evaluated points tie with the recommendation on the egress fraction; the simplest: "
    << b["simplest"]["name"].get<std::string>() << ".\n";
  o << "- No effect around the recommendation (each moved over its range, no outcome changes): "
    << list_text(b["no_effect"]) << ".\n";
  o << "- " << counts_text(m) << ".\n\n";
  o << combinations_table(m);
  return o.str();
}

std::string robust_block(const fs::path& dir, const std::string& file) {
  const json b = read_json(dir / "best.json");
  const json m = read_json(dir / "manifest.json");
  std::ostringstream o;
  o << "`./build/egress-optimize " << file << "`: " << m["scenarios"].get<long>()
    << " training scenarios, " << m["validation_scenarios"].get<long>() << " validation scenarios, "
    << m["gear_combinations"].size() << " gear combinations.\n\n";
  o << "| driver | training | validation | margin (training) |\n|---|---|---|---|\n";
  o << "| baseline: " << b["baseline"]["driver"]["name"].get<std::string>() << " | "
    << estimate_text(b["baseline"]["training"]) << " | "
    << estimate_text(b["baseline"]["validation"]) << " | "
    << margin_text(b["baseline"]["margin_m_s"]) << " |\n";
  o << "| **recommended**: " << b["driver"]["name"].get<std::string>() << " | "
    << estimate_text(b["training"]) << " | " << estimate_text(b["validation"]) << " | "
    << margin_text(b["margin_m_s"]) << " |\n";
  for (const json& c : b["validated"]) {
    if (c["eval_id"] == b["eval_id"]) continue;
    o << "| validated: " << c["driver"]["name"].get<std::string>() << " | "
      << estimate_text(c["training"]) << " | " << estimate_text(c["validation"]) << " | |\n";
  }
  o << "\nThe recommendation is the best of the " << b["validated"].size()
    << " validated candidates on the validation sample, not on the training one.\n\n";
  o << "- " << b["tied_count"].get<long>()
    << " evaluated points tie with the recommendation on the training sample; the simplest: "
    << b["simplest"]["name"].get<std::string>() << ".\n";
  o << "- No effect around the recommendation: " << list_text(b["no_effect"]) << ".\n";
  o << "- " << counts_text(m) << ".\n\n";
  o << combinations_table(m);
  return o.str();
}

std::string short_block(const fs::path& dir, bool validation) {
  const json b = read_json(dir / "best.json");
  std::ostringstream o;
  o << "Recommended: " << b["driver"]["name"].get<std::string>() << ": "
    << estimate_text(validation ? b["validation"] : b["training"]) << " against the baseline's "
    << estimate_text(validation ? b["baseline"]["validation"] : b["baseline"]["training"])
    << (validation ? " on the validation sample" : "") << ". " << b["tied_count"].get<long>()
    << " evaluated strategies tie with it on the training scenarios, the simplest "
    << b["simplest"]["name"].get<std::string>()
    << "; no effect around it: " << list_text(b["no_effect"]) << ".\n";
  return o.str();
}

/// The scan: the feasible grid points, how many reach the best training count, the best.
std::string scan_block(const fs::path& dir, const fs::path& file) {
  const json b = read_json(dir / "best.json");
  std::ifstream in(dir / "evaluations.csv", std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + (dir / "evaluations.csv").string());
  egress::study::CsvReader reader(in);
  std::vector<std::string> f, header;
  std::map<long, long> by_successes;
  long feasible = 0, scanned = 0;
  while (reader.next(f)) {
    if (header.empty()) {
      header = f;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    if (row["phase"] != "scan") continue;
    ++scanned;
    if (row["status"] == "infeasible" || row["status"] == "interrupted") continue;
    ++feasible;
    ++by_successes[std::stol(row["successes"])];
  }
  if (by_successes.empty()) throw std::runtime_error("no scan rows in " + dir.string());
  const auto top = by_successes.rbegin();
  std::ostringstream o;
  o << "Scan of `" << file.generic_string() << "` (file hash "
    << egress::study::fnv1a_hex(egress::study::read_file_bytes(file)) << "): " << scanned
    << " grid points, " << feasible << " feasible. The best training count, " << top->first << "/"
    << b["scenarios"].get<long>() << ", is reached by " << top->second << " of them ("
    << fixed(100.0 * static_cast<double>(top->second) / static_cast<double>(feasible), 2)
    << " %); counts of the feasible points by successes, best first:";
  int shown = 0;
  for (auto it = by_successes.rbegin(); it != by_successes.rend() && shown < 6; ++it, ++shown)
    o << (shown ? ", " : " ") << it->first << ": " << it->second;
  o << ".\n\nThe scan's recommendation: " << b["driver"]["name"].get<std::string>() << ", training "
    << estimate_text(b["training"]) << ", validation " << estimate_text(b["validation"]) << ".\n";
  return o.str();
}

/// The file hash a scan block records, or "".
std::string recorded_hash(const std::string& block) {
  const std::string key = "(file hash ";
  const auto at = block.find(key);
  if (at == std::string::npos) return "";
  const auto end = block.find(')', at);
  return block.substr(at + key.size(), end - at - key.size());
}

/// Replaces block `name` of `text`; returns false if the file has no such block.
bool splice(std::string& text, const std::string& name, const std::string& content) {
  const std::string open = "<!-- generated: " + name + " -->\n";
  const std::string close = "<!-- end generated -->";
  const auto a = text.find(open);
  if (a == std::string::npos) return false;
  const auto from = a + open.size();
  const auto b = text.find(close, from);
  if (b == std::string::npos) throw std::runtime_error("block " + name + " is not closed");
  text.replace(from, b - from, content);
  return true;
}

std::string block_of(const std::string& text, const std::string& name) {
  const std::string open = "<!-- generated: " + name + " -->\n";
  const auto a = text.find(open);
  if (a == std::string::npos) return "";
  const auto from = a + open.size();
  return text.substr(from, text.find("<!-- end generated -->", from) - from);
}

}  // namespace

int main(int argc, char** argv) {
  bool check = false;
  fs::path driver, robust, scan, scan_file = "studies/driver_robust.json";
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> fs::path {
      if (i + 1 >= argc) {
        std::cerr << "optimize-page: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--check") {
      check = true;
    } else if (a == "--driver") {
      driver = value();
    } else if (a == "--robust") {
      robust = value();
    } else if (a == "--scan") {
      scan = value();
    } else if (a == "--scan-file") {
      scan_file = value();
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "optimize-page: unknown option " << a << "\n";
      return 2;
    } else {
      files.emplace_back(a);
    }
  }
  try {
    std::map<std::string, std::string> blocks;
    if (!driver.empty()) {
      blocks["driver"] = driver_block(driver, "studies/driver.json");
      blocks["driver-short"] = short_block(driver, false);
    }
    if (!robust.empty()) {
      blocks["robust"] = robust_block(robust, "studies/driver_robust.json");
      blocks["robust-short"] = short_block(robust, true);
    }
    if (!scan.empty()) blocks["scan"] = scan_block(scan, scan_file);
    const std::string hash = egress::study::fnv1a_hex(egress::study::read_file_bytes(scan_file));
    int stale = 0;
    for (const fs::path& file : files) {
      const std::string before = egress::study::read_file_bytes(file);
      std::string after = before;
      for (const auto& [name, content] : blocks) splice(after, name, content);
      if (scan.empty()) {
        const std::string recorded = recorded_hash(block_of(before, "scan"));
        if (!recorded.empty() && recorded != hash) {
          std::cerr << file.string() << ": the scan block was made from another "
                    << scan_file.string() << " (hash " << recorded << ", now " << hash
                    << "): run bash scripts/optimize-page.sh --scan\n";
          ++stale;
        }
      }
      if (after == before) continue;
      if (check) {
        for (const auto& [name, content] : blocks) {
          if (block_of(before, name) != block_of(after, name)) {
            std::cerr << file.string() << ": block " << name << " is not current; now:\n"
                      << block_of(after, name);
          }
        }
        ++stale;
      } else {
        std::ofstream(file, std::ios::binary) << after;
        std::cout << "wrote " << file.string() << "\n";
      }
    }
    return stale > 0 ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "optimize-page: " << e.what() << "\n";
    return 2;
  }
}
