// Gear combinations, constraints, the objective and the NLopt search (see
// egress/opt/search.hpp). NLopt appears in this file only.
//
// Determinism: an evaluation's scenarios run in parallel but each result is a function of its
// scenario and the driver only, and the objective is summed in scenario order; NLopt calls the
// objective sequentially; stochastic methods are seeded per gear combination. So
// evaluations.csv and best.json are the same bytes whatever the thread count.
#include "egress/opt/search.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlopt.hpp>
#include <optional>
#include <ostream>
#include <stdexcept>

#include "egress/io/number.hpp"
#include "egress/io/readers.hpp"
#include "egress/io/validate.hpp"
#include "egress/sim/simulate.hpp"
#include "egress/study/batch.hpp"
#include "egress/study/csv.hpp"
#include "egress/study/support.hpp"
#include "egress/version.hpp"

namespace egress::opt {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;
using study::seconds_since;

int thread_count(int requested) { return study::batch_threads(requested); }

/// The point with every variable at the end of its range most likely to be feasible: the
/// highest upshift, the lowest downshift (widest hysteresis), the shortest dwell.
std::vector<double> corner_values(const Problem& p) {
  const auto& c = p.variables.continuous;
  return {c[0].hi, c[1].lo, c[2].lo};
}

/// Amount by which a strategy breaks the constraints [rpm], 0 if feasible.
double violation(const Problem& p, const Strategy& s, std::string* rule) {
  const double up = s.values[0], down = s.values[1];
  const Constraints& c = p.constraints;
  double worst = 0.0;
  const auto note = [&](double amount, const std::string& text) {
    if (amount > worst) {
      worst = amount;
      if (rule != nullptr) *rule = text;
    }
  };
  if (!(down < up)) note(down - up + 1.0, "downshift_rpm must be < upshift_rpm");
  if (down + c.min_shift_gap_rpm > up) {
    note(down + c.min_shift_gap_rpm - up,
         "downshift_rpm + min_shift_gap_rpm must be <= upshift_rpm");
  }
  if (c.no_hunting) {
    for (const std::vector<double>& r : p.overall_ratios) {
      for (int g = s.gears.lowest_gear; g < s.gears.highest_gear; ++g) {
        // Upshift g -> g+1 at `up` rpm, clutch locked: the wheels keep their speed.
        const double after =
            up * r[static_cast<std::size_t>(g)] / r[static_cast<std::size_t>(g - 1)];
        const double need = down + c.hunting_margin_rpm;
        if (after < need) {
          note(need - after, "after the upshift " + std::to_string(g) + " -> " +
                                 std::to_string(g + 1) + " at " + io::format_double(up) +
                                 " rpm the engine turns " + io::format_double(after) +
                                 " rpm, below downshift_rpm + hunting_margin_rpm (hunting)");
        }
      }
    }
  }
  return worst;
}

/// One scenario under a driver. It may throw: the batch runner turns the exception into the
/// scenario's error (see evaluate).
ScenarioResult run_scenario(const Scenario& s, const Driver& driver) {
  ScenarioResult r;
  RunInputs in = s.inputs;
  in.driver = driver;
  const RunResult res = simulate(in, SimulateOptions{false, false});
  r.outcome = res.outcome;
  r.egress_time_s = res.egress_time;
  const double span = res.goal_x - in.initial.x;
  const double p = span > 0.0 ? (res.final_x - in.initial.x) / span : 0.0;
  r.progress = std::isfinite(p) ? std::clamp(p, 0.0, 1.0) : 0.0;
  return r;
}

std::string gears_text(const GearCombination& g) {
  return std::to_string(g.lowest_gear) + "-" + std::to_string(g.highest_gear) + " start " +
         std::to_string(g.start_gear);
}

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  if (s < 120) {
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60.0);
  }
  return buf;
}

std::string result_name(nlopt::result r) {
  const char* s = nlopt_result_to_string(static_cast<nlopt_result>(r));
  return s != nullptr ? s : std::to_string(static_cast<int>(r));
}

// ---------------------------------------------------------------------------------------------

