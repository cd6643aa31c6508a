// Limits, egress probability and Sobol' indices from summary rows (see study/analysis.hpp).
#include "study/analysis.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "io/number.hpp"
#include "study/csv.hpp"
#include "study/estimators.hpp"
#include "study/progress.hpp"

namespace egress::study {

using nlohmann::ordered_json;

namespace {

std::size_t column_index(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) throw std::runtime_error("column " + name + " is not in summary.csv");
  return static_cast<std::size_t>(it - header.begin());
}

std::vector<std::size_t> column_indices(const std::vector<std::string>& header,
                                        const ordered_json& names) {
  std::vector<std::size_t> out;
  for (const auto& n : names) out.push_back(column_index(header, n.get<std::string>()));
  return out;
}

bool to_number(const std::string& s, double& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

long run_id_of(const std::vector<std::string>& row) {
  long id = -1;
  const auto r = std::from_chars(row.at(0).data(), row[0].data() + row[0].size(), id);
  if (r.ec != std::errc()) throw std::runtime_error("run id '" + row[0] + "' is not an integer");
  return id;
}

std::string num(double x) { return std::isnan(x) ? std::string() : io::format_double(x); }

// ---------------------------------------------------------------- limit search

/// One evaluated point of a combination's limit search: the limit factor's value (its
/// summary.csv text) and the outcome.
struct LimitPoint {
  std::string value, outcome;
};

/// What a combination's points (ascending in the limit factor) say: every transition of class
/// (index of the point below it) and the critical one, the first in the stated direction.
struct LimitTransitions {
  std::vector<std::size_t> all;
  long critical = -1;  ///< index into the points of the point below the critical bracket
};

LimitTransitions limit_transitions(const std::vector<LimitPoint>& points,
                                   const std::vector<std::string>& success,
                                   bool success_to_failure) {
  LimitTransitions t;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const bool from_success = is_success(success, points[i].outcome);
    if (from_success == is_success(success, points[i + 1].outcome)) continue;
    t.all.push_back(i);
    if (t.critical < 0 && from_success == success_to_failure) t.critical = static_cast<long>(i);
  }
  return t;
}

/// The critical value a sensitivity design analyses (docs/study.md, "Designs"): the midpoint of
/// the critical bracket; without one, censored at a range end: at the first point's value if
/// that point is already on the far side of the transition (a failure, for success_to_failure),
/// else at the last point's value.
struct CriticalValue {
  double value = std::nan("");
  std::string censored;  ///< "", "from" or "to"
};

CriticalValue critical_value(const std::vector<LimitPoint>& points, const LimitTransitions& t,
                             const std::vector<std::string>& success, bool success_to_failure) {
  CriticalValue c;
  if (points.empty()) return c;
  double lo = std::nan(""), hi = std::nan("");
  if (t.critical >= 0) {
    const auto i = static_cast<std::size_t>(t.critical);
    if (to_number(points[i].value, lo) && to_number(points[i + 1].value, hi)) {
      c.value = 0.5 * (lo + hi);
    }
    return c;
  }
  const bool far_side = is_success(success, points.front().outcome) != success_to_failure;
  c.censored = far_side ? "from" : "to";
  double v = std::nan("");
  if (to_number(far_side ? points.front().value : points.back().value, v)) c.value = v;
  return c;
}

class LimitAnalysis final : public Analysis {
 public:
  LimitAnalysis(const ordered_json& spec, const std::vector<std::string>& header)
      : column_(spec.at("column").get<std::string>()),
        limit_(column_index(header, column_)),
        outcome_(column_index(header, "outcome")),
        factors_(column_indices(header, spec.at("factor_columns"))),
        factor_names_(spec.at("factor_columns").get<std::vector<std::string>>()),
        success_(spec.at("success").get<std::vector<std::string>>()),
        success_to_failure_(spec.at("direction").get<std::string>() == "success_to_failure"),
        grid_points_(spec.at("grid_points").get<long>()),
        tolerance_(spec.at("tolerance").get<double>()),
        saltelli_k_(spec.value("saltelli_k", 0L)) {}

