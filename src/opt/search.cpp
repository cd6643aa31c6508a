// The NLopt search of egress-optimize (see egress/opt/search.hpp): the baseline, every gear
// combination in turn (a global method then a local polish over its box, or a grid with
// --scan), the best training candidates re-estimated on the validation sample, and probes of
// every variable around the recommendation. Each simulated evaluation is recorded in
// evaluations.csv and its runs in journal.csv (outputs.cpp). NLopt appears in this file and,
// for its version in the manifest, in outputs.cpp only.
//
// Determinism: an evaluation's scenarios run in parallel but each result is a function of its
// scenario and the driver only, and the aggregates are summed in scenario order; NLopt calls
// the objective sequentially; stochastic methods are seeded per gear combination. So the
// outputs are the same bytes whatever the thread count, and a resumed search (which answers
// the journal's evaluations in the same order) gives the same bytes as an uninterrupted one.
#include "egress/opt/search.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlopt.hpp>
#include <ostream>
#include <tuple>

#include "egress/io/errors.hpp"
#include "egress/study/batch.hpp"
#include "egress/study/design.hpp"
#include "egress/version.hpp"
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
using detail::ComboReport;
using detail::ComboSpace;
using detail::EvalRecord;
using detail::EvalStatus;
using detail::EvaluationsCsv;
using detail::gears_text;
using detail::Journal;
using detail::Phase;
using detail::PhaseResult;
using detail::Sample;
using detail::SearchEnd;
using detail::SearchSummary;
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

/// NLopt's result as an ending, read by NLopt's own name (names.cpp's table holds them all).
PhaseResult result_of(nlopt::result r) {
  const char* s = nlopt_result_to_string(static_cast<nlopt_result>(r));
  if (s == nullptr)
    return {SearchEnd::failure, "NLopt result " + std::to_string(static_cast<int>(r))};
  return {detail::from_string<SearchEnd>(s), {}};
}

/// The initial population NLopt's population methods use by default (NLopt's documentation:
/// CRS 10 (n + 1), ISRES 20 (n + 1)); 0 for the other methods.
long default_population(GlobalMethod method, unsigned n) {
  if (method == GlobalMethod::crs2_lm) return 10L * (n + 1);
  if (method == GlobalMethod::isres) return 20L * (n + 1);
  return 0;
}

/// A simulated evaluation and what it was of.
/// Every scenario has the same outcome (and the same failing runs) under a and b.
bool same_outcomes(const Evaluation& a, const Evaluation& b) {
  for (std::size_t i = 0; i < a.scenarios.size(); ++i) {
    if (a.scenarios[i].outcome != b.scenarios[i].outcome ||
        a.scenarios[i].error.empty() != b.scenarios[i].error.empty())
      return false;
  }
  return true;
}

struct Stored {
  std::shared_ptr<const Evaluation> eval;  ///< shared by the strategies a range replay answers
  Strategy strategy;
  long id = 0;                       ///< eval_id of its first call
  Sample sample = Sample::training;  ///< the sample it ran on
  bool searched = false;             ///< a search point (not a probe or validation)
  std::vector<double> x;             ///< its box coordinates (search points)
};

/// The search state shared by every objective call.
class Search {
 public:
  Search(const Problem& p, const OptimizeOptions& o, std::ostream& log, EvaluationsCsv& csv,
         Journal& journal)
      : p_(p),
        o_(o),
        log_(log),
        csv_(csv),
        journal_(journal),
        threads_(study::batch_threads(o.threads)),
        live_(isatty(STDERR_FILENO) != 0 && &log == &std::cerr) {}

  // ---- evaluations

  /// The evaluation of strategy `s` on `sample` (training or validation), from the cache, the
  /// journal (resume) or by running it; null if interrupted. `rec` gets the status.
  const Evaluation* evaluation(const Strategy& s, const ordered_json& block, Sample sample,
                               EvalRecord& rec, bool searched) {
    const std::string key = std::string(to_string(sample)) + "|" + detail::strategy_key(p_, s);
    if (const auto it = cache_.find(key); it != cache_.end()) {
      rec.status = EvalStatus::cached;
      ++cached_;
      return it->second;
    }
    if (sample == Sample::training) {
      if (std::shared_ptr<const Evaluation> e = collapsed(s)) {
        // The runs of another range, but a point of its own: a candidate like the others.
        rec.status = EvalStatus::cached;
        ++cached_;
        ++collapsed_;
        stored_.push_back(Stored{e, s, rec.id, sample, searched, current_x_});
        cache_.emplace(key, e.get());
        return e.get();
      }
    }
    const std::shared_ptr<Evaluation> e = replay_or_run(block, sample, key);
    if (e == nullptr) return nullptr;
    rec.status = EvalStatus::simulated;
    stored_.push_back(Stored{e, s, rec.id, sample, searched, current_x_});
    cache_.emplace(key, e.get());
    if (sample == Sample::training) remember_gears(s, e);
    return e.get();
  }