/// One row of evaluations.csv.
struct EvalRecord {
  long id = 0;
  std::string phase;   ///< baseline, single, global, local
  std::string status;  ///< simulated, cached, infeasible, interrupted
  GearCombination gears;
  std::vector<double> values;
  double objective = 0.0;  ///< the value NLopt saw (a penalty below 0 when infeasible)
  const Evaluation* eval = nullptr;
  std::string rule;  ///< broken constraint
};

const std::vector<std::string> kEvalHeader = {"eval_id",
                                              "phase",
                                              "status",
                                              "lowest_gear",
                                              "highest_gear",
                                              "start_gear",
                                              "upshift_rpm",
                                              "downshift_rpm",
                                              "min_time_in_gear_s",
                                              "objective",
                                              "success_fraction",
                                              "successes",
                                              "mean_egress_time_s",
                                              "best_objective",
                                              "constraint"};

/// The search state shared by every NLopt objective call.
class Search {
 public:
  Search(const Problem& p, const OptimizeOptions& o, std::ostream& log, std::ofstream& csv)
      : p_(p),
        o_(o),
        log_(log),
        csv_(csv),
        threads_(thread_count(o.threads)),
        live_(isatty(STDERR_FILENO) != 0 && &log == &std::cerr) {}

  /// Evaluates a driver block, counts it, records it. Returns nullptr if interrupted.
  const Evaluation* run(const json& driver) {
    auto e = std::make_unique<Evaluation>(evaluate(p_, driver, threads_));
    time_in_runs_ += e->wall_time_s;
    if (!e->complete) return nullptr;
    scenario_runs_ += static_cast<long>(p_.scenarios.size());
    evals_.push_back(std::move(e));
    return evals_.back().get();
  }

  void baseline() {
    baseline_ = run(p_.baseline);
    EvalRecord rec;
    rec.id = 0;
    rec.phase = "baseline";
    rec.gears = {p_.baseline.value("lowest_gear", 1), p_.baseline.value("highest_gear", 1),
                 p_.baseline.value("start_gear", p_.baseline.value("lowest_gear", 1))};
    rec.values = {p_.baseline.value("upshift_rpm", 0.0), p_.baseline.value("downshift_rpm", 0.0),
                  p_.baseline.value("min_time_in_gear_s", 0.0)};
    rec.status = baseline_ ? "simulated" : "interrupted";
    rec.eval = baseline_;
    if (baseline_) {
      rec.objective = baseline_->objective;
      consider(rec, ordered_json(p_.baseline));
    }
    write(rec);
  }

  /// The NLopt objective for combination `gears` over the searched coordinates `dims`.
  double objective(const GearCombination& gears, const std::vector<int>& dims,
                   const std::vector<double>& x, const char* phase) {
    if (study::stop_requested()) throw nlopt::forced_stop();
    if (combo_calls_ >= combo_cap_) throw nlopt::forced_stop();  // this phase's share is used
    ++combo_calls_;
    ++calls_;
    if (o_.stop_after > 0 && calls_ >= o_.stop_after) study::request_stop();
    // Fixed coordinates keep their value (lo == hi); searched ones come from NLopt.
    Strategy s{gears, {}};
    for (const ContinuousVariable& v : p_.variables.continuous) s.values.push_back(v.lo);
    for (std::size_t k = 0; k < dims.size(); ++k)
      s.values[static_cast<std::size_t>(dims[k])] = x[k];
    EvalRecord rec;
    rec.id = calls_;
    rec.phase = phase;
    rec.gears = gears;
    rec.values = s.values;
    std::string rule;
    const double v = violation(p_, s, &rule);
    if (v > 0.0) {
      // Never simulated; NLopt sees a finite value below every feasible one (J >= 0) that
      // falls with the violation, normalised by the upshift range (or 1000 rpm).
      const auto& up = p_.variables.continuous[0];
      const double scale = up.hi > up.lo ? up.hi - up.lo : 1000.0;
      rec.status = "infeasible";
      rec.rule = rule;
      rec.objective = -1.0 - v / scale;
      ++infeasible_;
      write(rec);
      return rec.objective;
    }
    const std::string key = key_of(s);
    if (const auto it = cache_.find(key); it != cache_.end()) {
      rec.status = "cached";
      rec.eval = it->second;
      rec.objective = it->second->objective;
      ++cached_;
      write(rec);
      return rec.objective;
    }
    const ordered_json block = driver_block(p_, s);
    const Evaluation* e = run(json::parse(block.dump()));
    if (e == nullptr) {
      rec.status = "interrupted";
      write(rec);
      throw nlopt::forced_stop();
    }
    ++simulated_;
    cache_.emplace(key, e);
    rec.status = "simulated";
    rec.eval = e;
    rec.objective = e->objective;
    consider(rec, block);
    if (e->objective > combo_best_) {
      combo_best_ = e->objective;
      combo_best_x_ = x;
    }
    write(rec);
    progress(gears, phase);
    return rec.objective;
  }