  void add(const std::vector<std::string>& row) override {
    const long id = run_id_of(row);
    const long c = id / grid_points_;
    if (combos_.empty() || combos_.back().index != c) {
      Combo k;
      k.index = c;
      for (std::size_t f : factors_) k.levels.push_back(row.at(f));
      combos_.push_back(std::move(k));
    }
    combos_.back().points.push_back({row.at(limit_), row.at(outcome_)});
    ++runs_;
  }

  std::string file_name() const override { return "limits.csv"; }

  std::string csv() const override {
    std::string out;
    // A sensitivity design's critical values: one row per Saltelli point, named first.
    std::vector<std::string> h;
    if (saltelli_k_ > 0) h = {"point", "base_sample", "matrix"};
    h.insert(h.end(), factor_names_.begin(), factor_names_.end());
    for (const char* c : {"critical_lo", "critical_hi", "outcome_lo", "outcome_hi", "runs",
                          "monotone", "status", "transitions"}) {
      h.emplace_back(c);
    }
    // The bracket again under the limit factor's own column name, which carries its unit
    // (critical_slope_deg_lo): the columns above keep their names for existing readers.
    h.push_back("critical_" + column_ + "_lo");
    h.push_back("critical_" + column_ + "_hi");
    if (saltelli_k_ > 0) {
      h.push_back("critical_" + column_);  // what the indices analyse
      h.emplace_back("censored");
    }
    append_record(out, h);
    for (const Combo& k : combos_) {
      std::vector<std::string> f = combo_fields(k);
      const std::size_t lo = factor_names_.size();
      f.push_back(f[lo]);
      f.push_back(f[lo + 1]);
      if (saltelli_k_ > 0) {
        const CriticalValue v =
            critical_value(k.points, limit_transitions(k.points, success_, success_to_failure_),
                           success_, success_to_failure_);
        f.push_back(num(v.value));
        f.push_back(v.censored.empty() ? "no" : v.censored);
        const long j = k.index / (saltelli_k_ + 2), m = k.index % (saltelli_k_ + 2);
        const std::string matrix = m == 0 ? "A"
                                   : m == 1
                                       ? "B"
                                       : "AB_" + factor_names_.at(static_cast<std::size_t>(m - 2));
        f.insert(f.begin(), {std::to_string(k.index), std::to_string(j), matrix});
      }
      append_record(out, f);
    }
    return out;
  }

  std::string log_text() const override {
    long non_monotone = 0, none = 0;
    for (const Combo& k : combos_) {
      const Summary s = summarise(k);
      non_monotone += s.transitions.size() > 1 ? 1 : 0;
      none += s.transitions.empty() ? 1 : 0;
    }
    const std::string what =
        saltelli_k_ > 0 ? " Saltelli points (one limit search each)" : " combinations";
    return "egress-study: limit search over " + column_ + ": " + std::to_string(combos_.size()) +
           what + ", " + std::to_string(runs_) + " runs (a plain scan at the tolerance " +
           io::format_double(tolerance_) + " needs " + std::to_string(plain_runs()) + "); " +
           std::to_string(non_monotone) + " non-monotone, " + std::to_string(none) +
           " without a transition in range\n";
  }
  std::string manifest_key() const override { return "limit_search"; }
  ordered_json manifest_figures() const override {
    ordered_json j;
    j["column"] = column_;
    j["combinations"] = combos_.size();
    j["runs"] = runs_;
    j["plain_scan_runs"] = plain_runs();
    j["runs_saved"] = plain_runs() - runs_;
    j["tolerance"] = tolerance_;
    return j;
  }

 private:
  struct Combo {
    long index = 0;
    std::vector<std::string> levels;
    std::vector<LimitPoint> points;  // ascending in the limit factor (run id order)
  };
  struct Summary {
    std::vector<std::size_t> transitions;  // index of the point below; the one above is + 1
    long critical = -1;
  };

  long plain_runs() const { return static_cast<long>(combos_.size()) * grid_points_; }

  Summary summarise(const Combo& k) const {
    const LimitTransitions t = limit_transitions(k.points, success_, success_to_failure_);
    return Summary{t.all, t.critical};
  }