  /// One call: checks the constraints, evaluates, records the row. Returns the NLopt value
  /// (a penalty below every feasible one when infeasible); throws nlopt::forced_stop when
  /// interrupted. `eval_out` gets the evaluation (null when infeasible).
  double call(const Strategy& s, Phase phase, Sample sample,
              const Evaluation** eval_out = nullptr) {
    EvalRecord rec;
    rec.id = ++calls_;
    rec.phase = phase;
    rec.sample = sample;
    rec.strategy = s;
    std::string rule;
    const double v = detail::violation(p_, s, &rule);
    if (eval_out != nullptr) *eval_out = nullptr;
    if (v > 0.0) {
      // Never simulated; NLopt sees a finite value below every feasible one (J >= 0) that
      // falls with the violation, normalised by the upshift range (or 1000 rpm).
      const ContinuousVariable& up = p_.variables.continuous[kUpshift];
      const double scale = up.hi > up.lo ? up.hi - up.lo : 1000.0;
      rec.status = EvalStatus::infeasible;
      rec.rule = rule;
      rec.objective = -1.0 - v / scale;
      ++infeasible_;
      csv_.write(rec, best_);
      return rec.objective;
    }
    const bool searched = phase != Phase::probe && phase != Phase::validation;
    const ordered_json block = driver_block(p_, s);
    const Evaluation* e = evaluation(s, block, sample, rec, searched);
    if (e == nullptr) {
      rec.status = EvalStatus::interrupted;
      csv_.write(rec, best_);
      throw nlopt::forced_stop();
    }
    if (rec.status == EvalStatus::simulated) {
      ++simulated_;
      if (phase == Phase::validation) {
        ++validation_simulated_;
      } else if (phase == Phase::probe) {
        ++probe_simulated_;
      } else {
        ++search_simulated_;
      }
    }
    rec.eval = e;
    rec.objective = e->objective;
    if (sample == Sample::training && searched) consider(rec, block, e);
    if (eval_out != nullptr) *eval_out = e;
    csv_.write(rec, best_);
    if (searched) progress(s.gears, phase);
    return rec.objective;
  }

  void baseline() {
    const Strategy s = strategy_of(p_, p_.baseline);
    EvalRecord rec;
    rec.id = 0;
    rec.phase = Phase::baseline;
    rec.strategy = s;
    const Evaluation* e = evaluation_of_block(s, ordered_json(p_.baseline), Sample::training, rec);
    baseline_ = e;
    rec.eval = e;
    rec.status = e != nullptr ? EvalStatus::simulated : EvalStatus::interrupted;
    if (e != nullptr) {
      rec.objective = e->objective;
      ++simulated_;
      consider(rec, ordered_json(p_.baseline), e);
    }
    csv_.write(rec, best_);
  }

  /// The baseline on the validation sample.
  const Evaluation* baseline_validation_eval() {
    EvalRecord rec;
    rec.id = ++calls_;
    rec.phase = Phase::validation;
    rec.sample = Sample::validation;
    rec.strategy = strategy_of(p_, p_.baseline);
    const Evaluation* e =
        evaluation_of_block(rec.strategy, ordered_json(p_.baseline), Sample::validation, rec);
    rec.eval = e;
    rec.status = e != nullptr ? EvalStatus::simulated : EvalStatus::interrupted;
    if (e != nullptr) {
      rec.objective = e->objective;
      ++simulated_;
      ++validation_simulated_;
    }
    csv_.write(rec, best_);
    return e;
  }

  // ---- one gear combination

  /// Searches one gear combination with `budget` simulated evaluations; its best by best_of.
  void search(ComboReport& report, long budget) {
    combo_points_.clear();
    const long before = search_simulated_;
    search_phases(report, budget);
    report.simulated = search_simulated_ - before;
    std::vector<const Evaluation*> evals;
    for (const ComboPoint& c : combo_points_) evals.push_back(c.eval);
    if (!evals.empty()) {
      const ComboPoint& b = combo_points_[best_of(p_.ranking, evals)];
      report.best = b.eval;
      report.best_id = b.id;
      report.best_block = driver_block(p_, b.strategy);
    }
  }

  void search_phases(ComboReport& report, long budget) {
    const ComboSpace space = detail::combo_space(p_, report.gears);
    combo_ = &report;
    combo_simulated_ = 0;
    combo_cap_ = budget;
    combo_calls_ = 0;
    if (space.coords.empty()) {
      // Nothing to search in this combination (one gear and no other variable): one point.
      try {
        objective(space, detail::feasible_corner(space), Phase::single);
        report.global = {SearchEnd::single, {}};
      } catch (const nlopt::forced_stop&) {
        report.global = {SearchEnd::forced_stop, {}};
      }
      return;
    }
    if (o_.scan_levels > 0) {
      scan(space, report);
      return;
    }
    nlopt_phases(space, report, budget);
  }

  SearchSummary& summary() { return summary_; }
  const Evaluation* baseline_eval() const { return baseline_; }
  void set_budget(long b) { budget_ = b; }

  // ---- after the search