  /// Searches one gear combination; returns the NLopt result codes (global, local).
  std::pair<std::string, std::string> search(const GearCombination& gears, long budget) {
    std::vector<int> dims;
    for (int k = 0; k < 3; ++k) {
      if (p_.variables.continuous[static_cast<std::size_t>(k)].searched()) dims.push_back(k);
    }
    combo_best_ = -std::numeric_limits<double>::infinity();
    combo_best_x_.clear();
    combo_calls_ = 0;
    combo_cap_ = budget;
    if (gears.lowest_gear == gears.highest_gear || dims.empty()) {
      // One gear: the shift points never act; no searched value: one point. One evaluation.
      std::vector<double> x;
      for (int k : dims) x.push_back(corner_values(p_)[static_cast<std::size_t>(k)]);
      try {
        objective(gears, dims, x, "single");
      } catch (const nlopt::forced_stop&) {
        return {"FORCED_STOP", "none"};
      }
      return {"single", "none"};
    }
    const unsigned n = static_cast<unsigned>(dims.size());
    std::vector<double> lo, hi, x;
    for (int k : dims) {
      const ContinuousVariable& v = p_.variables.continuous[static_cast<std::size_t>(k)];
      lo.push_back(v.lo);
      hi.push_back(v.hi);
      x.push_back(0.5 * (v.lo + v.hi));
    }
    const long global_budget =
        std::max(1L, std::lround(static_cast<double>(budget) * p_.algorithm.global_fraction));
    const long local_budget = p_.algorithm.local == "none" ? 0 : budget - global_budget;
    const long global_cap = p_.algorithm.local == "none" ? budget : global_budget;
    std::pair<std::string, std::string> codes{"none", "none"};
    Callback cb{this, gears, dims, "global"};
    nlopt::srand(p_.algorithm.seed);
    {
      nlopt::opt g(p_.algorithm.global.c_str(), n);
      g.set_lower_bounds(lo);
      g.set_upper_bounds(hi);
      g.set_max_objective(&Callback::call, &cb);
      g.set_maxeval(static_cast<int>(global_cap));
      combo_cap_ = global_cap;  // DIRECT may ask for more than maxeval: the cap stops it
      if (p_.algorithm.global == "GN_ISRES" || p_.algorithm.global == "GN_ESCH" ||
          p_.algorithm.global == "GN_CRS2_LM") {
        g.set_population(0);
      }
      codes.first = optimise(g, x);
    }
    if (local_budget > 0 && !study::stop_requested()) {
      std::vector<double> start = combo_best_x_.empty() ? x : combo_best_x_;
      if (combo_best_x_.empty()) {
        // No feasible point in the global phase: start from the feasible corner.
        for (std::size_t k = 0; k < dims.size(); ++k) {
          start[k] = corner_values(p_)[static_cast<std::size_t>(dims[k])];
        }
      }
      cb.phase = "local";
      nlopt::opt l(p_.algorithm.local.c_str(), n);
      l.set_lower_bounds(lo);
      l.set_upper_bounds(hi);
      l.set_max_objective(&Callback::call, &cb);
      l.set_maxeval(static_cast<int>(local_budget));
      combo_cap_ = budget;
      l.set_xtol_rel(p_.algorithm.xtol_rel);
      std::vector<double> step;
      for (std::size_t k = 0; k < n; ++k) step.push_back(0.1 * (hi[k] - lo[k]));
      l.set_initial_step(step);
      codes.second = optimise(l, start);
    }
    return codes;
  }

