// The report of an optimisation (egress-optimize's folder). It leads with the answer: the
// recommended driver in words with its success estimates against the baseline's, what was
// studied (the scenario set: population or sample), the tied set and the variables with no
// effect; then the definition of the objective and the ranking, the best per gear combination,
// the search history, the scenarios one by one, the manifest. Every file and key may be
// missing (a search still running, interrupted, or an older egress-optimize): the report says
// what is missing and shows the rest.
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "common.hpp"
#include "egress/report/report.hpp"

namespace egress::report {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the files' order

namespace {

double number_or_nan(const json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number()
             ? j[key].get<double>()
             : std::numeric_limits<double>::quiet_NaN();
}

double number_or(const json& j, const char* key, double otherwise) {
  const double v = number_or_nan(j, key);
  return std::isfinite(v) ? v : otherwise;
}

bool flag(const json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_boolean() && j[key].get<bool>();
}

/// "3800 rpm", or "3800, 3600 and 3400 rpm in gears 1, 2 and 3" for per-gear points.
std::string rpm_words(const json& v) {
  if (v.is_number()) return fmt(v.get<double>(), 4) + " rpm";
  if (!v.is_array() || v.empty()) return value_text(v);
  std::string values, gears;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string sep = i == 0 ? "" : (i + 1 == v.size() ? " and " : ", ");
    values += sep + (v[i].is_number() ? fmt(v[i].get<double>(), 4) : value_text(v[i]));
    gears += sep + std::to_string(i + 1);
  }
  return values + " rpm in gears " + gears;
}

std::string html_list(const std::vector<std::string>& names) {
  std::string o;
  for (std::size_t i = 0; i < names.size(); ++i)
    o += (i == 0 ? "" : ", ") + std::string("<code>") + escape(names[i]) + "</code>";
  return o;
}

std::vector<std::string> string_list(const json& j) {
  std::vector<std::string> out;
  if (j.is_array())
    for (const json& v : j) out.push_back(v.is_string() ? v.get<std::string>() : v.dump());
  return out;
}

/// The keys of best.json this report reads that the file lacks (an older egress-optimize).
std::vector<std::string> missing_keys(const json& best) {
  std::vector<std::string> out;
  for (const char* k : {"training", "validation", "scenario_set", "tied_count", "simplest",
                        "no_effect", "probed", "validated"})
    if (!best.contains(k)) out.emplace_back(k);
  return out;
}

/// An estimate of a best.json block, or the bare counts of an older file (no interval).
std::string estimate_or_counts(const json& block, const char* key) {
  if (block.is_object() && block.contains(key)) return estimate_text(block[key]);
  if (std::string(key) == "training" && block.is_object() && block.contains("successes"))
    return value_text(block["successes"]) + "/" + value_text(block.value("scenarios", json())) +
           " (no interval: an older best.json)";
  return "not in best.json";
}

std::string recommendation_section(const fs::path& dir, const json& best, const json& manifest,
                                   std::vector<std::string>& notes) {
  std::string o = "<h2 id=\"summary\">Recommendation</h2>\n";
  if (!best.is_object()) {
    return o +
           "<p>No recommendation yet: best.json is missing (the search is running or was "
           "killed before it wrote its results). The sections below show the evaluations "
           "made so far.</p>\n";
  }
  json driver = best.value("driver", json());
  if (fs::exists(dir / "best_driver.json")) {
    driver = read_json(dir / "best_driver.json");
  } else {
    notes.push_back("best_driver.json is missing: the driver is taken from best.json");
  }
  o += "<p id=\"recommended-driver\"><b>Recommended driver:</b> " +
       escape(driver.is_object() ? driver_words(driver) : std::string("not in best.json")) +
       ".</p>\n";
  if (!best.value("complete", true)) {
    o += "<p><b>The search was interrupted:</b> this is the best found so far, not the end of "
         "the search.</p>\n";
  }
  // The estimates, recommendation and baseline side by side.
  const json base = best.value("baseline", json());
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"recommended", estimate_or_counts(best, "training"),
                  estimate_or_counts(best, "validation")});
  if (base.is_object()) {
    rows.push_back(
        {"baseline", estimate_or_counts(base, "training"), estimate_or_counts(base, "validation")});
  }
  o += "<p>Success probability (egressed scenarios / scenarios = estimate [95 % interval]):</p>\n" +
       table_html({"driver", "training scenarios", "validation scenarios"}, rows);
  if (base.is_object() && base.contains("driver"))
    o += "<p><b>Baseline:</b> " + escape(driver_words(base["driver"])) + ".</p>\n";
  if (best.contains("gained_successes")) {
    o += "<p>Gained over the baseline: " + escape(value_text(best["gained_successes"])) +
         " training scenario(s).</p>\n";
  }
  // What was studied.
  if (best.contains("training") && best["training"].is_object()) {
    const bool population = flag(best["training"], "population");
    o += std::string("<p id=\"scenario-set\"><b>Scenario set:</b> ") +
         (population
              ? "the whole population (no uncertain factor): every case was run, so the "
                "estimates are exact, with no sampling interval (lower = upper bound), and the "
                "validation estimate is the training one."
              : "a sample (uncertain factors): the intervals are Wilson 95 % intervals; the "
                "best training candidates were re-run on an independent validation sample "
                "(another seed) and the recommendation chosen there: its training estimate is "
                "biased up by the choice, its validation one only slightly (it is the best of "
                "the few validated candidates below).") +
         "</p>\n";
  }
  if (best.contains("scenario_set"))
    o += "<p class=\"sub\">best.json: " + escape(value_text(best["scenario_set"])) + "</p>\n";
  // The tied set.
  if (best.contains("tied_count")) {
    const double tol = number_or_nan(manifest.value("ranking", json()), "tie_tolerance");
    const std::string tol_text =
        std::isfinite(tol) ? " (within the tie tolerance " + fmt(tol, 4) + ")" : "";
    const long tied = best["tied_count"].is_number() ? best["tied_count"].get<long>() : 0;
    o += "<p id=\"tied\"><b>Ties:</b> " + escape(value_text(best["tied_count"])) +
         " evaluated strategies, the recommendation included, reach its training success "
         "fraction" +
         escape(tol_text) + ".";
    if (tied > 1) {
      o += " The ranking's further criteria (margin, egress time, gear changes) picked the "
           "recommendation among them.";
    }
    if (best.contains("simplest") && best["simplest"].is_object()) {
      o += " The simplest of them (fewest gears in the range, no position rule, fewest gear "
           "changes): " +
           escape(driver_words(best["simplest"])) + ".";
    }
    o += "</p>\n";
  }
  // Variables without an effect.
  if (best.contains("no_effect")) {
    const std::vector<std::string> none = string_list(best["no_effect"]);
    const std::vector<std::string> probed = string_list(best.value("probed", json()));
    o += "<p id=\"no-effect\"><b>No effect:</b> ";
    if (none.empty()) {
      o += "every probed variable changes at least one scenario's outcome.";
    } else {
      o += "moving " + html_list(none) +
           " alone (each other gear value; five evenly spaced values of each range, its ends "
           "included) changes no scenario's outcome around the recommendation: for these "
           "scenarios their values do not matter.";
    }
    if (!probed.empty()) o += " Probed: " + html_list(probed) + ".";
    const std::vector<std::string> not_probed = string_list(best.value("not_probed", json()));
    if (!not_probed.empty()) {
      o += " Not probed (no feasible other value, or the recommendation is the baseline): " +
           html_list(not_probed) + ".";
    }
    o += "</p>\n";
  }
  // Where it came from.
  std::vector<std::pair<std::string, std::string>> kv;
  kv.emplace_back("found by", value_text(best.value("source", json())) + ", evaluation " +
                                  value_text(best.value("eval_id", json())));
  kv.emplace_back("objective J", fmt(number_or_nan(best, "objective"), 4));
  kv.emplace_back("robustness margin [m/s]", fmt(number_or_nan(best, "margin_m_s"), 4));
  kv.emplace_back("mean egress time [s]", fmt(number_or_nan(best, "mean_egress_time_s"), 4));
  kv.emplace_back("mean gear changes", fmt(number_or_nan(best, "mean_gear_changes"), 4));
  if (base.is_object()) {
    kv.emplace_back("baseline objective J", fmt(number_or_nan(base, "objective"), 4));
    kv.emplace_back("baseline margin [m/s]", fmt(number_or_nan(base, "margin_m_s"), 4));
    kv.emplace_back("baseline mean egress time [s]",
                    fmt(number_or_nan(base, "mean_egress_time_s"), 4));
  }
  o += kv_table(kv);
  // The validated candidates (a sample only).
  if (best.contains("validated") && best["validated"].is_array() && !best["validated"].empty()) {
    std::vector<std::vector<std::string>> vr;
    for (const json& c : best["validated"]) {
      if (!c.is_object()) continue;
      vr.push_back({value_text(c.value("eval_id", json())), driver_words(c.value("driver", json())),
                    estimate_text(c.value("training", json())),
                    estimate_text(c.value("validation", json())),
                    fmt(number_or_nan(c, "margin_m_s"), 4)});
    }
    o += "<p>The candidates re-estimated on the validation sample (the recommendation is the "
         "best of them there):</p>\n" +
         table_html({"evaluation", "driver", "training", "validation", "validation margin [m/s]"},
                    vr);
  }
  for (const std::string& w : string_list(manifest.value("warnings", json())))
    o += "<p><b>Warning (manifest):</b> " + escape(w) + "</p>\n";
  const std::vector<std::string> missing = missing_keys(best);
  if (!missing.empty()) {
    std::string m;
    for (const std::string& k : missing) m += (m.empty() ? "" : ", ") + k;
    notes.push_back("best.json lacks " + m +
                    " (an older egress-optimize, or one interrupted early): not shown");
  }
  return o;
}