  /// The top `k` training search points (the baseline included), best first by best_of, each
  /// with outcomes of its own: a point whose every scenario outcome equals a better one's is
  /// the same candidate for the validation (it would only repeat its draws).
  std::vector<const Stored*> top_candidates(std::size_t k) const {
    std::vector<const Stored*> pool, out;
    for (const Stored& s : stored_)
      if (s.sample == Sample::training && (s.searched || s.id == 0)) pool.push_back(&s);
    while (out.size() < k && !pool.empty()) {
      std::vector<const Evaluation*> evals;
      for (const Stored* s : pool) evals.push_back(s->eval.get());
      const std::size_t b = best_of(p_.ranking, evals);
      const Stored* chosen = pool[b];
      out.push_back(chosen);
      std::vector<const Stored*> rest;
      for (const Stored* s : pool)
        if (s != chosen && !same_outcomes(*s->eval, *chosen->eval)) rest.push_back(s);
      pool = std::move(rest);
    }
    return out;
  }

  /// Simulated training search points whose success fraction ties with `best`'s.
  std::vector<const Stored*> tied_with(const Evaluation& best) const {
    std::vector<const Stored*> out;
    for (const Stored& s : stored_) {
      if (s.sample != Sample::training || !(s.searched || s.id == 0)) continue;
      if (std::abs(s.eval->success_fraction - best.success_fraction) <= p_.ranking.tie_tolerance)
        out.push_back(&s);
    }
    return out;
  }

  /// Evaluates `s` (training or validation) as a call of `phase`; null when infeasible.
  const Evaluation* evaluate_point(const Strategy& s, Phase phase, Sample sample) {
    const Evaluation* e = nullptr;
    call(s, phase, sample, &e);
    return e;
  }

  long calls() const { return calls_; }
  void fill_counts(SearchSummary& s) const {
    s.calls = calls_;
    s.simulated = simulated_;
    s.cached = cached_;
    s.collapsed = collapsed_;
    s.infeasible = infeasible_;
    s.replayed = replayed_;
    s.search_simulated = search_simulated_;
    s.validation_simulated = validation_simulated_;
    s.probe_simulated = probe_simulated_;
    s.scenario_runs = scenario_runs_;
    s.time_in_runs_s = time_in_runs_;
    s.threads = threads_;
    s.budget = budget_;
  }
  const Evaluation* best() const { return best_; }
  const ordered_json& best_block() const { return best_block_; }
  const Strategy& best_strategy() const { return best_strategy_; }
  long best_id() const { return best_id_; }

 private:
  struct Callback {
    Search* self;
    const ComboSpace* space;
    Phase phase;
    static double call(const std::vector<double>& x, std::vector<double>& grad, void* data) {
      (void)grad;  // derivative-free methods only
      auto* c = static_cast<Callback*>(data);
      return c->self->objective(*c->space, x, c->phase);
    }
  };

  /// The NLopt objective over a combination's box.
  double objective(const ComboSpace& space, const std::vector<double>& x, Phase phase) {
    if (study::stop_requested()) throw nlopt::forced_stop();
    // Simulated evaluations are the budget; cached and infeasible calls cost none, but a
    // method answered only from the cache must end: at most 20 calls per budgeted one.
    if (combo_simulated_ >= combo_cap_ || combo_calls_ >= 20 * std::max(combo_cap_, 1L))
      throw nlopt::forced_stop();
    ++combo_calls_;
    const Strategy s = detail::decode(p_, space, x);
    const long before = simulated_;
    const Evaluation* e = nullptr;
    current_x_ = x;
    const double value = call(s, phase, Sample::training, &e);
    current_x_.clear();
    if (simulated_ > before) ++combo_simulated_;
    if (e != nullptr) combo_points_.push_back({e, calls_, s});
    if (value > combo_best_) {
      combo_best_ = value;
      combo_best_x_ = x;
    }
    return value;
  }

  /// The global phase, then the local polish from the best point found.
  void nlopt_phases(const ComboSpace& space, ComboReport& report, long budget) {
    const unsigned n = static_cast<unsigned>(space.coords.size());
    std::vector<double> lo, hi;
    for (const detail::Coord& c : space.coords) {
      lo.push_back(c.lo);
      hi.push_back(c.hi);
    }
    std::vector<double> x = detail::box_center(space);
    const bool local = p_.algorithm.local != LocalMethod::none;
    const long global_budget =
        local
            ? std::max(1L, std::lround(static_cast<double>(budget) * p_.algorithm.global_fraction))
            : budget;
    combo_best_ = -std::numeric_limits<double>::infinity();
    combo_best_x_.clear();
    if (const long pop = default_population(p_.algorithm.global, n); pop > global_budget) {
      summary_.warnings.push_back(
          "gears " + gears_text(report.gears) + ": " + to_string(p_.algorithm.global) + " got " +
          std::to_string(global_budget) + " evaluations, fewer than its initial population (" +
          std::to_string(pop) + "): it returns a point of its random start, not a search");
    }
    Callback cb{this, &space, Phase::global};
    nlopt::srand(p_.algorithm.seed);
    {
      nlopt::opt g(to_string(p_.algorithm.global), n);
      g.set_lower_bounds(lo);
      g.set_upper_bounds(hi);
      g.set_max_objective(&Callback::call, &cb);
      g.set_maxeval(static_cast<int>(20 * global_budget));
      combo_cap_ = global_budget;  // DIRECT may ask for more than maxeval: the cap stops it
      report.global = optimise(g, x);
    }
    if (!local || budget - combo_simulated_ <= 0 || study::stop_requested()) return;
    std::vector<double> start =
        combo_best_x_.empty() ? detail::feasible_corner(space) : combo_best_x_;
    cb.phase = Phase::local;
    nlopt::opt l(to_string(p_.algorithm.local), n);
    l.set_lower_bounds(lo);
    l.set_upper_bounds(hi);
    l.set_max_objective(&Callback::call, &cb);
    l.set_maxeval(static_cast<int>(20 * budget));
    combo_cap_ = budget;
    combo_calls_ = 0;
    l.set_xtol_rel(p_.algorithm.xtol_rel);
    std::vector<double> step;
    for (std::size_t k = 0; k < n; ++k) step.push_back(0.1 * (hi[k] - lo[k]));
    l.set_initial_step(step);
    report.local = optimise(l, start);
  }