  const Evaluation* best() const { return best_; }
  const ordered_json& best_block() const { return best_block_; }
  long best_id() const { return best_id_; }
  const Evaluation* baseline_eval() const { return baseline_; }
  long calls() const { return calls_; }
  long simulated() const { return simulated_; }
  long cached() const { return cached_; }
  long infeasible() const { return infeasible_; }
  long scenario_runs() const { return scenario_runs_; }
  double time_in_runs() const { return time_in_runs_; }
  int threads() const { return threads_; }
  void set_budget(long b) { budget_ = b; }

 private:
  struct Callback {
    Search* self;
    GearCombination gears;
    std::vector<int> dims;
    const char* phase;
    static double call(const std::vector<double>& x, std::vector<double>& grad, void* data) {
      (void)grad;  // derivative-free methods only
      auto* c = static_cast<Callback*>(data);
      return c->self->objective(c->gears, c->dims, x, c->phase);
    }
  };

  static std::string optimise(nlopt::opt& o, std::vector<double>& x) {
    double f = 0.0;
    try {
      return result_name(o.optimize(x, f));
    } catch (const nlopt::forced_stop&) {
      // Stopped by a signal, or by the cap on this phase's share of the budget.
      return study::stop_requested() ? "FORCED_STOP" : "MAXEVAL_REACHED";
    } catch (const nlopt::roundoff_limited&) {
      return "ROUNDOFF_LIMITED";
    } catch (const std::exception& e) {
      return std::string("FAILURE: ") + e.what();
    }
  }

  static std::string key_of(const Strategy& s) {
    std::string k = gears_text(s.gears);
    for (double v : s.values) {
      std::uint64_t bits = 0;
      std::memcpy(&bits, &v, sizeof bits);
      k += ":" + std::to_string(bits);
    }
    return k;
  }

  /// Best so far: the highest objective; ties keep the earliest evaluation.
  void consider(const EvalRecord& rec, const ordered_json& block) {
    if (best_ == nullptr || rec.eval->objective > best_->objective) {
      best_ = rec.eval;
      best_block_ = block;
      best_id_ = rec.id;
    }
  }

  void write(const EvalRecord& rec) {
    std::vector<std::string> f;
    f.push_back(std::to_string(rec.id));
    f.push_back(rec.phase);
    f.push_back(rec.status);
    f.push_back(std::to_string(rec.gears.lowest_gear));
    f.push_back(std::to_string(rec.gears.highest_gear));
    f.push_back(std::to_string(rec.gears.start_gear));
    for (double v : rec.values) f.push_back(io::format_double(v));
    const bool has = rec.status != "interrupted";
    f.push_back(has ? io::format_double(rec.objective) : "");
    if (rec.eval != nullptr) {
      f.push_back(io::format_double(rec.eval->success_fraction));
      f.push_back(std::to_string(rec.eval->successes));
      f.push_back(std::isfinite(rec.eval->mean_egress_time_s)
                      ? io::format_double(rec.eval->mean_egress_time_s)
                      : "");
    } else {
      f.insert(f.end(), {"", "", ""});
    }
    f.push_back(best_ != nullptr ? io::format_double(best_->objective) : "");
    f.push_back(rec.rule);
    csv_ << study::csv_line(f);
    csv_.flush();
  }

  void progress(const GearCombination& gears, const char* phase) {
    if (o_.quiet) return;
    const double elapsed = seconds_since(start_);
    if (!live_ && seconds_since(last_print_) < 5.0) return;
    last_print_ = Clock::now();
    const double rate = static_cast<double>(calls_) / std::max(elapsed, 1e-9);
    const double eta = static_cast<double>(budget_ - calls_) / std::max(rate, 1e-9);
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "eval %ld/%ld  gears %s, %s  best J %.5f (%ld/%zu egress)  %.2f eval/s  ETA %s",
                  calls_, budget_, gears_text(gears).c_str(), phase, best_ ? best_->objective : 0.0,
                  best_ ? best_->successes : 0L, p_.scenarios.size(), rate,
                  duration_text(eta).c_str());
    if (live_) {
      log_ << "\r" << buf << "\033[K" << std::flush;
    } else {
      log_ << buf << "\n" << std::flush;
    }
  }

  const Problem& p_;
  const OptimizeOptions& o_;
  std::ostream& log_;
  std::ofstream& csv_;
  int threads_;
  bool live_;
  std::vector<std::unique_ptr<Evaluation>> evals_;
  std::map<std::string, const Evaluation*> cache_;
  const Evaluation* baseline_ = nullptr;
  const Evaluation* best_ = nullptr;
  ordered_json best_block_;
  long best_id_ = -1;
  long calls_ = 0, simulated_ = 0, cached_ = 0, infeasible_ = 0, scenario_runs_ = 0, budget_ = 0;
  double time_in_runs_ = 0.0;
  double combo_best_ = 0.0;
  long combo_calls_ = 0, combo_cap_ = 0;  ///< calls in this gear combination, and the limit
  std::vector<double> combo_best_x_;
  Clock::time_point start_ = Clock::now(), last_print_ = Clock::now() - std::chrono::hours(1);
};

