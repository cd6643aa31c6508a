// Expanding a design of experiments run by run, and its hashes (docs/study.md, "Designs",
// "Hashes"). Reading and validating a design file: design_load.cpp.
#include "egress/study/design.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "io/validate.hpp"
#include "study/estimators.hpp"
#include "study/sampling.hpp"
#include "study/support.hpp"

namespace egress::study {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

static_assert(sizeof(long) == 8, "run ids are 64-bit longs");

namespace {

/// Largest number of runs of a design (run ids stay far from overflow in any arithmetic).
constexpr long kMaxRuns = long{1} << 62;

/// A factor's value at coordinate x in [0, 1): from its distribution (inverse CDF), uniform in
/// its bounds, or a level chosen uniformly.
json sampled_value(const Factor& f, double x) {
  if (f.uncertain) return f.distribution.quantile(x);
  if (f.continuous) return std::min(f.upper, f.lower + x * (f.upper - f.lower));
  const auto count = static_cast<double>(f.levels.size());
  const auto k = std::min(f.levels.size() - 1, static_cast<std::size_t>(x * count));
  return f.levels[k];
}

/// Combination c of the level factors (full factorial over the groups, mixed radix with the
/// last group the fastest digit) into `out`.
void combination_levels(const Design& d, long c, std::vector<json>& out) {
  long rest = c;
  for (std::size_t g = d.groups.size(); g-- > 0;) {
    const auto size = static_cast<long>(d.factors[d.groups[g][0]].levels.size());
    const auto digit = static_cast<std::size_t>(rest % size);
    rest /= size;
    for (int j : d.groups[g]) out[j] = d.factors[j].levels[digit];
  }
}

/// The limit factor's value at grid point q.
double limit_value(const LimitSpec& l, long q) {
  const long last = l.grid_points - 1;
  if (q == last) return l.to;
  return l.from + (l.to - l.from) * static_cast<double>(q) / static_cast<double>(last);
}

/// Incremental FNV-1a 64.
struct Fnv1a {
  std::uint64_t h = 0xCBF29CE484222325ull;
  void add(std::string_view bytes) {
    for (const char c : bytes) {
      h ^= static_cast<unsigned char>(c);
      h *= 0x100000001B3ull;
    }
  }
  std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
  }
};

}  // namespace

const char* kind_name(DesignKind k) {
  switch (k) {
    case DesignKind::full_factorial:
      return "full_factorial";
    case DesignKind::list:
      return "list";
    case DesignKind::lhs:
      return "lhs";
    case DesignKind::sobol:
      return "sobol";
    case DesignKind::uncertain:
      return "uncertain";
    case DesignKind::sensitivity:
      return "sensitivity";
    case DesignKind::limit:
      return "limit";
  }
  return "?";
}

bool is_sampled(const Design& d, std::size_t j) {
  switch (d.kind) {
    case DesignKind::lhs:
    case DesignKind::sobol:
    case DesignKind::sensitivity:
      return true;
    case DesignKind::uncertain:
      return d.factors[j].continuous;
    default:
      return false;
  }
}

bool is_limit_search(const Design& d) {
  return d.kind == DesignKind::limit ||
         (d.kind == DesignKind::sensitivity && d.sensitivity.output == "limit");
}

int saltelli_factor_count(const Design& d) {
  return static_cast<int>(d.factors.size()) - (is_limit_search(d) ? 1 : 0);
}

long combination_count(const Design& d) {
  if (d.kind == DesignKind::sensitivity) {
    return is_limit_search(d) ? d.samples * (saltelli_factor_count(d) + 2) : 1;
  }
  long total = 1;
  for (const std::vector<int>& group : d.groups) {
    const auto size = static_cast<long>(d.factors[group[0]].levels.size());
    if (size == 0) return 0;
    total = total > kMaxRuns / size ? kMaxRuns : total * size;
  }
  return total;
}