  std::vector<std::string> combo_fields(const Combo& k) const {
    const Summary s = summarise(k);
    std::vector<std::string> f = k.levels;
    std::string list;
    for (const std::size_t lo : s.transitions) {
      if (!list.empty()) list += "; ";
      list += k.points[lo].value + ".." + k.points[lo + 1].value + " " + k.points[lo].outcome +
              ">" + k.points[lo + 1].outcome;
    }
    const bool has_critical = s.critical >= 0;
    if (has_critical) {
      const auto lo = static_cast<std::size_t>(s.critical);
      f.push_back(k.points[lo].value);
      f.push_back(k.points[lo + 1].value);
      f.push_back(k.points[lo].outcome);
      f.push_back(k.points[lo + 1].outcome);
    } else {
      f.emplace_back();
      f.emplace_back();
      f.push_back(k.points.front().outcome);
      f.push_back(k.points.back().outcome);
    }
    f.push_back(std::to_string(k.points.size()));
    f.emplace_back(s.transitions.size() <= 1 ? "true" : "false");
    f.emplace_back(s.transitions.empty()      ? "no transition in range"
                   : s.transitions.size() > 1 ? "non-monotone"
                   : !has_critical            ? "opposite direction"
                                              : "ok");
    f.push_back(list);
    return f;
  }

  std::string column_;
  std::size_t limit_, outcome_;
  std::vector<std::size_t> factors_;
  std::vector<std::string> factor_names_, success_;
  bool success_to_failure_;
  long grid_points_;
  double tolerance_;
  long saltelli_k_;  ///< > 0: the combinations are a sensitivity design's Saltelli points
  std::vector<Combo> combos_;
  long runs_ = 0;
};

// ---------------------------------------------------------------- egress probability

class ProbabilityAnalysis final : public Analysis {
 public:
  ProbabilityAnalysis(const ordered_json& spec, const std::vector<std::string>& header)
      : replicates_(spec.at("replicates").get<long>()),
        scramblings_(spec.value("scramblings", 1L)),
        sampling_(spec.value("sampling", std::string("sobol"))),
        factors_(column_indices(header, spec.at("factor_columns"))),
        factor_names_(spec.at("factor_columns").get<std::vector<std::string>>()),
        outcome_(column_index(header, "outcome")),
        time_(column_index(header, "egress_time_s")) {}

  void add(const std::vector<std::string>& row) override {
    const long c = run_id_of(row) / replicates_;
    if (combos_.empty() || combos_.back().index != c) {
      Combo k;
      k.index = c;
      for (std::size_t f : factors_) k.levels.push_back(row.at(f));
      combos_.push_back(std::move(k));
    }
    Combo& k = combos_.back();
    ++k.runs;
    const int o = outcome_index(row.at(outcome_));
    if (o >= 0) ++k.counts[static_cast<std::size_t>(o)];
    // The scrambling the sample belongs to (design.hpp sample_coordinate).
    const auto s = static_cast<std::size_t>((run_id_of(row) % replicates_) /
                                            (replicates_ / std::max(1L, scramblings_)));
    if (k.by_scrambling.empty()) k.by_scrambling.assign(static_cast<std::size_t>(scramblings_), {});
    ++k.by_scrambling[s].first;
    double t = 0.0;
    if (row[outcome_] == "egressed") {
      ++k.egressed;
      ++k.by_scrambling[s].second;
      if (to_number(row.at(time_), t)) k.times.push_back(t);
    }
  }

  std::string file_name() const override { return "probability.csv"; }

  std::string csv() const override {
    std::string out;
    std::vector<std::string> h = factor_names_;
    for (const char* c : {"runs", "egressed", "p_egress", "p_lo", "p_hi"}) h.emplace_back(c);
    for (const std::string& o : outcome_names()) h.push_back("n_" + o);
    for (const char* c : {"egress_time_s_q05", "egress_time_s_q50", "egress_time_s_q95"}) {
      h.emplace_back(c);
    }
    for (const char* c : {"interval", "p_se", "scramblings"}) h.emplace_back(c);
    append_record(out, h);
    for (const Combo& k : combos_) {
      const Estimate e = estimate(k);
      std::vector<std::string> f = k.levels;
      f.push_back(std::to_string(k.runs));
      f.push_back(std::to_string(k.egressed));
      f.push_back(num(e.p));
      f.push_back(std::isfinite(e.lo) ? num(e.lo) : std::string());
      f.push_back(std::isfinite(e.hi) ? num(e.hi) : std::string());
      for (long n : k.counts) f.push_back(std::to_string(n));
      std::vector<double> t = k.times;
      std::sort(t.begin(), t.end());
      for (double p : {0.05, 0.5, 0.95}) f.push_back(num(quantile_sorted(t, p)));
      f.push_back(e.method);
      f.push_back(std::isfinite(e.se) ? num(e.se) : std::string());
      f.push_back(std::to_string(e.scramblings));
      append_record(out, f);
    }
    return out;
  }

