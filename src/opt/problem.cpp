// Reading and validating an egress-optimize driver file (see egress/opt/problem.hpp and
// docs/optimize.md). Every problem is collected and reported at once.
#include "egress/opt/problem.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "egress/io/errors.hpp"
#include "egress/io/load.hpp"
#include "egress/opt/search.hpp"
#include "io/number.hpp"
#include "io/readers.hpp"
#include "io/units.hpp"
#include "io/validate.hpp"
#include "names.hpp"
#include "study/support.hpp"

namespace egress::opt {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// More scenarios than this are refused: every evaluation runs them all.
constexpr long kMaxScenarios = 100000;

class Loader {
 public:
  explicit Loader(const fs::path& file)
      : file_(file), label_(study::file_label(file)), dir_(file.parent_path()) {}

  /// The file's document (read from it), or `doc` for a problem given in memory.
  Problem load(const json* given = nullptr) {
    const json doc = given != nullptr ? *given : io::read_json_file(file_, label_);
    problem_.file = file_;
    problem_.file_hash =
        study::fnv1a_hex(given != nullptr ? given->dump() : study::read_file_bytes(file_));
    {
      io::ObjectReader top(doc, "", problems_);
      if (top.is_object()) read_top(top);
      top.finish();
    }
    fail_if_problems();
    return std::move(problem_);
  }

 private:
  void fail_if_problems() {
    if (problems_.empty() && external_.empty()) return;
    std::vector<io::InputProblem> all = io::to_input_error(problems_, {{"", label_}}).problems();
    all.insert(all.end(), external_.begin(), external_.end());
    throw io::InputError(std::move(all));
  }

  void read_top(io::ObjectReader& top) {
    if (std::optional<std::string> name = top.string("name")) {
      if (const std::string rule = study::output_name_rule(*name); !rule.empty())
        top.problem("name", rule);
      problem_.name = *name;
    }
    const std::string logic = top.choice_or("logic", "hysteresis", {"hysteresis", "report_rule"});
    problem_.driver_template = json{{"logic", logic}};
    if (const json* s = top.require("scenarios")) read_scenarios(*s);
    // Everything below needs the scenario vehicles (gear counts, ratios).
    if (!scenarios_ok_) {
      for (const char* key : {"weights", "variables", "constraints", "objective", "ranking",
                              "validation", "algorithm", "baseline"}) {
        top.allow(key);
      }
      return;
    }
    read_ratios();
    if (const json* b = top.find("baseline")) {
      read_baseline(*b);
    } else {
      default_baseline();
    }
    read_weights(top.find("weights"));
    if (const json* v = top.require("variables")) read_variables(*v);
    read_constraints(top.find("constraints"));
    read_objective(top.find("objective"), top.find("ranking"));
    read_validation(top.find("validation"));
    read_algorithm(top.find("algorithm"));
    if (problems_.empty() && external_.empty()) {
      problem_.scenarios = parse_scenarios(problem_.scenario_design, resolved_, weights_);
      if (problem_.validation.enabled) expand_validation();
      problem_.inputs_hash = study::fnv1a_hex(inputs_text_);
      check_feasible_set();
    }
  }

  // ---- scenarios

  void read_scenarios(const json& s) {
    try {
      if (s.is_string()) {
        problem_.scenario_design = study::load_design(dir_ / s.get<std::string>());
      } else if (s.is_object()) {
        json doc = s;
        if (!doc.contains("name")) doc["name"] = problem_.name + "_scenarios";
        problem_.scenario_design = study::load_design(doc, file_, "/scenarios");
      } else {
        problems_.add("/scenarios", &s,
                      std::string("must be a design file path or a design object (is ") +
                          s.type_name() + ")");
        return;
      }
    } catch (const io::InputError& e) {
      external_.insert(external_.end(), e.problems().begin(), e.problems().end());
      return;
    }
    // Any design kind: a sampled (lhs, sobol) scenario set is still a fixed set of runs.
    const study::Design& d = problem_.scenario_design;
    for (std::size_t i = 0; i < d.factors.size(); ++i) {
      if (d.factors[i].pointer == "/driver" || d.factors[i].pointer.rfind("/driver/", 0) == 0) {
        problems_.add(
            "/scenarios", d.factors[i].pointer,
            "a scenario factor may not vary the driver: the driver is what egress-optimize "
            "searches (and the baseline replaces it)");
      }
    }
    if (!problems_.empty()) return;
    const long n = study::run_count(d);
    if (n > kMaxScenarios) {
      problems_.add("/scenarios", std::to_string(n) + " runs",
                    "at most " + std::to_string(kMaxScenarios) +
                        " scenarios (each evaluation runs them all)");
      return;
    }
    // Expand once: the vehicles are needed for the gear rules; parse_scenarios re-parses with
    // the baseline driver in place.
    resolved_.reserve(static_cast<std::size_t>(n));
    for (long id = 0; id < n; ++id) {
      try {
        resolved_.push_back(study::expand_run(d, id));
      } catch (const io::InputError& e) {
        for (io::InputProblem p : e.problems()) {
          p.rule = "scenario " + std::to_string(id) + ": " + p.rule;
          external_.push_back(std::move(p));
        }
      }
    }
    scenarios_ok_ = external_.empty();
  }