/// The objective and the ranking, with the numbers of this folder's manifest.
std::string definition_section(const json& manifest, std::vector<std::string>& notes) {
  std::string o = "<h2 id=\"ranking\">Objective and ranking</h2>\n";
  const json rk = manifest.value("ranking", json());
  const double eps = number_or_nan(manifest.value("algorithm", json()), "secondary_weight");
  const double tie = number_or_nan(rk, "tie_tolerance"),
               mtol = number_or_nan(rk, "margin_tolerance_m_s"),
               ttol = number_or_nan(rk, "time_tolerance_s");
  const auto num = [](double v, const std::string& unit) {
    return std::isfinite(v) ? fmt(v, 4) + unit : std::string("(not in the manifest)");
  };
  if (!rk.is_object()) {
    notes.push_back(
        "manifest.json has no ranking settings (missing, or an older egress-optimize): the "
        "tolerances are not shown");
  }
  o += "<p>Strategies are ranked, over the training scenarios, by:</p>\n<ol>\n"
       "<li><b>success probability</b> F = &Sigma; w<sub>i</sub> [scenario i egressed] / "
       "&Sigma; w<sub>i</sub> (the weighted fraction of scenarios that egress), higher first; "
       "fractions closer than the tie tolerance " +
       escape(num(tie, "")) +
       " tie;</li>\n"
       "<li>then the <b>robustness margin</b>, the mean over the scenarios that egress of the "
       "lowest climb speed on the bank, higher first (closer than " +
       escape(num(mtol, " m/s")) +
       ": a tie);</li>\n"
       "<li>then the <b>mean egress time</b> of the successes, shorter first (closer than " +
       escape(num(ttol, " s")) +
       ": a tie);</li>\n"
       "<li>then fewer <b>gear changes</b> per scenario.</li>\n</ol>\n"
       "<p>The optimiser (NLopt) maximises J = F + &epsilon; S with &epsilon; = " +
       escape(num(eps, "")) +
       " and S = &Sigma; w<sub>i</sub> s<sub>i</sub> / &Sigma; w<sub>i</sub>, s<sub>i</sub> = "
       "0.5 + 0.5 (1 &minus; t<sub>i</sub> / T<sub>i</sub>) for a scenario that egresses at "
       "t<sub>i</sub> (T<sub>i</sub> its time limit), 0 for one that does not: &epsilon; is "
       "below one scenario's weight fraction, so one more success always outweighs any change "
       "of S, which only gives the search a slope where F is flat.</p>\n";
  return o;
}

}  // namespace