  std::string log_text() const override {
    std::string s = "egress-study: egress probability of " + std::to_string(combos_.size()) +
                    " combinations, " + std::to_string(replicates_) + " samples each (" + sampling_;
    if (sampling_ != "random") s += ", " + std::to_string(scramblings_) + " scrambling(s)";
    s += "), " + interval_name() + ": probability.csv\n";
    if (sampling_ != "random" && scramblings_ < 2)
      s += "egress-study: warning: one " + sampling_ +
           " set has no interval (its samples are not independent): set \"scramblings\" >= 2 "
           "(e.g. 8) for a replicate interval, or \"sampling\": \"random\" for Wilson's\n";
    return s;
  }
  std::string manifest_key() const override { return "probability"; }
  ordered_json manifest_figures() const override {
    ordered_json j;
    j["combinations"] = combos_.size();
    j["replicates"] = replicates_;
    j["sampling"] = sampling_;
    j["scramblings"] = scramblings_;
    j["interval"] = interval_name();
    return j;
  }

 private:
  struct Combo {
    long index = 0, runs = 0, egressed = 0;
    std::vector<std::string> levels;
    OutcomeCounts counts{};
    std::vector<double> times;
    std::vector<std::pair<long, long>> by_scrambling;  ///< (runs, egressed) per scrambling
  };
  struct Estimate {
    double p = 0.0, lo = 0.0, hi = 0.0, se = 0.0;
    std::string method;
    long scramblings = 0;
  };

  std::string interval_name() const {
    if (sampling_ == "random") return "95 % Wilson intervals";
    if (scramblings_ < 2) return "no interval (one scrambling)";
    return "95 % Student t intervals over the " + std::to_string(scramblings_) + " scramblings";
  }

  // The estimate and interval that fit the sampler (docs/study.md, "Uncertain inputs"):
  // independent draws: the pooled fraction with Wilson's interval; R >= 2 scramblings of a
  // Sobol' or Latin-hypercube set: the mean of the scramblings' fractions with the Student t
  // interval of their spread (R - 1 degrees of freedom); where every scrambling gives the same
  // fraction (no spread: all egress or none, or a response the set resolves exactly) that
  // interval has zero width, and the pooled Wilson interval stands in, as if the runs were
  // independent draws (a scrambled set's estimate varies less than theirs: conservative; the
  // coverage is measured, tests/study/test_coverage.cpp). One scrambling: no interval.
  Estimate estimate(const Combo& k) const {
    Estimate e;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    e.p = static_cast<double>(k.egressed) / static_cast<double>(k.runs);
    e.scramblings = sampling_ == "random" ? 0 : scramblings_;
    if (sampling_ == "random") {
      const Interval w = wilson_interval(k.egressed, k.runs);
      e.lo = w.lower;
      e.hi = w.upper;
      e.se = std::sqrt(e.p * (1.0 - e.p) / static_cast<double>(k.runs));
      e.method = "wilson";
      return e;
    }
    std::vector<double> fractions;
    for (const auto& [runs, egressed] : k.by_scrambling)
      if (runs > 0) fractions.push_back(static_cast<double>(egressed) / static_cast<double>(runs));
    e.scramblings = static_cast<long>(fractions.size());
    if (fractions.size() < 2) {
      e.lo = e.hi = e.se = nan;
      e.method = "none";
      return e;
    }
    const ReplicateEstimate r = replicate_interval(fractions, 0.95);
    e.p = r.mean;
    e.se = r.standard_error;
    if (r.standard_error > 0.0) {
      e.lo = r.lower;
      e.hi = r.upper;
      e.method = "student_t";
    } else {
      const Interval w = wilson_interval(k.egressed, k.runs);
      e.lo = w.lower;
      e.hi = w.upper;
      e.method = "wilson_pooled";
    }
    return e;
  }