  /// --scan: every point of a grid of scan_levels per coordinate.
  void scan(const ComboSpace& space, ComboReport& report) {
    const std::size_t n = space.coords.size();
    const int k = o_.scan_levels;
    std::vector<int> idx(n, 0);
    combo_cap_ = std::numeric_limits<long>::max() / 40;
    try {
      for (;;) {
        std::vector<double> x(n);
        for (std::size_t i = 0; i < n; ++i) {
          const detail::Coord& c = space.coords[i];
          x[i] = k == 1 ? 0.5 * (c.lo + c.hi) : c.lo + (c.hi - c.lo) * idx[i] / (k - 1);
        }
        objective(space, x, Phase::scan);
        std::size_t i = 0;
        while (i < n && ++idx[i] == k) idx[i++] = 0;
        if (i == n) break;
      }
      report.global = {SearchEnd::scan, {}};
    } catch (const nlopt::forced_stop&) {
      report.global = {SearchEnd::forced_stop, {}};
    }
  }

  PhaseResult optimise(nlopt::opt& o, std::vector<double>& x) {
    double f = 0.0;
    try {
      return result_of(o.optimize(x, f));
    } catch (const nlopt::forced_stop&) {
      // Stopped by a signal, or by the cap on this phase's share of the budget.
      return {study::stop_requested() ? SearchEnd::forced_stop : SearchEnd::maxeval_reached, {}};
    } catch (const nlopt::roundoff_limited&) {
      return {SearchEnd::roundoff_limited, {}};
    } catch (const std::exception& e) {
      return {SearchEnd::failure, e.what()};
    }
  }

  /// The runs of `block` on `sample` (training or validation) under cache key `key`: replayed
  /// from the journal (resume) or run and journaled; null if interrupted.
  std::shared_ptr<Evaluation> replay_or_run(const ordered_json& block, Sample sample,
                                            const std::string& key) {
    const std::vector<Scenario>& set =
        sample == Sample::training ? p_.scenarios : p_.validation_scenarios;
    auto e = std::make_shared<Evaluation>();
    const long seq = journal_seq_++;
    const std::string jkey = p_.file_hash + "|" + key;
    if (journal_.lookup(seq, jkey, set.size(), *e)) {
      summarise(p_, set, *e);
      ++replayed_;
    } else {
      if (study::stop_requested()) return nullptr;
      *e = evaluate(p_, set, json::parse(block.dump()), threads_);
      time_in_runs_ += e->wall_time_s;
      if (!e->complete) return nullptr;
      journal_.append(seq, jkey, *e);
      ++fresh_;
      if (o_.stop_after > 0 && fresh_ >= o_.stop_after) study::request_stop();
    }
    scenario_runs_ += static_cast<long>(set.size());
    return e;
  }

  const Evaluation* evaluation_of_block(const Strategy& s, const ordered_json& block, Sample sample,
                                        EvalRecord& rec) {
    // The baseline's runs: keyed by its block, not by the space (it may lie outside it).
    const std::string key = std::string(to_string(sample)) + "|baseline|" + block.dump();
    if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
    const std::shared_ptr<Evaluation> e = replay_or_run(block, sample, key);
    if (e == nullptr) return nullptr;
    stored_.push_back(Stored{e, s, rec.id, sample, false, {}});
    cache_.emplace(key, e.get());
    return e.get();
  }

  // ---- replays: gear ranges that differ only in gears no run engaged

  /// The key of a strategy without its lowest and highest gear (hysteresis, one pair of
  /// shift points only: per-gear points change with the range).
  std::string range_free_key(const Strategy& s) const {
    if (p_.variables.per_gear_shift_points || p_.driver_template.value("logic", "") != "hysteresis")
      return "";
    Strategy t = s;
    t.gears.lowest_gear = t.gears.highest_gear = 0;
    t.upshift_rpm.resize(1);
    t.downshift_rpm.resize(1);
    return detail::strategy_key(p_, t);
  }

