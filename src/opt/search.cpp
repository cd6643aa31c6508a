// The NLopt search of egress-optimize (see egress/opt/search.hpp): every gear combination in
// turn, a global method then a local polish over its continuous shift points, each objective
// call an evaluation (evaluate.cpp) recorded in evaluations.csv (outputs.cpp). NLopt appears in
// this file and, for its version in the manifest, in outputs.cpp only.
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
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlopt.hpp>
#include <ostream>

#include "egress/io/errors.hpp"
#include "egress/study/batch.hpp"
#include "io/number.hpp"
#include "outputs.hpp"
#include "space.hpp"
#include "study/support.hpp"

namespace egress::opt {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;
using detail::corner_values;
using detail::EvalRecord;
using detail::EvaluationsCsv;
using detail::gears_text;
using detail::SearchSummary;
using detail::violation;
using study::seconds_since;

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

/// The search state shared by every NLopt objective call.
class Search {
 public:
  Search(const Problem& p, const OptimizeOptions& o, std::ostream& log, EvaluationsCsv& csv)
      : p_(p),
        o_(o),
        log_(log),
        csv_(csv),
        threads_(study::batch_threads(o.threads)),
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
    // A baseline's per-gear shift points (arrays) are no point of the search space: NaN.
    const auto scalar = [&](const char* key) {
      const auto it = p_.baseline.find(key);
      if (it == p_.baseline.end()) return 0.0;
      return it->is_number() ? it->get<double>() : std::numeric_limits<double>::quiet_NaN();
    };
    rec.values = {scalar("upshift_rpm"), scalar("downshift_rpm"), scalar("min_time_in_gear_s")};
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

  /// The counts and results so far, for the outputs.
  SearchSummary summary() const {
    SearchSummary s;
    s.baseline = baseline_;
    s.best = best_;
    s.best_block = best_block_;
    s.best_id = best_id_;
    s.calls = calls_;
    s.simulated = simulated_;
    s.cached = cached_;
    s.infeasible = infeasible_;
    s.scenario_runs = scenario_runs_;
    s.time_in_runs_s = time_in_runs_;
    s.threads = threads_;
    s.budget = budget_;
    return s;
  }
  const Evaluation* baseline_eval() const { return baseline_; }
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
      // Appended in two steps: `":" + std::to_string(...)` inlined here trips GCC 12's
      // -Wrestrict false positive (an error with EGRESS_WERROR).
      k += ':';
      k += std::to_string(bits);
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

  void write(const EvalRecord& rec) { csv_.write(rec, best_); }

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
  EvaluationsCsv& csv_;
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

/// The gear combinations and how the budget is shared: one evaluation per single one (one gear,
/// or nothing searched), the rest in equal shares over the searched ones.
struct Plan {
  std::vector<GearCombination> combos;
  std::vector<char> single;
  long n_single = 0, n_search = 0, budget = 0;
};

Plan make_plan(const Problem& p, const OptimizeOptions& options) {
  Plan plan;
  plan.combos = gear_combinations(p);
  const bool any_searched = detail::any_searched(p);
  plan.single.assign(plan.combos.size(), 0);
  for (std::size_t i = 0; i < plan.combos.size(); ++i) {
    plan.single[i] = plan.combos[i].lowest_gear == plan.combos[i].highest_gear || !any_searched;
    plan.n_single += plan.single[i];
  }
  plan.n_search = static_cast<long>(plan.combos.size()) - plan.n_single;
  plan.budget = options.max_evaluations > 0 ? options.max_evaluations : p.algorithm.max_evaluations;
  if (plan.budget < minimum_budget(p)) {  // the file's own value is checked by load_problem
    throw io::InputError({{"--max-evaluations", "", std::to_string(plan.budget),
                           "must be >= " + std::to_string(minimum_budget(p)) +
                               " (1 per one-gear combination, 2 per searched one; " +
                               std::to_string(plan.combos.size()) + " gear combinations)"}});
  }
  return plan;
}

/// The baseline, then every gear combination with its share of the budget (until a stop
/// request); the NLopt results per combination for the manifest.
ordered_json run_search(const Problem& p, const Plan& plan, Search& search, std::ostream& log) {
  ordered_json results = ordered_json::array();
  search.baseline();
  if (search.baseline_eval() == nullptr) return results;
  const Evaluation& b = *search.baseline_eval();
  log << "baseline (" << p.baseline_label << "): J " << io::format_double(b.objective) << ", "
      << b.successes << "/" << p.scenarios.size() << " egress\n";
  long remaining = plan.budget - plan.n_single;
  long searched_left = plan.n_search;
  for (std::size_t i = 0; i < plan.combos.size() && !study::stop_requested(); ++i) {
    long share = 1;
    if (!plan.single[i]) {
      share = remaining / searched_left;
      remaining -= share;
      --searched_left;
    }
    const auto codes = search.search(plan.combos[i], share);
    results.push_back({{"gears", gears_text(plan.combos[i])},
                       {"evaluations", share},
                       {"global", codes.first},
                       {"local", codes.second}});
  }
  return results;
}

}  // namespace

OptimizeStatus optimize(const Problem& p, const OptimizeOptions& options, std::ostream& log) {
  const Clock::time_point t0 = Clock::now();
  const std::string start_time = study::utc_now();
  const fs::path dir = options.out.empty() ? fs::path("results") / p.name : options.out;
  const Plan plan = make_plan(p, options);
  detail::prepare_folder(dir);
  log << "egress-optimize: '" << p.name << "' (" << p.file.generic_string()
      << "): " << p.scenarios.size() << " scenarios, " << plan.combos.size()
      << " gear combinations (" << plan.n_search << " searched), budget " << plan.budget
      << " evaluations, " << p.algorithm.global << " + " << p.algorithm.local << ", "
      << study::batch_threads(options.threads) << " threads; outputs in " << dir.generic_string()
      << "/\n";

  study::StopSignalGuard signals;
  EvaluationsCsv csv(dir / "evaluations.csv");
  Search search(p, options, log, csv);
  search.set_budget(plan.budget);
  const ordered_json results = run_search(p, plan, search, log);
  csv.close();
  SearchSummary summary = search.summary();
  summary.combinations = results;
  summary.start_time_utc = start_time;
  summary.complete = !study::stop_requested();
  summary.wall_time_s = seconds_since(t0);
  if (!options.quiet && isatty(STDERR_FILENO) != 0 && &log == &std::cerr) log << "\n";
  // The best so far (the baseline if nothing beat it), also when interrupted.
  detail::write_outputs(dir, p, summary);
  detail::log_summary(log, dir, p, summary);
  return summary.complete ? OptimizeStatus::complete : OptimizeStatus::interrupted;
}

}  // namespace egress::opt