std::string driver_words(const json& d) {
  if (!d.is_object()) return "";
  std::vector<std::string> parts;
  const int lo = static_cast<int>(number_or(d, "lowest_gear", 1));
  const int hi = static_cast<int>(number_or(d, "highest_gear", lo));
  const int start = static_cast<int>(number_or(d, "start_gear", lo));
  const std::string logic =
      d.contains("logic") && d["logic"].is_string() ? d["logic"].get<std::string>() : "hysteresis";
  if (lo == hi) {
    parts.push_back("gear " + std::to_string(lo) + " only (the shift points never act)");
  } else {
    parts.push_back("gears " + std::to_string(lo) + " to " + std::to_string(hi) + ", starting in " +
                    std::to_string(start));
    if (d.contains("upshift_rpm")) parts.push_back("shift up above " + rpm_words(d["upshift_rpm"]));
    if (d.contains("downshift_rpm")) parts.push_back("down below " + rpm_words(d["downshift_rpm"]));
    if (logic == "hysteresis") {
      const double dwell = number_or(d, "min_time_in_gear_s", 0.0);
      parts.push_back(dwell > 0 ? "at least " + fmt(dwell, 4) + " s in a gear"
                                : "no minimum time in a gear");
    }
  }
  parts.push_back(logic == "report_rule" ? "the report's memoryless gear rule (eq. 23)"
                                         : "hysteresis shift logic");
  if (d.contains("hold_gear_on_bank") && d["hold_gear_on_bank"].is_object()) {
    const json& h = d["hold_gear_on_bank"];
    parts.push_back("no higher than gear " + value_text(h.value("gear", json())) + " from " +
                    fmt(number_or(h, "from_toe_m", 0.0), 4) + " m before the bank's toe on");
  }
  if (d.contains("approach_speed_m_s") && d["approach_speed_m_s"].is_number())
    parts.push_back("approach at " + fmt(d["approach_speed_m_s"].get<double>(), 4) + " m/s");
  if (d.contains("throttle") && d["throttle"].is_number()) {
    const double t = d["throttle"].get<double>();
    parts.push_back(t >= 1.0 ? "full throttle" : "throttle " + fmt(t, 3) + " of full");
  } else {
    parts.push_back("full throttle");
  }
  std::string o;
  for (std::size_t i = 0; i < parts.size(); ++i) o += (i == 0 ? "" : "; ") + parts[i];
  return o;
}