  /// The vehicles' overall ratios (identical vehicles once) and the smallest gear count.
  void read_ratios() {
    min_gears_ = 1 << 30;
    for (const io::ResolvedRun& r : resolved_) {
      io::Problems vp;  // a bad vehicle is reported by parse_scenarios, with the scenario id
      const json* v = r.doc.contains("vehicle") ? &r.doc["vehicle"] : nullptr;
      if (v == nullptr) continue;  // reported by parse_scenarios
      const Vehicle vehicle = io::read_vehicle(*v, "/vehicle", vp);
      std::vector<double> overall;
      for (double g : vehicle.drivetrain.gear_ratios) {
        overall.push_back(g * vehicle.drivetrain.final_drive_ratio);
      }
      if (overall.empty()) continue;
      min_gears_ = std::min(min_gears_, static_cast<int>(overall.size()));
      if (std::find(problem_.overall_ratios.begin(), problem_.overall_ratios.end(), overall) ==
          problem_.overall_ratios.end()) {
        problem_.overall_ratios.push_back(std::move(overall));
        maps_.push_back(vehicle.drivetrain);
      }
    }
    if (min_gears_ == 1 << 30) min_gears_ = 1;
    problem_.max_gears = min_gears_;
  }

  // ---- baseline

  void read_baseline(const json& b) {
    json block;
    std::string pointer = "/baseline";
    io::Problems* into = &problems_;
    io::Problems file_problems;
    if (b.is_string()) {
      const fs::path path = dir_ / b.get<std::string>();
      try {
        block = io::read_json_file(path, study::file_label(path));
      } catch (const io::InputError& e) {
        external_.insert(external_.end(), e.problems().begin(), e.problems().end());
        return;
      }
      problem_.baseline_label = study::file_label(path);
      pointer = "";
      into = &file_problems;
    } else if (b.is_object()) {
      block = b;
      problem_.baseline_label = label_ + " /baseline";
    } else {
      problems_.add("/baseline", &b, "must be a driver file path or a driver object");
      return;
    }
    // A valid driver for the vehicle with the fewest gears (so for every scenario).
    (void)io::read_driver(block, pointer, *into, static_cast<std::size_t>(min_gears_));
    if (into == &file_problems && !file_problems.empty()) {
      const auto e = io::to_input_error(file_problems, {{"", problem_.baseline_label}});
      external_.insert(external_.end(), e.problems().begin(), e.problems().end());
      return;
    }
    problem_.baseline = block;
  }

  /// The report's rule over every gear: upshift at the map's speed of maximum power, downshift
  /// at the highest speed of maximum torque (the end of the torque plateau).
  void default_baseline() {
    // Needs a valid engine map; otherwise the scenarios' own problems are reported (and the
    // baseline is never used).
    if (maps_.empty() || maps_.front().map_speed.empty() ||
        maps_.front().map_speed.size() != maps_.front().map_torque.size()) {
      problem_.baseline = json::object();
      problem_.baseline_label = "default (no valid engine map in the scenarios)";
      return;
    }
    const Drivetrain& dt = maps_.front();
    std::size_t ip = 0, it = 0;
    for (std::size_t i = 0; i < dt.map_speed.size(); ++i) {
      if (dt.map_speed[i] * dt.map_torque[i] > dt.map_speed[ip] * dt.map_torque[ip]) ip = i;
      if (dt.map_torque[i] >= dt.map_torque[it]) it = i;
    }
    double up = io::rad_per_s_to_rpm(dt.map_speed[ip]);
    double down = io::rad_per_s_to_rpm(dt.map_speed[it]);
    if (!(down < up)) down = 0.5 * up;
    problem_.baseline = json{{"name", "Report rule, gears 1-" + std::to_string(min_gears_)},
                             {"description",
                              "Default baseline of egress-optimize: the report's memoryless rule "
                              "(eq. 23) over every gear, upshift at the map's maximum-power speed, "
                              "downshift at the end of the maximum-torque plateau."},
                             {"logic", "report_rule"},
                             {"lowest_gear", 1},
                             {"highest_gear", min_gears_},
                             {"upshift_rpm", std::round(up)},
                             {"downshift_rpm", std::round(down)}};
    problem_.baseline_label = "default (report rule, gears 1-" + std::to_string(min_gears_) + ")";
  }