long run_count(const Design& d) {
  const auto capped = [](long a, long b) { return b != 0 && a > kMaxRuns / b ? kMaxRuns : a * b; };
  switch (d.kind) {
    case DesignKind::full_factorial:
      return d.groups.empty() ? 0 : combination_count(d);
    case DesignKind::list:
      return static_cast<long>(d.rows.size());
    case DesignKind::lhs:
    case DesignKind::sobol:
      return d.samples;
    case DesignKind::uncertain:
      return capped(combination_count(d), d.replicates);
    case DesignKind::sensitivity: {
      const long points = capped(d.samples, static_cast<long>(saltelli_factor_count(d)) + 2);
      return is_limit_search(d) ? capped(points, d.limit.grid_points) : points;
    }
    case DesignKind::limit:
      return capped(combination_count(d), d.limit.grid_points);
  }
  return 0;
}

std::vector<json> run_levels(const Design& d, long run_id) {
  if (run_id < 0 || run_id >= run_count(d)) {
    throw std::out_of_range("run id " + std::to_string(run_id) + " is outside [0, " +
                            std::to_string(run_count(d)) + ")");
  }
  const std::size_t n = d.factors.size();
  std::vector<json> out(n);
  switch (d.kind) {
    case DesignKind::full_factorial:
      combination_levels(d, run_id, out);
      break;
    case DesignKind::list:
      out = d.rows[static_cast<std::size_t>(run_id)];
      break;
    case DesignKind::lhs:
      for (std::size_t j = 0; j < n; ++j) {
        const double x =
            lhs_coordinate(d.seed, static_cast<int>(j), static_cast<std::uint64_t>(run_id),
                           static_cast<std::uint64_t>(d.samples));
        out[j] = sampled_value(d.factors[j], x);
      }
      break;
    case DesignKind::sobol: {
      // Unscrambled, point 0 is the corner (0, ..., 0) and is skipped; scrambled, the shift
      // moves it, and keeping it keeps the first 2^k runs a net (docs/study.md).
      const auto index = static_cast<std::uint64_t>(run_id) + (d.seed == 0 ? 1 : 0);
      for (std::size_t j = 0; j < n; ++j) {
        out[j] = sampled_value(d.factors[j], sobol_coordinate(d.seed, static_cast<int>(j), index));
      }
      break;
    }
    case DesignKind::uncertain: {
      // Replicate r of every combination takes the same sample point (common random numbers).
      combination_levels(d, run_id / d.replicates, out);
      const long r = run_id % d.replicates;
      int dim = 0;
      for (std::size_t j = 0; j < n; ++j) {
        if (!d.factors[j].continuous) continue;
        out[j] = sampled_value(d.factors[j], sample_coordinate(d, dim, r));
        ++dim;
      }
      break;
    }
    case DesignKind::sensitivity: {
      // A critical-value output: the Saltelli point is the limit search's combination.
      const bool limit = is_limit_search(d);
      const long k = saltelli_factor_count(d);
      const long point = limit ? run_id / d.limit.grid_points : run_id;
      const std::vector<double> u = saltelli_point(d.seed, static_cast<int>(k), point / (k + 2),
                                                   static_cast<int>(point % (k + 2)));
      for (std::size_t j = 0; j < static_cast<std::size_t>(k); ++j)
        out[j] = sampled_value(d.factors[j], u[j]);
      if (limit) out[n - 1] = limit_value(d.limit, run_id % d.limit.grid_points);
      break;
    }
    case DesignKind::limit:
      combination_levels(d, run_id / d.limit.grid_points, out);
      out[n - 1] = limit_value(d.limit, run_id % d.limit.grid_points);
      break;
  }
  return out;
}