std::string estimate_text(const json& e) {
  if (!e.is_object() || !e.contains("successes") || !e.contains("scenarios"))
    return "not estimated";
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s/%s = %.2f [%.2f, %.2f]", value_text(e["successes"]).c_str(),
                value_text(e["scenarios"]).c_str(), number_or(e, "p", NAN), number_or(e, "lo", NAN),
                number_or(e, "hi", NAN));
  return std::string(buf) + (flag(e, "population") ? " (exact)" : "");
}

std::string optimisation_report(const fs::path& dir, const fs::path& figs,
                                std::vector<std::string>& notes) {
  std::string body;
  json best, manifest = json::object();  // best: null when missing; manifest: {} (no keys)
  if (fs::exists(dir / "best.json")) {
    best = read_json(dir / "best.json");
    if (!best.is_object()) throw std::runtime_error("best.json is not a JSON object");
    if (!best.value("complete", true))
      notes.push_back("the search was interrupted: best.json is the best so far");
  } else {
    notes.push_back("best.json is missing: the search is running or was killed");
  }
  if (fs::exists(dir / "manifest.json")) {
    manifest = read_json(dir / "manifest.json");
    if (!manifest.is_object()) throw std::runtime_error("manifest.json is not a JSON object");
  } else {
    notes.push_back("manifest.json is missing (no settings, combinations or provenance)");
  }
  const bool any = best.is_object() || fs::exists(dir / "manifest.json") ||
                   fs::exists(dir / "evaluations.csv") || fs::exists(dir / "comparison.csv");
  if (!any)
    throw std::runtime_error(
        "no optimisation outputs (best.json, evaluations.csv, comparison.csv)");

  body += recommendation_section(dir, best, manifest, notes);
  body += definition_section(manifest, notes);
  const double base_fraction =
      best.is_object() ? number_or_nan(best.value("baseline", json()), "success_fraction")
                       : std::numeric_limits<double>::quiet_NaN();
  body += opt_combinations_section(dir, manifest, base_fraction, figs, notes);
  if (fs::exists(dir / "evaluations.csv")) {
    body += opt_search_section(dir, figs, notes);
  } else {
    notes.push_back("evaluations.csv is missing (no search history)");
  }
  if (fs::exists(dir / "comparison.csv")) {
    body += opt_scenarios_section(dir, figs, notes);
  } else {
    notes.push_back("comparison.csv is missing (no scenario-by-scenario comparison)");
  }
  if (fs::exists(dir / "manifest.json")) body += provenance_section(manifest);
  std::string sub = dir.generic_string();
  if (best.is_object()) {
    const json base = best.value("baseline", json());
    sub = "Recommended: " + estimate_or_counts(best, "training") +
          " training scenarios egress (baseline " + estimate_or_counts(base, "training") + ")";
  }
  return page("Optimisation report: " + folder_name(dir), sub, notes, body);
}

}  // namespace egress::report