  // ---- weights

  void read_weights(const json* w) {
    const std::size_t n = resolved_.size();
    weights_.assign(n, 1.0);
    if (w == nullptr) return;
    if (problem_.scenario_design.kind == study::DesignKind::uncertain) {
      // The validation sample draws other scenarios, which no training weight names: the two
      // estimates would be of different probabilities.
      problems_.add("/weights", w,
                    "not allowed with uncertain scenario factors: the validation sample has "
                    "other scenarios (weight a condition by repeating its level instead)");
      return;
    }
    if (!w->is_array() || w->size() != n) {
      problems_.add("/weights", w,
                    "must be an array of " + std::to_string(n) +
                        " numbers (one per scenario, in run_id order)");
      return;
    }
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::string at = io::child_pointer("/weights", i);
      if (const std::optional<double> x =
              io::read_number((*w)[i], at, problems_, io::Range::ge(0))) {
        weights_[i] = *x;
        sum += *x;
      }
    }
    if (problems_.empty() && !(sum > 0.0)) {
      problems_.add("/weights", w, "at least one weight must be > 0");
    }
  }

  // ---- variables

  /// An integer variable: a fixed integer or {"min": a, "max": b}.
  std::optional<IntegerVariable> integer_variable(io::ObjectReader& vars, const char* key,
                                                  std::optional<int> fallback) {
    const json* v = vars.find(key);
    const std::string at = vars.pointer_to(key);
    const io::IntRange gears = io::IntRange::closed(1, min_gears_);
    if (v == nullptr) {
      if (!fallback) return std::nullopt;
      return IntegerVariable{*fallback, *fallback};
    }
    if (v->is_object()) {
      io::ObjectReader r(*v, at, problems_);
      const std::optional<long long> lo = r.integer("min", gears);
      const std::optional<long long> hi = r.integer("max", gears);
      r.finish();
      if (!lo || !hi) return std::nullopt;
      if (*lo > *hi) {
        problems_.add(at, v,
                      "contradictory bounds: min (" + std::to_string(*lo) + ") > max (" +
                          std::to_string(*hi) + ")");
        return std::nullopt;
      }
      return IntegerVariable{static_cast<int>(*lo), static_cast<int>(*hi)};
    }
    const std::optional<long long> x = io::read_integer(*v, at, problems_, gears);
    if (!x) return std::nullopt;
    return IntegerVariable{static_cast<int>(*x), static_cast<int>(*x)};
  }

  std::optional<ContinuousVariable> continuous_variable(io::ObjectReader& vars,
                                                        const std::string& key,
                                                        const io::Range& range,
                                                        std::optional<double> fallback) {
    const json* v = vars.find(key);
    const std::string at = vars.pointer_to(key);
    if (v == nullptr) {
      if (!fallback) {
        problems_.add(at, "", "required: a number or {\"min\": ..., \"max\": ...}");
        return std::nullopt;
      }
      return ContinuousVariable{key, *fallback, *fallback};
    }
    if (v->is_object()) {
      io::ObjectReader r(*v, at, problems_);
      const std::optional<double> lo = r.number("min", range);
      const std::optional<double> hi = r.number("max", range);
      r.finish();
      if (!lo || !hi) return std::nullopt;
      if (*lo > *hi) {
        problems_.add(at, v,
                      "contradictory bounds: min (" + io::format_double(*lo) + ") > max (" +
                          io::format_double(*hi) + ")");
        return std::nullopt;
      }
      return ContinuousVariable{key, *lo, *hi};
    }
    const std::optional<double> x = io::read_number(*v, at, problems_, range);
    if (!x) return std::nullopt;
    return ContinuousVariable{key, *x, *x};
  }