nlohmann::ordered_json design_summary(const Design& d) {
  nlohmann::ordered_json s;
  s["kind"] = kind_name(d.kind);
  s["runs"] = run_count(d);
  const bool seeded = d.kind == DesignKind::lhs || d.kind == DesignKind::sobol ||
                      d.kind == DesignKind::uncertain || d.kind == DesignKind::sensitivity;
  if (seeded) s["seed"] = d.seed;
  const auto name_of = [&](const char* key) {
    const nlohmann::json& doc = d.base.doc;
    if (doc.contains(key) && doc[key].is_object() && doc[key].contains("name") &&
        doc[key]["name"].is_string())
      return doc[key]["name"].get<std::string>();
    return std::string();
  };
  s["vehicle"] = name_of("vehicle");
  s["driver"] = name_of("driver");
  if (d.kind == DesignKind::uncertain) {
    s["samples_per_combination"] = d.replicates;
    s["sampling"] = d.sampler == UncertainSampler::lhs      ? "lhs"
                    : d.sampler == UncertainSampler::random ? "random"
                                                            : "sobol";
    s["scramblings"] = d.scramblings;
  }
  if (d.kind == DesignKind::lhs || d.kind == DesignKind::sobol || d.kind == DesignKind::sensitivity)
    s["n"] = d.samples;
  if (d.kind == DesignKind::sensitivity) {
    s["output"] = is_limit_search(d) ? "critical " + d.factors.back().column : d.sensitivity.output;
  }
  nlohmann::ordered_json factors = nlohmann::ordered_json::array();
  for (std::size_t j = 0; j < d.factors.size(); ++j) {
    const Factor& f = d.factors[j];
    nlohmann::ordered_json x;
    x["name"] = f.column;
    x["path"] = f.pointer;
    const bool limit = is_limit_search(d) && j + 1 == d.factors.size();
    if (limit) {
      x["limit"] = {{"from", d.limit.from}, {"to", d.limit.to}, {"tolerance", d.limit.tolerance}};
    } else if (f.uncertain) {
      const Distribution& u = f.distribution;
      nlohmann::ordered_json dist;
      dist["type"] = Distribution::type_name(u.type);
      if (u.type == Distribution::Type::uniform) {
        dist["bounds"] = {u.lower, u.upper};
      } else {
        dist["mean"] = u.mean;
        dist["sd"] = u.sd;
        if (u.truncated) dist["truncate"] = {u.lower, u.upper};
      }
      x["distribution"] = dist;
    } else if (f.continuous) {
      x["bounds"] = {f.lower, f.upper};
    } else {
      nlohmann::ordered_json levels = nlohmann::ordered_json::array();
      for (std::size_t k = 0; k < f.levels.size() && k < 12; ++k) {
        const nlohmann::json& v = f.levels[k];
        // An object level (a soil, a vehicle) by its name where it has one.
        const nlohmann::json& shown = v.is_object() && v.contains("name") ? v["name"] : v;
        levels.push_back(nlohmann::ordered_json::parse(shown.dump()));
      }
      x["levels"] = levels;
      x["level_count"] = f.levels.size();
    }
    factors.push_back(x);
  }
  s["factors"] = factors;
  return s;
}

double sample_coordinate(const Design& d, int dimension, long sample) {
  const auto i = static_cast<std::uint64_t>(sample);
  if (d.sampler == UncertainSampler::random) {
    const std::uint64_t key = mix64(d.seed ^ mix64(0x9E3779B97F4A7C15ull * (dimension + 1ull)));
    return unit_interval(mix64(key ^ mix64(i)));
  }
  const long per = d.replicates / d.scramblings;
  if (d.scramblings <= 1) {  // the single set, as before scramblings
    return d.sampler == UncertainSampler::lhs
               ? lhs_coordinate(d.seed, dimension, i, static_cast<std::uint64_t>(d.replicates))
               : sobol_coordinate(d.seed, dimension, i + (d.seed == 0 ? 1 : 0));
  }
  // Scrambling s: its own seed (never 0, which would leave the Sobol' points unscrambled).
  const auto s = static_cast<std::uint64_t>(sample / per);
  const std::uint64_t seed_s = mix64(d.seed ^ mix64(s + 1)) | 1u;
  const auto k = static_cast<std::uint64_t>(sample % per);
  return d.sampler == UncertainSampler::lhs
             ? lhs_coordinate(seed_s, dimension, k, static_cast<std::uint64_t>(per))
             : sobol_coordinate(seed_s, dimension, k);
}