  long replicates_;
  long scramblings_;
  std::string sampling_;
  std::vector<std::size_t> factors_;
  std::vector<std::string> factor_names_;
  std::size_t outcome_, time_;
  std::vector<Combo> combos_;
};

// ---------------------------------------------------------------- Sobol' indices

class SensitivityAnalysis final : public Analysis {
 public:
  SensitivityAnalysis(const ordered_json& spec, const std::vector<std::string>& header)
      : factor_names_(spec.at("factor_columns").get<std::vector<std::string>>()),
        k_(static_cast<long>(factor_names_.size())),
        n_(spec.at("n").get<long>()),
        output_(spec.at("output").get<std::string>()),
        time_limit_s_(spec.value("time_limit_s", 0.0)),
        resamples_(spec.at("bootstrap").get<int>()),
        confidence_(spec.at("confidence").get<double>()),
        seed_(spec.at("seed").get<std::uint64_t>()),
        outcome_(column_index(header, "outcome")),
        value_(output_ == "egressed" || output_ == "limit" ? outcome_
                                                           : column_index(header, output_)),
        time_(column_index(header, "egress_time_s")),
        values_(static_cast<std::size_t>(n_ * (k_ + 2)), std::nan("")) {
    if (output_ == "limit") {
      const ordered_json& l = spec.at("limit");
      limit_column_ = l.at("column").get<std::string>();
      limit_index_ = column_index(header, limit_column_);
      grid_points_ = l.at("grid_points").get<long>();
      success_ = l.at("success").get<std::vector<std::string>>();
      success_to_failure_ = l.at("direction").get<std::string>() == "success_to_failure";
      points_.resize(values_.size());
    }
  }

  void add(const std::vector<std::string>& row) override {
    const long id = run_id_of(row);
    if (output_ == "limit") {
      // A critical value: the point's limit search runs, ascending (rows in run id order).
      const long point = id / grid_points_;
      if (id < 0 || point >= n_ * (k_ + 2)) throw std::runtime_error("run id outside the design");
      points_[static_cast<std::size_t>(point)].push_back({row.at(limit_index_), row.at(outcome_)});
      critical_done_ = false;
      return;
    }
    if (id < 0 || id >= n_ * (k_ + 2)) throw std::runtime_error("run id outside the design");
    values_[static_cast<std::size_t>(id)] = output_value(row);
  }

  std::string file_name() const override { return "sensitivity.csv"; }

  std::string csv() const override {
    const SobolResult r = result();
    const Resolution z = resolution(r.indices);
    const SobolResult quarter = result(4), half = result(2);
    std::string out;
    append_record(
        out, {"factor", "S1", "S1_lo", "S1_hi", "ST", "ST_lo", "ST_hi", "S1_excludes_0",
              "ST_excludes_0", "ST_rank", "ST_rank_resolved", "S1_n4", "ST_n4", "S1_n2", "ST_n2"});
    const auto yes = [](bool b) { return std::string(b ? "yes" : "no"); };
    for (std::size_t i = 0; i < r.indices.size(); ++i) {
      const SobolIndex& x = r.indices[i];
      append_record(
          out, {factor_names_[i], num(x.first), num(x.first_lo), num(x.first_hi), num(x.total),
                num(x.total_lo), num(x.total_hi), yes(z.first_excludes_zero[i]),
                yes(z.total_excludes_zero[i]), std::to_string(z.rank[i]), yes(z.rank_resolved[i]),
                num(quarter.indices[i].first), num(quarter.indices[i].total),
                num(half.indices[i].first), num(half.indices[i].total)});
    }
    return out;
  }