ordered_json evaluation_json(const Evaluation& e, std::size_t n) {
  ordered_json j;
  j["objective"] = e.objective;
  j["success_fraction"] = e.success_fraction;
  j["successes"] = e.successes;
  j["scenarios"] = n;
  j["secondary"] = e.secondary;
  j["mean_egress_time_s"] =
      std::isfinite(e.mean_egress_time_s) ? ordered_json(e.mean_egress_time_s) : ordered_json();
  return j;
}

std::string comparison_csv(const Problem& p, const Evaluation* base, const Evaluation* best) {
  std::vector<std::string> header = {"scenario_id"};
  for (const study::Factor& f : p.scenario_design.factors) header.push_back(f.column);
  for (const char* c : {"weight", "baseline_outcome", "baseline_egress_time_s", "baseline_progress",
                        "best_outcome", "best_egress_time_s", "best_progress", "change"}) {
    header.emplace_back(c);
  }
  std::string text = study::csv_line(header);
  const auto cells = [](const Evaluation* e, std::size_t i, std::vector<std::string>& f) {
    if (e == nullptr) {
      f.insert(f.end(), {"", "", ""});
      return;
    }
    const ScenarioResult& r = e->scenarios[i];
    f.push_back(r.error.empty() ? to_string(r.outcome) : "error: " + r.error);
    f.push_back(r.outcome == Outcome::egressed ? io::format_double(r.egress_time_s) : "");
    f.push_back(io::format_double(r.progress));
  };
  for (std::size_t i = 0; i < p.scenarios.size(); ++i) {
    const Scenario& s = p.scenarios[i];
    std::vector<std::string> f = {std::to_string(s.id)};
    for (const json& v : s.levels) f.push_back(study::value_text(v));
    f.push_back(io::format_double(s.weight));
    cells(base, i, f);
    cells(best, i, f);
    std::string change;
    if (base != nullptr && best != nullptr) {
      const bool a = base->scenarios[i].outcome == Outcome::egressed;
      const bool b = best->scenarios[i].outcome == Outcome::egressed;
      change = a == b ? (a ? "both egress" : "both fail") : (b ? "gained" : "lost");
    }
    f.push_back(change);
    text += study::csv_line(f);
  }
  return text;
}

}  // namespace

long minimum_budget(const Problem& p) {
  bool any_searched = false;
  for (const ContinuousVariable& v : p.variables.continuous)
    any_searched = any_searched || v.searched();
  long n = 0;
  for (const GearCombination& g : gear_combinations(p))
    n += (g.lowest_gear == g.highest_gear || !any_searched) ? 1 : 2;
  return n;
}

std::vector<GearCombination> gear_combinations(const Problem& p) {
  std::vector<GearCombination> out;
  const Variables& v = p.variables;
  if (v.continuous.size() != 3) return out;
  for (int lo = v.lowest_gear.lo; lo <= v.lowest_gear.hi; ++lo) {
    for (int hi = std::max(lo, v.highest_gear.lo); hi <= v.highest_gear.hi; ++hi) {
      const int s0 = v.start_is_lowest ? lo : std::max(lo, v.start_gear.lo);
      const int s1 = v.start_is_lowest ? lo : std::min(hi, v.start_gear.hi);
      for (int st = s0; st <= s1; ++st) {
        const GearCombination g{lo, hi, st};
        if (violation(p, Strategy{g, corner_values(p)}, nullptr) == 0.0) out.push_back(g);
      }
    }
  }
  return out;
}