  void remember_gears(const Strategy& s, const std::shared_ptr<const Evaluation>& e) {
    const std::string key = range_free_key(s);
    if (key.empty() || e->max_gear == 0) return;
    for (const ScenarioResult& r : e->scenarios)
      if (!r.error.empty()) return;
    engaged_[key].push_back({s.gears.lowest_gear, s.gears.highest_gear, e});
  }

  /// An evaluation whose runs are those of `s`: same strategy but the gear range, and no run
  /// engaged a gear that one range has and the other lacks (the hysteresis driver at the
  /// range's end behaves as one whose range goes on, as long as it never tried to go on:
  /// engaged gears strictly inside the recorded range, or the same end).
  std::shared_ptr<const Evaluation> collapsed(const Strategy& s) const {
    const std::string key = range_free_key(s);
    if (key.empty()) return nullptr;
    const auto it = engaged_.find(key);
    if (it == engaged_.end()) return nullptr;
    for (const Engaged& g : it->second) {
      const int lo = s.gears.lowest_gear, hi = s.gears.highest_gear;
      const bool top = hi >= g.e->max_gear && (g.e->max_gear < g.highest || hi == g.highest);
      const bool bottom = lo <= g.e->min_gear && (g.e->min_gear > g.lowest || lo == g.lowest);
      if (top && bottom) return g.e;
    }
    return nullptr;
  }

  /// Best training search point so far (the baseline is a candidate).
  /// The best so far by J (the progress line and evaluations.csv's best_objective; the
  /// recommendation is chosen by best_of after the search).
  void consider(const EvalRecord& rec, const ordered_json& block, const Evaluation* e) {
    if (best_ == nullptr || e->objective > best_->objective) {
      best_ = e;
      best_block_ = block;
      best_strategy_ = rec.strategy;
      best_id_ = rec.id;
    }
  }

  void progress(const GearCombination& gears, Phase phase) {
    if (o_.quiet) return;
    const double elapsed = seconds_since(start_);
    if (!live_ && seconds_since(last_print_) < 5.0) return;
    last_print_ = Clock::now();
    const double rate = static_cast<double>(simulated_) / std::max(elapsed, 1e-9);
    const double eta = static_cast<double>(budget_ - simulated_) / std::max(rate, 1e-9);
    char buf[320];
    std::snprintf(
        buf, sizeof buf, "eval %ld/%ld  gears %s, %s  best %ld/%zu egress  %.2f eval/s  ETA %s",
        simulated_, budget_, gears_text(gears).c_str(), to_string(phase),
        best_ ? best_->successes : 0L, p_.scenarios.size(), rate, duration_text(eta).c_str());
    if (live_) {
      log_ << "\r" << buf << "\033[K" << std::flush;
    } else {
      log_ << buf << "\n" << std::flush;
    }
  }

  struct ComboPoint {
    const Evaluation* eval;
    long id;
    Strategy strategy;
  };

  struct Engaged {
    int lowest, highest;
    std::shared_ptr<const Evaluation> e;
  };

  const Problem& p_;
  const OptimizeOptions& o_;
  std::ostream& log_;
  EvaluationsCsv& csv_;
  Journal& journal_;
  int threads_;
  bool live_;
  std::deque<Stored> stored_;  // a deque: candidates point into it while probes append
  std::map<std::string, const Evaluation*> cache_;
  std::map<std::string, std::vector<Engaged>> engaged_;
  const Evaluation* baseline_ = nullptr;
  const Evaluation* best_ = nullptr;
  ordered_json best_block_;
  Strategy best_strategy_;
  long best_id_ = -1;
  long calls_ = 0, simulated_ = 0, cached_ = 0, collapsed_ = 0, infeasible_ = 0;
  long replayed_ = 0, fresh_ = 0, scenario_runs_ = 0, budget_ = 0, journal_seq_ = 0;
  long search_simulated_ = 0, validation_simulated_ = 0, probe_simulated_ = 0;
  double time_in_runs_ = 0.0;
  ComboReport* combo_ = nullptr;
  double combo_best_ = 0.0;
  long combo_simulated_ = 0, combo_cap_ = 0, combo_calls_ = 0;
  std::vector<double> combo_best_x_;
  std::vector<ComboPoint> combo_points_;
  std::vector<double> current_x_;
  SearchSummary summary_;
  Clock::time_point start_ = Clock::now(), last_print_ = Clock::now() - std::chrono::hours(1);
};

/// The gear combinations and the budget.
struct Plan {
  std::vector<GearCombination> combos;
  long budget = 0;
};

Plan make_plan(const Problem& p, const OptimizeOptions& options) {
  Plan plan;
  plan.combos = gear_combinations(p);
  plan.budget = options.max_evaluations > 0 ? options.max_evaluations : p.algorithm.max_evaluations;
  if (options.scan_levels == 0 && plan.budget < minimum_budget(p)) {
    // The file's own value is checked by load_problem.
    throw io::InputError({{"--max-evaluations", "", std::to_string(plan.budget),
                           "must be >= " + std::to_string(minimum_budget(p)) +
                               " (1 per gear combination with nothing to search, 2 per other "
                               "one; " +
                               std::to_string(plan.combos.size()) + " gear combinations)"}});
  }
  return plan;
}