  std::string log_text() const override {
    const SobolResult r = result();
    std::string s = "egress-study: Sobol' indices of " + output_name() +
                    " (N = " + std::to_string(r.samples) + " of " + std::to_string(n_) +
                    " base samples):\n";
    char buf[200];
    for (std::size_t i = 0; i < r.indices.size(); ++i) {
      std::snprintf(buf, sizeof buf, "  %-28s S1 %6.3f [%6.3f, %6.3f]  ST %6.3f [%6.3f, %6.3f]\n",
                    factor_names_[i].c_str(), r.indices[i].first, r.indices[i].first_lo,
                    r.indices[i].first_hi, r.indices[i].total, r.indices[i].total_lo,
                    r.indices[i].total_hi);
      s += buf;
    }
    s += resolution_text(r);
    if (output_ == "limit") {
      const CriticalCounts c = critical_counts();
      s += "  critical " + limit_column_ + " of " + std::to_string(c.points) +
           " Saltelli points (limits.csv): " + std::to_string(c.censored_from) +
           " censored at the range's start (" + limit_column_ + " fails already there), " +
           std::to_string(c.censored_to) + " at its end (no transition in range), " +
           std::to_string(c.non_monotone) + " non-monotone (the first transition taken)\n";
    }
    return s;
  }
  std::string manifest_key() const override { return "sensitivity"; }
  ordered_json manifest_figures() const override {
    const SobolResult r = result();
    ordered_json j;
    j["output"] = output_;
    j["n"] = n_;
    j["base_samples_used"] = r.samples;
    j["base_samples_dropped"] = n_ - r.samples;
    j["variance"] = r.variance;
    j["bootstrap"] = resamples_;
    j["confidence"] = confidence_;
    const Resolution z = resolution(r.indices);
    j["top_factor_resolved"] = z.top_resolved;
    j["ranking_resolved"] = z.ranking_resolved;
    if (!r.indices.empty()) {
      std::size_t top = 0;
      for (std::size_t i = 0; i < z.rank.size(); ++i)
        if (z.rank[i] == 1) top = i;
      j["top_factor"] = factor_names_[top];
    }
    if (output_ == "limit") {
      const CriticalCounts c = critical_counts();
      ordered_json x;
      x["column"] = limit_column_;
      x["points"] = c.points;
      x["runs"] = c.runs;
      x["censored_at_from"] = c.censored_from;
      x["censored_at_to"] = c.censored_to;
      x["non_monotone"] = c.non_monotone;
      x["opposite_direction"] = c.opposite;
      j["critical_value"] = x;
    }
    return j;
  }

 private:
  struct CriticalCounts {
    long points = 0, runs = 0, censored_from = 0, censored_to = 0, non_monotone = 0, opposite = 0;
  };

  std::string output_name() const {
    return output_ == "limit" ? "critical " + limit_column_ : output_;
  }

  /// The critical value of every Saltelli point into values_ (once after the last add).
  void compute_critical() const {
    if (output_ != "limit" || critical_done_) return;
    counts_ = CriticalCounts{};
    for (std::size_t p = 0; p < points_.size(); ++p) {
      const std::vector<LimitPoint>& pts = points_[p];
      if (pts.empty()) {
        values_[p] = std::nan("");
        continue;
      }
      const LimitTransitions t = limit_transitions(pts, success_, success_to_failure_);
      const CriticalValue v = critical_value(pts, t, success_, success_to_failure_);
      values_[p] = v.value;
      ++counts_.points;
      counts_.runs += static_cast<long>(pts.size());
      counts_.censored_from += v.censored == "from" ? 1 : 0;
      counts_.censored_to += v.censored == "to" ? 1 : 0;
      counts_.non_monotone += t.all.size() > 1 ? 1 : 0;
      counts_.opposite += t.all.size() == 1 && t.critical < 0 ? 1 : 0;
    }
    critical_done_ = true;
  }

  CriticalCounts critical_counts() const {
    compute_critical();
    return counts_;
  }

  /// The output of a row: egress indicator, egress time censored at the time limit, or a
  /// summary number (NaN if the run has none: its base sample is dropped).
  double output_value(const std::vector<std::string>& row) const {
    const bool egressed = row.at(outcome_) == "egressed";
    if (output_ == "egressed") return egressed ? 1.0 : 0.0;
    double v = std::nan("");
    if (output_ == "egress_time_s") {
      if (!egressed) return time_limit_s_;
      return to_number(row.at(time_), v) ? v : std::nan("");
    }
    return to_number(row.at(value_), v) ? v : std::nan("");
  }