std::string infeasibility(const Problem& problem, const Strategy& s) {
  std::string rule;
  return violation(problem, s, &rule) > 0.0 ? rule : std::string();
}

ordered_json driver_block(const Problem& p, const Strategy& s) {
  const GearCombination& g = s.gears;
  char name[200];
  std::snprintf(name, sizeof name,
                "Optimised (%s): gears %d-%d from %d, up %.0f rpm, down %.0f rpm, dwell %.2f s",
                p.driver_template.value("logic", "hysteresis").c_str(), g.lowest_gear,
                g.highest_gear, g.start_gear, s.values[0], s.values[1], s.values[2]);
  ordered_json d;
  d["name"] = name;
  d["description"] = "Found by egress-optimize over the scenarios of " +
                     p.file.lexically_normal().generic_string() + " (" + p.name + ").";
  d["logic"] = p.driver_template.value("logic", "hysteresis");
  d["lowest_gear"] = g.lowest_gear;
  d["highest_gear"] = g.highest_gear;
  d["start_gear"] = g.start_gear;
  d["upshift_rpm"] = s.values[0];
  d["downshift_rpm"] = s.values[1];
  d["min_time_in_gear_s"] = s.values[2];
  return d;
}

double secondary_score(const ScenarioResult& r, double time_limit_s) {
  if (r.outcome == Outcome::egressed && r.error.empty()) {
    const double t =
        time_limit_s > 0.0 ? std::clamp(r.egress_time_s / time_limit_s, 0.0, 1.0) : 1.0;
    return 0.5 + 0.5 * (1.0 - t);
  }
  return 0.5 * std::clamp(r.progress, 0.0, 1.0);
}

Evaluation evaluate(const Problem& p, const json& driver, int threads) {
  Evaluation e;
  const std::size_t n = p.scenarios.size();
  e.scenarios.resize(n);
  std::vector<char> done(n, 0);
  const Clock::time_point t0 = Clock::now();
  const long count = static_cast<long>(n);
  // One driver for every scenario: load_problem checked that its gears exist on every vehicle
  // (the fewest gears is the tightest limit).
  std::size_t gears = std::numeric_limits<std::size_t>::max();
  for (const std::vector<double>& r : p.overall_ratios) gears = std::min(gears, r.size());
  io::Problems problems;
  const Driver d = io::read_driver(driver, "/driver", problems, gears);
  if (!problems.empty()) {  // never for a feasible strategy; a failure of every scenario
    for (ScenarioResult& r : e.scenarios) {
      r.error =
          "driver: " + problems.items().front().pointer + ": " + problems.items().front().rule;
    }
    std::fill(done.begin(), done.end(), 1);
  } else {
    study::run_batch<ScenarioResult>(
        count, study::BatchOptions{thread_count(threads), 1, nullptr},
        [&](long i) { return run_scenario(p.scenarios[static_cast<std::size_t>(i)], d); },
        [&](long i, ScenarioResult* r, const std::string* error) {
          const auto k = static_cast<std::size_t>(i);
          if (r != nullptr) {
            e.scenarios[k] = std::move(*r);
          } else {
            e.scenarios[k] = ScenarioResult{};
            e.scenarios[k].error = *error;
          }
          done[k] = 1;
        });
  }
  e.wall_time_s = seconds_since(t0);
  double wsum = 0.0, f = 0.0, s = 0.0, tsum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!done[i]) e.complete = false;
    const double w = p.scenarios[i].weight;
    const ScenarioResult& r = e.scenarios[i];
    const bool ok = r.outcome == Outcome::egressed && r.error.empty();
    wsum += w;
    if (ok) {
      f += w;
      ++e.successes;
      tsum += r.egress_time_s;
    }
    s += w * secondary_score(r, p.scenarios[i].inputs.numerics.time_limit);
  }
  e.success_fraction = wsum > 0.0 ? f / wsum : 0.0;
  e.secondary = wsum > 0.0 ? s / wsum : 0.0;
  e.objective = e.success_fraction + p.objective.secondary_weight * e.secondary;
  e.mean_egress_time_s = e.successes > 0 ? tsum / static_cast<double>(e.successes)
                                         : std::numeric_limits<double>::quiet_NaN();
  return e;
}