/// Every gear combination with its share of what is left of the budget (until a stop request):
/// budget a combination does not use (its points were replays) goes to the ones after it.
void run_combinations(const Problem& p, const Plan& plan, Search& search, SearchSummary& out) {
  long used = 0;
  for (std::size_t i = 0; i < plan.combos.size() && !study::stop_requested(); ++i) {
    const ComboSpace space = detail::combo_space(p, plan.combos[i]);
    long later = 0;  // what the combinations after this one need at least
    for (std::size_t j = i + 1; j < plan.combos.size(); ++j)
      later += detail::combo_space(p, plan.combos[j]).coords.empty() ? 1 : 2;
    long searched_left = 0;
    for (std::size_t j = i; j < plan.combos.size(); ++j)
      searched_left += detail::combo_space(p, plan.combos[j]).coords.empty() ? 0 : 1;
    const long left = plan.budget - used;
    long share = 1;
    if (!space.coords.empty()) {
      const long singles_after = static_cast<long>(plan.combos.size() - i) - searched_left;
      share = std::max(2L, (left - singles_after) / std::max(searched_left, 1L));
      share = std::min(share, std::max(2L, left - later));
    }
    ComboReport report;
    report.gears = plan.combos[i];
    report.share = share;
    SearchSummary before;
    search.fill_counts(before);
    search.search(report, share);
    SearchSummary after;
    search.fill_counts(after);
    used += after.simulated - before.simulated;
    out.combinations.push_back(std::move(report));
  }
}

// ---- after the search: validation, ties, probes

/// The candidate's driver block (the baseline's own block for the baseline).
ordered_json block_of(const Problem& p, const Stored& s) {
  return s.id == 0 ? ordered_json(p.baseline) : driver_block(p, s.strategy);
}

/// The simplest of the tied points: the fewest gears in the range, no position rule, the
/// fewest gear changes, the earliest.
const Stored* simplest_of(const std::vector<const Stored*>& tied) {
  const Stored* best = nullptr;
  const auto rank = [](const Stored* s) {
    const GearCombination& g = s->strategy.gears;
    return std::make_tuple(g.highest_gear - g.lowest_gear, g.hold_gear > 0 ? 1 : 0,
                           s->eval->mean_gear_changes, s->id);
  };
  for (const Stored* s : tied)
    if (best == nullptr || rank(s) < rank(best)) best = s;
  return best;
}

/// The gear combinations of the integer probes: each value of one gear variable, the rest
/// held (the start gear moves with the lowest when it is "lowest"; a hold gear the new range
/// reaches or passes restricts nothing and is dropped). Combinations outside the search space
/// (a start or hold gear outside the range) are left out.
std::vector<std::pair<std::string, std::vector<GearCombination>>> integer_probes(
    const Problem& p, const GearCombination& best) {
  const Variables& v = p.variables;
  std::vector<std::pair<std::string, std::vector<GearCombination>>> out;
  const auto with = [&](const char* name, const IntegerVariable& range, auto set) {
    if (!range.searched()) return;
    std::vector<GearCombination> probes;
    for (int k = range.lo; k <= range.hi; ++k) {
      GearCombination g = best;
      set(g, k);
      if (v.start_is_lowest) g.start_gear = g.lowest_gear;
      if (g.hold_gear >= g.highest_gear) g.hold_gear = 0;
      if (g.lowest_gear > g.highest_gear || g.lowest_gear > g.start_gear ||
          g.start_gear > g.highest_gear || (g.hold_gear > 0 && g.hold_gear < g.lowest_gear))
        continue;
      probes.push_back(g);
    }
    out.emplace_back(name, probes);
  };
  with("lowest_gear", v.lowest_gear, [](GearCombination& g, int k) { g.lowest_gear = k; });
  with("highest_gear", v.highest_gear, [](GearCombination& g, int k) { g.highest_gear = k; });
  if (!v.start_is_lowest)
    with("start_gear", v.start_gear, [](GearCombination& g, int k) { g.start_gear = k; });
  with("hold_gear_on_bank.gear", v.hold_gear, [](GearCombination& g, int k) { g.hold_gear = k; });
  return out;
}

/// The point of box `to` that holds `x` (a point of box `from`) where both have the same
/// coordinate, and the middle of `to` elsewhere: the recommendation carried into another gear
/// combination, the downshift still a fraction of its feasible span there.
std::vector<double> carry_over(const ComboSpace& from, const std::vector<double>& x,
                               const ComboSpace& to) {
  std::vector<double> y = detail::box_center(to);
  for (std::size_t i = 0; i < to.coords.size(); ++i) {
    for (std::size_t j = 0; j < from.coords.size() && j < x.size(); ++j) {
      if (from.coords[j].var == to.coords[i].var && from.coords[j].gear == to.coords[i].gear)
        y[i] = std::clamp(x[j], to.coords[i].lo, to.coords[i].hi);
    }
  }
  return y;
}