  void read_variables(const json& node) {
    io::ObjectReader vars(node, "/variables", problems_);
    if (!vars.is_object()) return;
    Variables& v = problem_.variables;
    const auto lowest = integer_variable(vars, "lowest_gear", 1);
    const auto highest = integer_variable(vars, "highest_gear", min_gears_);
    std::optional<IntegerVariable> start;
    if (const json* sg = vars.find("start_gear"); sg != nullptr && *sg == "lowest") {
      start = IntegerVariable{1, 1};
      v.start_is_lowest = true;  // each combination starts in its lowest gear
    } else if (sg != nullptr) {
      start = integer_variable(vars, "start_gear", std::nullopt);
    } else {
      start = IntegerVariable{1, min_gears_};  // every gear of each combination's range
    }
    const auto up = continuous_variable(vars, "upshift_rpm", io::Range::gt(0), std::nullopt);
    const auto down = continuous_variable(vars, "downshift_rpm", io::Range::ge(0), std::nullopt);
    const auto dwell = continuous_variable(vars, "min_time_in_gear_s", io::Range::ge(0), 0.0);
    v.per_gear_shift_points = vars.boolean_or("per_gear_shift_points", false);
    std::optional<ContinuousVariable> hold_from =
        ContinuousVariable{"hold_from_toe_m", 0, 0, false};
    if (const json* h = vars.find("hold_gear_on_bank")) read_hold(*h, hold_from);
    auto optional_variable = [&](const char* key, const io::Range& range) {
      std::optional<ContinuousVariable> c = ContinuousVariable{key, 0, 0, false};
      if (vars.find(key) != nullptr) c = continuous_variable(vars, key, range, std::nullopt);
      return c;
    };
    const auto approach = optional_variable("approach_speed_m_s", io::Range::ge(0));
    const auto throttle = optional_variable("throttle", io::Range::closed(0, 1));
    const auto slip = optional_variable("slip_limit_target", io::Range::open_closed(0, 1));
    vars.finish();
    check_gear_bounds(node, lowest, highest, start);
    if (up && down && !(down->lo < up->hi)) {
      problems_.add("/variables/downshift_rpm", &node["downshift_rpm"],
                    "contradictory bounds: downshift_rpm must be < upshift_rpm, but its minimum (" +
                        io::format_double(down->lo) + ") is not below upshift_rpm's maximum (" +
                        io::format_double(up->hi) + ")");
    }
    if (lowest) v.lowest_gear = *lowest;
    if (highest) v.highest_gear = *highest;
    if (start) v.start_gear = *start;
    if (up && down && dwell && hold_from && approach && throttle && slip)
      v.continuous = {*up, *down, *dwell, *hold_from, *approach, *throttle, *slip};
  }

  /// hold_gear_on_bank: {"gear": G or {"min", "max"} (0: no rule), "from_toe_m": D or range}.
  void read_hold(const json& h, std::optional<ContinuousVariable>& from) {
    io::ObjectReader r(h, "/variables/hold_gear_on_bank", problems_);
    if (!r.is_object()) return;
    const json* g = r.require("gear");
    const std::string at = "/variables/hold_gear_on_bank/gear";
    if (g != nullptr) {
      const io::IntRange gears = io::IntRange::closed(0, min_gears_);
      if (g->is_object()) {
        io::ObjectReader gr(*g, at, problems_);
        const std::optional<long long> lo = gr.integer("min", gears), hi = gr.integer("max", gears);
        gr.finish();
        if (lo && hi && *lo > *hi) {
          problems_.add(at, g, "contradictory bounds: min > max");
        } else if (lo && hi) {
          problem_.variables.hold_gear = {static_cast<int>(*lo), static_cast<int>(*hi)};
        }
      } else if (const std::optional<long long> x = io::read_integer(*g, at, problems_, gears)) {
        problem_.variables.hold_gear = {static_cast<int>(*x), static_cast<int>(*x)};
      }
    }
    from = continuous_variable(r, "from_toe_m", io::Range::ge(0), 0.0);
    if (from) from->name = "hold_from_toe_m";
    r.finish();
  }