io::ResolvedRun expand_run(const Design& d, long run_id) {
  const std::vector<json> levels = run_levels(d, run_id);
  io::ResolvedRun run = d.base;
  const fs::path dir = d.file.parent_path();
  for (std::size_t j = 0; j < d.factors.size(); ++j) {
    const std::string& pointer = d.factors[j].pointer;
    io::apply_value(run, pointer, levels[j], dir);
    // The value came from the design, not from a command line: problems and warnings about it
    // name the design file and the factor ("grid.json: factor /bank/water_level_m: value 3:
    // ..."), inside its value as a file's are inside the file.
    for (auto& [prefix, origin] : run.origins) {
      if (prefix == pointer && origin == io::kOverrideOrigin) {
        origin = d.file.generic_string() + ": factor " + pointer;
      }
    }
  }
  run.doc["name"] = d.name + "/" + std::to_string(run_id);
  return run;
}

std::string expanded_hash(const Design& d) {
  Fnv1a h;
  // The factors' pointers and the resolved base, then every run's levels in run_id order: a
  // change of a preset file under the base changes the hash too.
  json pointers = json::array();
  for (const Factor& f : d.factors) pointers.push_back(f.pointer);
  h.add(pointers.dump());
  h.add("\n");
  h.add(d.base.doc.dump());
  h.add("\n");
  const long n = run_count(d);
  for (long id = 0; id < n; ++id) {
    h.add(json(run_levels(d, id)).dump());
    h.add("\n");
  }
  // What the analysis counts as success or how it censors changes the results, not the runs.
  if (const ordered_json spec = analysis_spec(d); !spec.is_null()) h.add(spec.dump());
  return h.hex();
}

std::string fnv1a_hex(std::string_view bytes) {
  Fnv1a h;
  h.add(bytes);
  return h.hex();
}

ordered_json analysis_spec(const Design& d) {
  ordered_json s;
  std::vector<std::string> ordinary;
  for (std::size_t j = 0; j < d.factors.size(); ++j) {
    if (!is_sampled(d, j) && !(d.kind == DesignKind::limit && j + 1 == d.factors.size())) {
      ordinary.push_back(d.factors[j].column);
    }
  }
  const auto limit_keys = [&](ordered_json& x) {
    x["column"] = d.factors.back().column;
    x["grid_points"] = d.limit.grid_points;
    x["bisections"] = d.limit.bisections;
    x["from"] = d.limit.from;
    x["to"] = d.limit.to;
    x["scan_count"] = d.limit.scan_count;
    x["tolerance"] = d.limit.tolerance;
    x["success"] = d.limit.success;
    x["direction"] = d.limit.success_to_failure ? "success_to_failure" : "failure_to_success";
  };
  switch (d.kind) {
    case DesignKind::limit:
      s["type"] = "limit";
      s["column"] = d.factors.back().column;
      s["factor_columns"] = ordinary;
      limit_keys(s);
      break;
    case DesignKind::uncertain:
      s["type"] = "probability";
      s["factor_columns"] = ordinary;
      s["replicates"] = d.replicates;
      s["sampling"] = d.sampler == UncertainSampler::lhs      ? "lhs"
                      : d.sampler == UncertainSampler::random ? "random"
                                                              : "sobol";
      s["scramblings"] = d.scramblings;
      break;
    case DesignKind::sensitivity: {
      s["type"] = "sensitivity";
      std::vector<std::string> columns;
      for (int j = 0; j < saltelli_factor_count(d); ++j)
        columns.push_back(d.factors[static_cast<std::size_t>(j)].column);
      s["factor_columns"] = columns;
      s["n"] = d.samples;
      s["output"] = d.sensitivity.output;
      if (is_limit_search(d)) {
        // The critical value per Saltelli point (limits.csv, one row per point).
        ordered_json l;
        limit_keys(l);
        s["limit"] = l;
      }
      if (d.sensitivity.output == "egress_time_s") s["time_limit_s"] = d.sensitivity.time_limit_s;
      s["bootstrap"] = d.sensitivity.bootstrap;
      s["confidence"] = d.sensitivity.confidence;
      s["seed"] = d.seed;
      break;
    }
    default:
      break;
  }
  return s;
}

}  // namespace egress::study