/// The name of a coordinate ("upshift_rpm", "upshift_rpm_2", "hold_gear_on_bank.from_toe_m").
std::string coord_name(const detail::Coord& c) {
  std::string n = c.var == kHoldFrom ? "hold_gear_on_bank.from_toe_m"
                                     : kContinuousNames[static_cast<std::size_t>(c.var)];
  // Appended in two steps: GCC 12 warns (-Wrestrict, a false positive) on "_" + to_string here.
  if (c.gear > 0) n.append("_").append(std::to_string(c.gear));
  return n;
}

/// The searched variables, by name (integer ones first).
std::vector<std::string> searched_names(const Problem& p) {
  const Variables& v = p.variables;
  std::vector<std::string> n;
  if (v.lowest_gear.searched()) n.emplace_back("lowest_gear");
  if (v.highest_gear.searched()) n.emplace_back("highest_gear");
  if (!v.start_is_lowest && v.start_gear.searched()) n.emplace_back("start_gear");
  if (v.hold_gear.searched()) n.emplace_back("hold_gear_on_bank.gear");
  for (int k = 0; k < kContinuousCount; ++k) {
    if (!v.continuous[static_cast<std::size_t>(k)].searched()) continue;
    n.push_back(k == kHoldFrom ? "hold_gear_on_bank.from_toe_m"
                               : kContinuousNames[static_cast<std::size_t>(k)]);
  }
  return n;
}

/// Probes every variable around the recommendation on the training sample: a variable has no
/// effect when every informative probe (each other gear value; five evenly spaced values of each
/// coordinate of the box, its ends included; a probe is informative when it is feasible and
/// another point than the recommendation) gives every scenario the recommendation's outcome.
/// A variable without an informative probe is "not probed", never "no effect". The baseline,
/// when it is the recommendation, is no point of the space: nothing is probed.
void probe(const Problem& p, Search& search, const Stored& best, SearchSummary& s) {
  if (best.id == 0) {
    s.not_probed = searched_names(p);
    return;
  }
  const Evaluation& ref = *best.eval;
  const std::string ref_key = detail::strategy_key(p, best.strategy);
  const auto judge = [&](const std::string& name, const std::vector<Strategy>& probes) {
    bool effect = false;
    int informative = 0;
    for (const Strategy& st : probes) {
      if (detail::strategy_key(p, st) == ref_key) continue;
      const Evaluation* e = search.evaluate_point(st, Phase::probe, Sample::training);
      if (e == nullptr) continue;  // infeasible: says nothing
      ++informative;
      if (!same_outcomes(*e, ref)) effect = true;
    }
    if (informative == 0) {
      s.not_probed.push_back(name);
      return;
    }
    s.probed.push_back(name);
    if (!effect) s.no_effect.push_back(name);
  };
  const ComboSpace space = detail::combo_space(p, best.strategy.gears);
  for (const auto& [name, combos] : integer_probes(p, best.strategy.gears)) {
    std::vector<Strategy> probes;
    for (const GearCombination& g : combos) {
      const ComboSpace other = detail::combo_space(p, g);
      probes.push_back(detail::decode(p, other, carry_over(space, best.x, other)));
    }
    judge(name, probes);
  }
  std::vector<std::string> in_box;
  for (std::size_t i = 0; i < space.coords.size() && best.x.size() == space.coords.size(); ++i) {
    const detail::Coord& c = space.coords[i];
    std::vector<Strategy> probes;
    for (double f : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      std::vector<double> x = best.x;
      x[i] = c.lo + f * (c.hi - c.lo);
      probes.push_back(detail::decode(p, space, x));
    }
    judge(coord_name(c), probes);
    in_box.push_back(coord_name(c));
  }
  // Searched variables this combination does not use (shift points of a one-gear range, the
  // distance of an absent position rule): moving them changes nothing.
  for (int k = 0; k < kContinuousCount; ++k) {
    if (!p.variables.continuous[static_cast<std::size_t>(k)].searched()) continue;
    const std::string name = k == kHoldFrom ? "hold_gear_on_bank.from_toe_m"
                                            : kContinuousNames[static_cast<std::size_t>(k)];
    bool used = false;
    for (const std::string& b : in_box) used = used || b.rfind(name, 0) == 0;
    if (!used) {
      s.probed.push_back(name);
      s.no_effect.push_back(name);
    }
  }
}