  void check_gear_bounds(const json& node, const std::optional<IntegerVariable>& lowest,
                         const std::optional<IntegerVariable>& highest,
                         const std::optional<IntegerVariable>& start) {
    if (lowest && highest && lowest->lo > highest->hi) {
      problems_.add(
          "/variables/highest_gear",
          node.contains("highest_gear") ? &node["highest_gear"] : nullptr,
          "contradictory bounds: the highest gear can never reach the lowest gear's minimum (" +
              std::to_string(lowest->lo) + ")");
    }
    if (start && lowest && highest && node.contains("start_gear") &&
        node["start_gear"] != "lowest" && (start->hi < lowest->lo || start->lo > highest->hi)) {
      problems_.add("/variables/start_gear", &node["start_gear"],
                    "contradictory bounds: no start gear lies in [lowest_gear, highest_gear]");
    }
  }

  void read_constraints(const json* node) {
    if (node == nullptr) return;
    io::ObjectReader r(*node, "/constraints", problems_);
    Constraints& c = problem_.constraints;
    c.min_shift_gap_rpm = r.number_or("min_shift_gap_rpm", 0.0, io::Range::ge(0));
    c.no_hunting = r.boolean_or("no_hunting", true);
    c.hunting_margin_rpm = r.number_or("hunting_margin_rpm", 0.0, io::Range::ge(0));
    r.finish();
  }

  void read_objective(const json* objective, const json* ranking) {
    double total = 0.0, smallest = 0.0;
    for (double w : weights_) {
      total += w;
      if (w > 0.0 && (smallest == 0.0 || w < smallest)) smallest = w;
    }
    const double fraction = total > 0.0 ? smallest / total : 1.0;
    Ranking& rk = problem_.ranking;
    rk.secondary_weight = 0.5 * fraction;
    rk.tie_tolerance = 0.5 * fraction;  // equal weighted counts (any change is >= fraction)
    if (objective != nullptr) {
      io::ObjectReader r(*objective, "/objective", problems_);
      if (r.find("secondary_weight") != nullptr) {
        if (const std::optional<double> e = r.number("secondary_weight", io::Range::ge(0))) {
          if (!(*e < fraction)) {
            r.problem("secondary_weight",
                      "must be < the smallest scenario weight fraction (" +
                          io::format_double(fraction) +
                          "), so that one more success always outweighs the secondary term");
          }
          rk.secondary_weight = *e;
        }
      }
      r.finish();
    }
    if (ranking == nullptr) return;
    io::ObjectReader r(*ranking, "/ranking", problems_);
    rk.tie_default = r.find("tie_tolerance") == nullptr;
    rk.tie_tolerance = r.number_or("tie_tolerance", rk.tie_tolerance, io::Range::closed(0, 1));
    rk.margin_tolerance_m_s =
        r.number_or("margin_tolerance_m_s", rk.margin_tolerance_m_s, io::Range::ge(0));
    rk.time_tolerance_s = r.number_or("time_tolerance_s", rk.time_tolerance_s, io::Range::ge(0));
    r.finish();
  }

  /// validation: {"replicates": R, "seed": S, "candidates": K}; uncertain scenario sets only.
  void read_validation(const json* node) {
    Validation& v = problem_.validation;
    const study::Design& d = problem_.scenario_design;
    v.enabled = d.kind == study::DesignKind::uncertain;
    v.replicates = d.replicates;
    v.seed = d.seed + 1;
    if (node == nullptr) return;
    io::ObjectReader r(*node, "/validation", problems_);
    if (!v.enabled) {
      problems_.add("/validation", node,
                    "a validation sample needs uncertain scenario factors (a scenario design "
                    "of type \"uncertain\"); without them the scenarios are the population");
      return;
    }
    v.replicates = r.integer_or("replicates", v.replicates, io::IntRange::closed(1, 1000000));
    v.seed = static_cast<std::uint64_t>(r.integer_or("seed", static_cast<long long>(v.seed),
                                                     io::IntRange::closed(0, 4294967295LL)));
    if (v.seed == d.seed) {
      r.problem("seed", "must differ from the scenario design's seed (" + std::to_string(d.seed) +
                            "): the validation sample must be independent of the training one");
    }
    v.candidates =
        static_cast<int>(r.integer_or("candidates", v.candidates, io::IntRange::closed(1, 100)));
    r.finish();
  }