  // What the intervals resolve, in words: which indices' intervals include 0, and whether the
  // ranking of total effects (and its top) is resolved at this N.
  std::string resolution_text(const SobolResult& r) const {
    const Resolution z = resolution(r.indices);
    const std::string at = " at N = " + std::to_string(r.samples);
    std::string zero;
    for (std::size_t i = 0; i < r.indices.size(); ++i)
      if (!z.first_excludes_zero[i]) zero += (zero.empty() ? "" : ", ") + factor_names_[i];
    std::string s;
    if (!zero.empty()) s += "  S1 interval includes 0 (not resolved" + at + "): " + zero + "\n";
    if (z.ranking_resolved) {
      s += "  ranking of total effects resolved" + at + " (no two ST intervals overlap)\n";
    } else {
      s += std::string("  ranking of total effects not resolved") + at + " (overlapping ST " +
           "intervals)" + (z.top_resolved ? "; the top factor is resolved" : "; nor is its top") +
           "\n";
    }
    return s;
  }

  // The indices from the first N / fraction base samples (fraction 1: all), for the convergence
  // columns (point estimates: no bootstrap below the full N).
  SobolResult result(long fraction = 1) const {
    compute_critical();
    std::vector<double> fa, fb;
    std::vector<std::vector<double>> fab(static_cast<std::size_t>(k_));
    const long n_used = fraction <= 1 ? n_ : n_ / fraction;
    for (long j = 0; j < n_used; ++j) {
      const auto at = [&](long m) { return values_[static_cast<std::size_t>(j * (k_ + 2) + m)]; };
      bool ok = true;
      for (long m = 0; m < k_ + 2; ++m) ok = ok && !std::isnan(at(m));
      if (!ok) continue;
      fa.push_back(at(0));
      fb.push_back(at(1));
      for (long i = 0; i < k_; ++i) fab[static_cast<std::size_t>(i)].push_back(at(2 + i));
    }
    if (fa.size() < 2) {
      SobolResult r;
      r.samples = static_cast<long>(fa.size());
      r.indices.assign(static_cast<std::size_t>(k_),
                       SobolIndex{std::nan(""), std::nan(""), std::nan(""), std::nan(""),
                                  std::nan(""), std::nan("")});
      return r;
    }
    return sobol_indices(fa, fb, fab, fraction <= 1 ? resamples_ : 0, confidence_, seed_);
  }

  std::vector<std::string> factor_names_;
  long k_, n_;
  std::string output_;
  double time_limit_s_;
  int resamples_;
  double confidence_;
  std::uint64_t seed_;
  std::size_t outcome_, value_, time_;
  mutable std::vector<double> values_;  ///< per Saltelli run (a critical value: per point)
  // A critical-value output (output_ "limit"): each point's limit search runs.
  std::string limit_column_;
  std::size_t limit_index_ = 0;
  long grid_points_ = 1;
  std::vector<std::string> success_;
  bool success_to_failure_ = true;
  std::vector<std::vector<LimitPoint>> points_;
  mutable bool critical_done_ = false;
  mutable CriticalCounts counts_;
};

}  // namespace

bool is_success(const std::vector<std::string>& success, const std::string& outcome) {
  return std::find(success.begin(), success.end(), outcome) != success.end();
}

std::vector<std::unique_ptr<Analysis>> make_analyses(const ordered_json& spec,
                                                     const std::vector<std::string>& header) {
  std::vector<std::unique_ptr<Analysis>> out;
  if (spec.is_null()) return out;
  try {
    if (spec.at("type").get<std::string>() == "sensitivity" && spec.contains("limit")) {
      // The critical values per Saltelli point (limits.csv) and their indices.
      ordered_json l = spec.at("limit");
      l["type"] = "limit";
      l["factor_columns"] = spec.at("factor_columns");
      l["saltelli_k"] = spec.at("factor_columns").size();
      out.push_back(std::make_unique<LimitAnalysis>(l, header));
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("malformed analysis spec: ") + e.what());
  }
  out.push_back(make_analysis(spec, header));
  return out;
}

std::unique_ptr<Analysis> make_analysis(const ordered_json& spec,
                                        const std::vector<std::string>& header) {
  if (spec.is_null()) return nullptr;
  try {
    const std::string type = spec.at("type").get<std::string>();
    if (type == "limit") return std::make_unique<LimitAnalysis>(spec, header);
    if (type == "probability") return std::make_unique<ProbabilityAnalysis>(spec, header);
    if (type == "sensitivity") return std::make_unique<SensitivityAnalysis>(spec, header);
    throw std::runtime_error("unknown analysis type " + type);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("malformed analysis spec: ") + e.what());
  }
}

}  // namespace egress::study