/// Validation of the best training candidates, the recommendation, the tied set, the probes.
void recommend(const Problem& p, Search& search, SearchSummary& s, std::ostream& log) {
  s.baseline = search.baseline_eval();
  const std::size_t k =
      p.validation.enabled ? static_cast<std::size_t>(p.validation.candidates) : 1;
  const std::vector<const Stored*> top = search.top_candidates(k);
  if (top.empty()) return;
  const Stored* chosen = top.front();
  const Evaluation* chosen_validation = nullptr;
  try {
    const long calls_before = search.calls();
    if (p.validation.enabled) {
      s.baseline_validation = search.baseline_validation_eval();
      for (const Stored* c : top) {
        detail::Validated v{c->id, c->strategy, block_of(p, *c), c->eval.get(), nullptr};
        v.validation =
            c->id == 0 ? s.baseline_validation
                       : search.evaluate_point(c->strategy, Phase::validation, Sample::validation);
        s.validated.push_back(v);
      }
      // The recommendation is the best on the validation sample (by best_of; the earliest in
      // training order wins full ties): the training estimate of the winner is biased up. The
      // default tie tolerance is that of the sample compared: one validation scenario.
      Ranking r = p.ranking;
      if (r.tie_default && !p.validation_scenarios.empty())
        r.tie_tolerance = 0.5 / static_cast<double>(p.validation_scenarios.size());
      std::vector<const Evaluation*> evals;
      for (const detail::Validated& v : s.validated) evals.push_back(v.validation);
      const std::size_t b = best_of(r, evals);
      chosen = top[b];
      chosen_validation = s.validated[b].validation;
    }
    s.validation_evaluations = search.calls() - calls_before;
    s.best = chosen->eval.get();
    s.best_validation = chosen_validation;
    s.best_block = block_of(p, *chosen);
    s.best_strategy = chosen->strategy;
    s.best_id = chosen->id;
    const std::vector<const Stored*> tied = search.tied_with(*chosen->eval);
    s.tied_count = static_cast<long>(tied.size());
    if (const Stored* simple = simplest_of(tied)) s.simplest = block_of(p, *simple);
    const long before_probes = search.calls();
    probe(p, search, *chosen, s);
    s.probe_evaluations = search.calls() - before_probes;
  } catch (const nlopt::forced_stop&) {
    log << "egress-optimize: interrupted after the search\n";
  }
}

}  // namespace

OptimizeStatus optimize(const Problem& p, const OptimizeOptions& options, std::ostream& log) {
  const Clock::time_point t0 = Clock::now();
  const std::string start_time = study::utc_now();
  const fs::path dir = options.out.empty() ? fs::path("results") / p.name : options.out;
  const Plan plan = make_plan(p, options);
  // The journal belongs to this file and this search (the budget or the scan decide which
  // point each evaluation number is): another one is refused before anything is written.
  const std::string identity = std::string(kVersion) + " file " + p.file_hash + " inputs " +
                               p.inputs_hash + " budget " + std::to_string(plan.budget) + " scan " +
                               std::to_string(options.scan_levels);
  Journal journal(dir / "journal.csv", options.resume, identity);  // checks, writes nothing
  study::StopSignalGuard signals;  // from here on SIGINT ends the search, not the process
  detail::prepare_folder(dir, options.resume);
  journal.open();
  // --quiet: errors, warnings and interruptions only (log); the rest on info.
  std::ostream& info = options.quiet ? study::null_stream() : log;
  info << "egress-optimize: '" << p.name << "' (" << p.file.generic_string()
       << "): " << p.scenarios.size() << " training scenarios";
  if (p.validation.enabled) info << ", " << p.validation_scenarios.size() << " validation";
  info << ", " << plan.combos.size() << " gear combinations, "
       << (options.scan_levels > 0
               ? "scan of " + std::to_string(options.scan_levels) + " levels per variable"
               : "budget " + std::to_string(plan.budget) + " evaluations, " +
                     to_string(p.algorithm.global) + " + " + to_string(p.algorithm.local))
       << ", " << study::batch_threads(options.threads) << " threads; outputs in "
       << dir.generic_string() << "/\n";
  if (options.resume) info << "resuming: " << journal.recorded() << " evaluations in the journal\n";

  EvaluationsCsv csv(dir / "evaluations.csv", p);
  Search search(p, options, log, csv, journal);
  search.set_budget(plan.budget);
  SearchSummary& summary = search.summary();
  summary.scan = options.scan_levels > 0;
  search.baseline();
  if (search.baseline_eval() != nullptr) {
    const Evaluation& b = *search.baseline_eval();
    info << "baseline (" << p.baseline_label << "): " << b.successes << "/" << p.scenarios.size()
         << " egress\n";
    run_combinations(p, plan, search, summary);
    if (!options.quiet && isatty(STDERR_FILENO) != 0 && &log == &std::cerr) log << "\n";
    if (!study::stop_requested()) recommend(p, search, summary, info);
  }
  csv.close();
  journal.close();
  search.fill_counts(summary);
  if (summary.best == nullptr) {  // interrupted before the recommendation: the best so far
    summary.baseline = search.baseline_eval();
    summary.best = search.best();
    summary.best_block = search.best_block();
    summary.best_strategy = search.best_strategy();
    summary.best_id = search.best_id();
  }
  summary.start_time_utc = start_time;
  summary.command_line = options.command_line;
  summary.report_program = options.report_program;
  summary.complete = !study::stop_requested();
  summary.wall_time_s = seconds_since(t0);
  detail::write_outputs(dir, p, summary);
  detail::log_summary(log, info, dir, p, summary);
  return summary.complete ? OptimizeStatus::complete : OptimizeStatus::interrupted;
}

}  // namespace egress::opt