  void read_algorithm(const json* node) {
    if (node == nullptr) return;
    io::ObjectReader r(*node, "/algorithm", problems_);
    Algorithm& a = problem_.algorithm;
    // choice_or reports any other name, so from_string only sees the table's own.
    a.global = detail::from_string<GlobalMethod>(
        r.choice_or("global", to_string(a.global), detail::names_of<GlobalMethod>()));
    a.local = detail::from_string<LocalMethod>(
        r.choice_or("local", to_string(a.local), detail::names_of<LocalMethod>()));
    a.max_evaluations =
        r.integer_or("max_evaluations", a.max_evaluations, io::IntRange::closed(1, 1000000));
    a.global_fraction =
        r.number_or("global_fraction", a.global_fraction, io::Range::open_closed(0, 1));
    a.xtol_rel = r.number_or("xtol_rel", a.xtol_rel, io::Range::gt(0));
    a.seed =
        static_cast<unsigned>(r.integer_or("seed", a.seed, io::IntRange::closed(0, 4294967295LL)));
    r.finish();
  }

  // ---- scenarios parsed with the baseline driver

  std::vector<Scenario> parse_scenarios(const study::Design& d,
                                        std::vector<io::ResolvedRun>& resolved,
                                        const std::vector<double>& weights) {
    std::vector<Scenario> out;
    for (std::size_t i = 0; i < resolved.size(); ++i) {
      io::ResolvedRun r = std::move(resolved[i]);
      r.doc["driver"] = problem_.baseline;
      r.origins.emplace_back("/driver", "baseline " + problem_.baseline_label);
      inputs_text_ += r.doc.dump();  // every preset inlined: the inputs' hash (Problem)
      inputs_text_ += '\n';
      const long id = static_cast<long>(i);
      try {
        Scenario s;
        s.id = id;
        s.levels = study::run_levels(d, id);
        s.inputs = io::parse_run(r);
        s.weight = i < weights.size() ? weights[i] : 1.0;
        out.push_back(std::move(s));
      } catch (const io::InputError& e) {
        for (io::InputProblem p : e.problems()) {
          p.rule = "scenario " + std::to_string(id) + ": " + p.rule;
          external_.push_back(std::move(p));
        }
      }
    }
    resolved.clear();
    return out;
  }

  /// The validation sample: the scenario design with the validation seed and size (every
  /// validation scenario weighs 1: weights are per training scenario).
  void expand_validation() {
    study::Design d = problem_.scenario_design;
    d.seed = problem_.validation.seed;
    d.replicates = problem_.validation.replicates;
    const long n = study::run_count(d);
    if (n > kMaxScenarios) {
      problems_.add("/validation/replicates", std::to_string(n) + " runs",
                    "at most " + std::to_string(kMaxScenarios) + " validation scenarios");
      return;
    }
    std::vector<io::ResolvedRun> runs;
    for (long id = 0; id < n; ++id) runs.push_back(study::expand_run(d, id));
    problem_.validation_scenarios = parse_scenarios(d, runs, {});
    problem_.validation_design = std::move(d);
  }

  /// Some gear combination must hold a feasible point (downshift below upshift, no hunting).
  void check_feasible_set() {
    if (!problems_.empty() || !external_.empty()) return;
    if (const long need = minimum_budget(problem_); problem_.algorithm.max_evaluations < need) {
      problems_.add("/algorithm/max_evaluations",
                    std::to_string(problem_.algorithm.max_evaluations),
                    "must be >= " + std::to_string(need) +
                        " (1 per gear combination with nothing to search, 2 per other one)");
    }
    if (gear_combinations(problem_).empty()) {
      problems_.add("/constraints", "",
                    "no gear combination of /variables has a point that satisfies the constraints "
                    "(downshift_rpm + min_shift_gap_rpm <= upshift_rpm and, with no_hunting, "
                    "downshift_rpm + hunting_margin_rpm <= upshift_rpm x the smallest ratio step)");
    }
  }

  fs::path file_;
  std::string label_;
  fs::path dir_;
  io::Problems problems_;
  std::vector<io::InputProblem> external_;
  Problem problem_;
  std::vector<io::ResolvedRun> resolved_;
  std::vector<Drivetrain> maps_;
  std::vector<double> weights_;
  std::string inputs_text_;  // the scenarios' resolved documents, for Problem::inputs_hash
  int min_gears_ = 1;
  bool scenarios_ok_ = false;
};

}  // namespace

Problem load_problem(const fs::path& file) { return Loader(file).load(); }

Problem load_problem(const nlohmann::json& doc, const fs::path& file) {
  return Loader(file).load(&doc);
}

}  // namespace egress::opt