int optimize(const Problem& p, const OptimizeOptions& options, std::ostream& log) {
  const Clock::time_point t0 = Clock::now();
  const std::string start_time = study::utc_now();
  const fs::path dir = options.out.empty() ? fs::path("results") / p.name : options.out;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    log << "egress-optimize: cannot create " << dir.string() << ": " << ec.message() << "\n";
    return kExitInternal;
  }
  const std::vector<GearCombination> combos = gear_combinations(p);
  std::vector<char> single(combos.size(), 0);
  long n_single = 0;
  bool any_searched = false;
  for (const ContinuousVariable& v : p.variables.continuous)
    any_searched = any_searched || v.searched();
  for (std::size_t i = 0; i < combos.size(); ++i) {
    single[i] = combos[i].lowest_gear == combos[i].highest_gear || !any_searched;
    n_single += single[i];
  }
  const long n_search = static_cast<long>(combos.size()) - n_single;
  const long budget =
      options.max_evaluations > 0 ? options.max_evaluations : p.algorithm.max_evaluations;
  if (budget < minimum_budget(p)) {  // the file's own value is checked by load_problem
    log << "egress-optimize: --max-evaluations " << budget << ": must be >= " << minimum_budget(p)
        << " (1 per one-gear combination, 2 per searched one; " << combos.size()
        << " gear combinations)\n";
    return kExitInvalid;
  }
  const int threads = thread_count(options.threads);
  log << "egress-optimize: '" << p.name << "' (" << p.file.generic_string()
      << "): " << p.scenarios.size() << " scenarios, " << combos.size() << " gear combinations ("
      << n_search << " searched), budget " << budget << " evaluations, " << p.algorithm.global
      << " + " << p.algorithm.local << ", " << threads << " threads; outputs in "
      << dir.generic_string() << "/\n";

  study::StopSignalGuard signals;
  // Outputs of an earlier search in the same folder must not sit next to this one's.
  for (const char* f : {"best.json", "best_driver.json", "comparison.csv", "manifest.json"}) {
    fs::remove(dir / f, ec);
  }
  std::ofstream csv(dir / "evaluations.csv", std::ios::binary | std::ios::trunc);
  if (!csv) {
    log << "egress-optimize: cannot write " << (dir / "evaluations.csv").string() << "\n";
    return kExitInternal;
  }
  csv << study::csv_line(kEvalHeader);
  Search search(p, options, log, csv);
  search.set_budget(budget);
  search.baseline();
  ordered_json results = ordered_json::array();
  if (search.baseline_eval() != nullptr) {
    const Evaluation& b = *search.baseline_eval();
    log << "baseline (" << p.baseline_label << "): J " << io::format_double(b.objective) << ", "
        << b.successes << "/" << p.scenarios.size() << " egress\n";
    long remaining = budget - n_single;
    long searched_left = n_search;
    for (std::size_t i = 0; i < combos.size() && !study::stop_requested(); ++i) {
      long share = 1;
      if (!single[i]) {
        share = remaining / searched_left;
        remaining -= share;
        --searched_left;
      }
      const auto codes = search.search(combos[i], share);
      results.push_back({{"gears", gears_text(combos[i])},
                         {"evaluations", share},
                         {"global", codes.first},
                         {"local", codes.second}});
    }
  }
  csv.close();
  if (!csv) {
    log << "egress-optimize: cannot write " << (dir / "evaluations.csv").generic_string() << "\n";
    return kExitInternal;
  }
  const bool complete = !study::stop_requested();
  const double wall = seconds_since(t0);
  if (!options.quiet && isatty(STDERR_FILENO) != 0 && &log == &std::cerr) log << "\n";

  // Outputs: the best so far (the baseline if nothing beat it).
  int code = complete ? kExitOk : kExitInterrupted;
  try {
    const Evaluation* best = search.best();
    const Evaluation* base = search.baseline_eval();
    if (best != nullptr) {
      ordered_json b;
      b["driver"] = search.best_block();
      b["source"] = search.best_id() == 0 ? "baseline (no strategy searched beat it)" : "search";
      b["eval_id"] = search.best_id();
      const ordered_json summary = evaluation_json(*best, p.scenarios.size());
      for (const auto& [k, v] : summary.items()) b[k] = v;
      b["baseline"] = evaluation_json(*base, p.scenarios.size());
      b["baseline"]["driver"] = ordered_json(p.baseline);
      b["gained_successes"] = best->successes - base->successes;
      b["complete"] = complete;
      study::write_atomically(dir / "best.json", b.dump(2) + "\n");
      study::write_atomically(dir / "best_driver.json", search.best_block().dump(2) + "\n");
    }
    study::write_atomically(dir / "comparison.csv", comparison_csv(p, base, best));
    ordered_json m;
    m["tool"] = "egress-optimize";
    m["version"] = kVersion;
    m["git_commit"] = kGitCommit;
    m["driver_file"] = p.file.lexically_normal().generic_string();
    m["driver_file_hash"] = p.file_hash;
    m["scenario_design_hash"] = p.scenario_design.design_hash;
    m["scenario_expanded_hash"] = study::expanded_hash(p.scenario_design);
    m["scenarios"] = p.scenarios.size();
    m["baseline"] = p.baseline_label;
    m["algorithm"] = {{"global", p.algorithm.global},
                      {"local", p.algorithm.local},
                      {"max_evaluations", budget},
                      {"global_fraction", p.algorithm.global_fraction},
                      {"xtol_rel", p.algorithm.xtol_rel},
                      {"seed", p.algorithm.seed},
                      {"secondary_weight", p.objective.secondary_weight}};
    m["nlopt_version"] = std::to_string(nlopt::version_major()) + "." +
                         std::to_string(nlopt::version_minor()) + "." +
                         std::to_string(nlopt::version_bugfix());
    m["gear_combinations"] = results;
    m["evaluations"] = {{"calls", search.calls()},
                        {"simulated", search.simulated()},
                        {"cached", search.cached()},
                        {"infeasible", search.infeasible()},
                        {"baseline", 1}};
    m["scenario_runs"] = search.scenario_runs();
    m["threads"] = search.threads();
    m["start_time_utc"] = start_time;
    m["end_time_utc"] = study::utc_now();
    m["complete"] = complete;
    m["wall_time_s"] = wall;
    m["time_in_runs_s"] = search.time_in_runs();
    m["optimiser_overhead_fraction"] = wall > 0 ? (wall - search.time_in_runs()) / wall : 0.0;
    m["evaluations_per_s"] = wall > 0 ? static_cast<double>(search.simulated() + 1) / wall : 0.0;
    m["scenario_runs_per_s"] = wall > 0 ? static_cast<double>(search.scenario_runs()) / wall : 0.0;
    if (best != nullptr) m["best"] = evaluation_json(*best, p.scenarios.size());
    if (base != nullptr) m["baseline_result"] = evaluation_json(*base, p.scenarios.size());
    study::write_atomically(dir / "manifest.json", m.dump(2) + "\n");

    if (best != nullptr && base != nullptr) {
      log << "best: " << search.best_block().value("name", "") << "\n  J "
          << io::format_double(best->objective) << ", " << best->successes << "/"
          << p.scenarios.size() << " egress (baseline " << base->successes << "/"
          << p.scenarios.size() << ", J " << io::format_double(base->objective) << ")\n";
    }
    char perf[200];
    std::snprintf(
        perf, sizeof perf,
        "%ld calls (%ld simulated, %ld cached, %ld infeasible), %ld runs in %.1f s: %.2f eval/s, "
        "%.1f runs/s, optimiser overhead %.2f %%\n",
        search.calls(), search.simulated(), search.cached(), search.infeasible(),
        search.scenario_runs(), wall,
        static_cast<double>(search.simulated() + 1) / std::max(wall, 1e-9),
        static_cast<double>(search.scenario_runs()) / std::max(wall, 1e-9),
        100.0 * (wall - search.time_in_runs()) / std::max(wall, 1e-9));
    log << perf;
  } catch (const std::exception& e) {
    log << "egress-optimize: cannot write the outputs: " << e.what() << "\n";
    return kExitInternal;
  }
  if (!complete) log << "egress-optimize: interrupted; best so far written\n";
  log << "Results: " << dir.generic_string() << "/ (best.json, best_driver.json, evaluations.csv, "
      << "comparison.csv, manifest.json)\n";
  log << "Report: egress-report " << dir.generic_string() << "/\n";
  return code;
}

}  // namespace egress::opt
