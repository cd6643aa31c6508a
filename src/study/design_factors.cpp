// Reading a design's factors: paths, levels (values, range, linspace), bounds, distributions
// and the limit factor (design_loader.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "design_loader.hpp"
#include "io/number.hpp"
#include "io/validate.hpp"
#include "study/csv.hpp"
#include "study/sampling.hpp"

namespace egress::study::detail {

void Loader::read_factors(const json& factors) {
  drafts_.resize(factors.size());
  for (std::size_t i = 0; i < factors.size(); ++i) {
    // Each factor's problems are collected apart, to name the factor in every rule.
    io::Problems local;
    Factor f;
    read_factor(factors[i], i, f, local);
    const std::string who = "factor " + std::to_string(i) +
                            (drafts_[i].path_text.empty() ? "" : " (" + drafts_[i].path_text + ")");
    for (const io::DocProblem& p : local.items())
      problems_.add(p.pointer, p.value, who + ": " + p.rule);
    drafts_[i].ok = local.empty();
    if (!local.empty()) factors_ok_ = false;
    design_.factors.push_back(std::move(f));
  }
}

void Loader::read_factor(const json& node, std::size_t i, Factor& f, io::Problems& problems) {
  const std::string at = io::child_pointer("/factors", i);
  io::ObjectReader r(node, at, problems);
  if (!r.is_object()) return;
  FactorDraft& draft = drafts_[i];

  if (std::optional<std::string> path = r.string("path")) {
    draft.path_text = *path;
    std::string error;
    if (std::optional<std::string> pointer = to_pointer(*path, error)) {
      f.pointer = *pointer;
      draft.tokens = io::pointer_tokens(f.pointer, error);
    } else {
      r.problem("path", error);
    }
  }
  const std::size_t before = problems.size();
  if (draft.tokens) check_factor_path(r, f, i, *draft.tokens);
  path_ok_ = draft.tokens.has_value() && base_ok_ && problems.size() == before;
  draft.path_ok = path_ok_;

  if (const json* name = r.find("name")) {
    if (!name->is_string() || name->get<std::string>().empty()) {
      r.problem("name", "must be a non-empty string (the factor's column)");
    } else {
      f.column = name->get<std::string>();
      draft.has_name = true;
    }
  }
  if (!draft.has_name) f.column = f.pointer;
  if (f.column == "run_id") r.problem("name", R"("run_id" is the run id's column)");
  for (std::size_t k = 0; k < i && !f.column.empty(); ++k) {
    if (design_.factors[k].column == f.column) {
      r.problem(draft.has_name ? "name" : "path",
                "same column \"" + f.column + "\" as factor " + std::to_string(k));
    }
  }
  read_levels(r, f, problems);
}

void Loader::check_factor_path(io::ObjectReader& r, const Factor& f, std::size_t i,
                               const std::vector<std::string>& tokens) {
  if (tokens.size() == 1 && tokens[0] == "name") {
    r.problem("path", "the run name is set by the study (\"<design name>/<run id>\")");
    return;
  }
  if (!tokens.empty() && tokens.back() == "-") {
    r.problem("path", R"(must name an existing array element or object key ("-" appends))");
    return;
  }
  for (std::size_t k = 0; k < i; ++k) {
    if (!design_.factors[k].pointer.empty() && design_.factors[k].pointer == f.pointer) {
      r.problem("path", "same path as factor " + std::to_string(k));
      return;
    }
  }
  if (!base_ok_) return;
  bool key_missing = false;
  const std::string reason = check_path(design_.base.doc, tokens, key_missing);
  if (!reason.empty()) r.problem("path", reason);
}

void Loader::read_levels(io::ObjectReader& r, Factor& f, io::Problems& problems) {
  const char* keys[] = {"values", "range", "linspace", "bounds", "distribution"};
  std::vector<std::string> present;
  for (const char* k : keys) {
    if (r.find(k) != nullptr) present.emplace_back(k);
  }
  const DesignKind kind = design_.kind;
  if (!kind_ok_) return;
  if (kind == DesignKind::list) {
    for (const std::string& k : present) {
      r.problem(
          k, "a list design takes its values from design.rows or design.csv; remove \"" + k + "\"");
    }
    return;
  }
  const bool sampled = kind == DesignKind::lhs || kind == DesignKind::sobol ||
                       kind == DesignKind::uncertain || kind == DesignKind::sensitivity;
  const std::string choices = kind == DesignKind::sensitivity ? R"("distribution" or "bounds")"
                              : sampled
                                  ? R"("values", "range", "linspace", "bounds" or "distribution")"
                                  : R"("values", "range" or "linspace")";
  if (present.empty()) {
    r.problem_here("needs exactly one of " + choices +
                   (kind == DesignKind::lhs || kind == DesignKind::sobol
                        ? " (lhs and sobol factors need \"bounds\": [lower, upper])"
                        : ""));
    return;
  }
  if (present.size() > 1) {
    r.problem(present[1], "needs exactly one of " + choices + ", not both \"" + present[0] +
                              "\" and \"" + present[1] + "\"");
    return;
  }
  const std::string& k = present[0];
  const json& v = *r.find(k);
  const std::string vp = r.pointer_to(k);
  const bool uncertain_key = k == "bounds" || k == "distribution";
  if (uncertain_key && !sampled) {
    r.problem(k, k +
                     " are for lhs, sobol, uncertain and sensitivity designs; use \"range\" or "
                     "\"linspace\"" +
                     (kind == DesignKind::limit ? " (the limit factor is /design/factor)" : ""));
    return;
  }
  if (!uncertain_key && kind == DesignKind::sensitivity) {
    r.problem(k,
              "a sensitivity design's factors are uncertain: give \"distribution\" or "
              "\"bounds\" instead of \"" +
                  k + "\"");
    return;
  }
  if (k == "bounds") {
    read_bounds(v, vp, f, problems);
  } else if (k == "distribution") {
    read_distribution(v, vp, f, problems);
  } else if (k == "values") {
    read_values(v, vp, f, problems);
  } else if (k == "range") {
    read_range(v, vp, f, problems);
  } else {
    read_linspace(v, vp, f, problems);
  }
}

void Loader::read_distribution(const json& v, const std::string& vp, Factor& f,
                               io::Problems& problems) {
  io::ObjectReader r(v, vp, problems);
  if (!r.is_object()) return;
  Distribution d;
  const std::optional<std::string> type = r.string("type");
  if (!type) return;
  if (*type == "uniform") {
    d.type = Distribution::Type::uniform;
    const std::optional<double> lo = r.number("lower"), hi = r.number("upper");
    if (!lo || !hi) return;
    d.lower = *lo;
    d.upper = *hi;
  } else if (*type == "normal" || *type == "lognormal") {
    d.type = *type == "normal" ? Distribution::Type::normal : Distribution::Type::lognormal;
    const std::optional<double> mean = r.number("mean");
    if (!mean) return;
    d.mean = *mean;
    const bool has_sd = r.find("sd") != nullptr, has_cv = r.find("cv") != nullptr;
    if (has_sd == has_cv) {
      r.problem_here(
          R"(needs exactly one of "sd" (standard deviation) or "cv" (coefficient of variation, sd / |mean|))");
      return;
    }
    if (has_sd) {
      d.sd = r.number("sd", io::Range::gt(0.0)).value_or(0.0);
    } else {
      d.sd = r.number("cv", io::Range::gt(0.0)).value_or(0.0) * std::fabs(d.mean);
    }
    if (!(d.sd > 0.0)) {
      if (has_cv && d.mean == 0.0) r.problem("cv", "a coefficient of variation needs mean != 0");
      return;
    }
    if (const json* t = r.find("truncate")) {
      const std::string tp = r.pointer_to("truncate");
      if (!t->is_array() || t->size() != 2) {
        problems.add(tp, t, "must be [lower, upper]");
        return;
      }
      const std::optional<double> lo = io::read_number((*t)[0], io::child_pointer(tp, 0), problems);
      const std::optional<double> hi = io::read_number((*t)[1], io::child_pointer(tp, 1), problems);
      if (!lo || !hi) return;
      d.truncated = true;
      d.lower = *lo;
      d.upper = *hi;
    }
  } else {
    r.problem("type", R"(must be "uniform", "normal" or "lognormal")" +
                          io::did_you_mean(*type, {"uniform", "normal", "lognormal"}));
    return;
  }
  if (const std::string rule = d.check(); !rule.empty()) {
    problems.add(
        vp, &v,
        "invalid " + std::string(Distribution::type_name(d.type)) + " distribution: " + rule);
    return;
  }
  f.continuous = true;
  f.uncertain = true;
  f.distribution = d;
  f.lower = d.quantile(0.0);
  f.upper = d.quantile(1.0 - 1e-16);
}

void Loader::read_limit_factor(const json& node) {
  io::Problems local;
  Factor f;
  io::ObjectReader r(node, limit_prefix_ + "/factor", local);
  if (r.is_object()) {
    std::string path_text;
    if (std::optional<std::string> path = r.string("path")) {
      path_text = *path;
      std::string error;
      if (std::optional<std::string> pointer = to_pointer(*path, error)) {
        f.pointer = *pointer;
        if (std::optional<std::vector<std::string>> tokens = io::pointer_tokens(f.pointer, error)) {
          for (std::size_t k = 0; k < design_.factors.size(); ++k) {
            if (design_.factors[k].pointer == f.pointer) {
              r.problem("path",
                        "is also ordinary factor " + std::to_string(k) +
                            ": the limit factor varies on its own; remove it from \"factors\"");
            }
          }
          bool key_missing = false;
          if (base_ok_) {
            if (const std::string reason = check_path(design_.base.doc, *tokens, key_missing);
                !reason.empty()) {
              r.problem("path", reason);
            }
          }
        }
      } else {
        r.problem("path", error);
      }
    }
    f.column = r.string_or("name", f.pointer);
    for (const Factor& o : design_.factors) {
      if (o.column == f.column)
        r.problem("name", "same column \"" + f.column + "\" as an ordinary factor");
    }
    const std::optional<double> from = r.number("from"), to = r.number("to");
    LimitSpec& l = design_.limit;
    if (from && to) {
      if (!(*from < *to)) {
        r.problem("to", "must be > from (" + io::format_double(*from) + ")");
      } else if (l.tolerance > 0.0) {
        l.from = *from;
        l.to = *to;
        const double spacing = (*to - *from) / static_cast<double>(l.scan_count - 1);
        l.bisections =
            std::max(0, static_cast<int>(std::ceil(std::log2(spacing / l.tolerance) - 1e-12)));
        if (l.bisections > 40) {
          problems_.add(limit_prefix_ + "/tolerance", "",
                        "is below 2^-40 of the scan spacing: too fine");
        } else {
          l.grid_points = static_cast<long>(l.scan_count - 1) * (long{1} << l.bisections) + 1;
        }
        f.continuous = true;
        f.lower = *from;
        f.upper = *to;
      }
    }
    r.finish();
    (void)path_text;
  }
  const std::string who = "limit factor" + (f.pointer.empty() ? "" : " (" + f.pointer + ")");
  for (const io::DocProblem& p : local.items())
    problems_.add(p.pointer, p.value, who + ": " + p.rule);
  if (!local.empty()) factors_ok_ = false;
  design_.factors.push_back(std::move(f));
  drafts_.emplace_back();
  drafts_.back().path_ok = local.empty();
  drafts_.back().ok = local.empty();
  drafts_.back().path_text = design_.factors.back().pointer;
}

void Loader::read_bounds(const json& v, const std::string& vp, Factor& f, io::Problems& problems) {
  if (!v.is_array() || v.size() != 2) {
    problems.add(vp, &v, "must be [lower, upper]");
    return;
  }
  const std::optional<double> lo = io::read_number(v[0], io::child_pointer(vp, 0), problems);
  const std::optional<double> hi = io::read_number(v[1], io::child_pointer(vp, 1), problems);
  if (!lo || !hi) return;
  if (!(*lo < *hi)) {
    problems.add(vp, &v, "lower must be < upper");
    return;
  }
  f.continuous = true;
  f.lower = *lo;
  f.upper = *hi;
}

void Loader::read_values(const json& v, const std::string& vp, Factor& f, io::Problems& problems) {
  if (!v.is_array() || v.empty()) {
    problems.add(vp, &v, "must be a non-empty array of levels");
    return;
  }
  if (static_cast<long long>(v.size()) > kMaxLevels) {
    problems.add(vp, "", "must have at most " + std::to_string(kMaxLevels) + " levels");
    return;
  }
  for (std::size_t k = 0; k < v.size(); ++k) {
    f.levels.push_back(inline_level(f.pointer, v[k], io::child_pointer(vp, k), problems));
  }
}

void Loader::read_range(const json& v, const std::string& vp, Factor& f, io::Problems& problems) {
  io::ObjectReader rr(v, vp, problems);
  if (!rr.is_object()) return;
  const std::optional<double> from = rr.number("from");
  const std::optional<double> to = rr.number("to");
  const std::optional<double> step = rr.number("step", io::Range::gt(0));
  if (!from || !to || !step) return;
  if (*to < *from) {
    rr.problem("to", "must be >= from (" + io::format_double(*from) + ")");
    return;
  }
  const double r = (*to - *from) / *step;
  const double count = std::floor(r + kRangeTolerance * std::max(1.0, r)) + 1.0;
  if (!(count <= static_cast<double>(kMaxLevels))) {
    rr.problem("step", "gives more than " + std::to_string(kMaxLevels) + " levels");
    return;
  }
  const bool integers = rr.find("from")->is_number_integer() &&
                        rr.find("to")->is_number_integer() && rr.find("step")->is_number_integer();
  const auto n = static_cast<long long>(count);
  for (long long k = 0; k < n; ++k) {
    if (integers) {
      f.levels.emplace_back(rr.find("from")->get<long long>() +
                            k * rr.find("step")->get<long long>());
    } else {
      double x = *from + static_cast<double>(k) * *step;  // no accumulated drift
      if (std::fabs(x - *to) <= kRangeTolerance * std::max(std::fabs(*to), *step)) x = *to;
      f.levels.emplace_back(x);
    }
  }
}

void Loader::read_linspace(const json& v, const std::string& vp, Factor& f,
                           io::Problems& problems) {
  io::ObjectReader rr(v, vp, problems);
  if (!rr.is_object()) return;
  const std::optional<double> from = rr.number("from");
  const std::optional<double> to = rr.number("to");
  const std::optional<long long> count = rr.integer("count", io::IntRange::closed(2, kMaxLevels));
  if (!from || !to || !count) return;
  for (long long k = 0; k < *count; ++k) {
    const double x = k + 1 == *count ? *to
                                     : *from + (*to - *from) * static_cast<double>(k) /
                                                   static_cast<double>(*count - 1);
    f.levels.emplace_back(x);
  }
}

/// A level put at `pointer`: file references in it are inlined (relative to the design
/// file), so that every level is self-contained. Problems are reported at `where`.
json Loader::inline_level(const std::string& pointer, const json& value, const std::string& where,
                          io::Problems& problems) {
  if (!path_ok_ || !(value.is_string() || value.is_structured())) return value;
  std::string error;
  const std::optional<std::vector<std::string>> tokens = io::pointer_tokens(pointer, error);
  if (!tokens || !may_hold_reference(*tokens)) return value;
  const std::string key = pointer + '\n' + value.dump();
  if (const auto it = inlined_.find(key); it != inlined_.end()) return it->second;
  io::ResolvedRun scratch = design_.base;
  try {
    io::apply_value(scratch, pointer, value, dir_);
  } catch (const io::InputError& e) {
    for (const io::InputProblem& p : e.problems()) problems.add(where, &value, p.rule);
    return value;
  } catch (const nlohmann::json::out_of_range& e) {
    problems.add(where, &value,
                 std::string("the file holds a number out of the range of a double: ") + e.what());
    return value;
  }
  json resolved = scratch.doc.at(json::json_pointer(pointer));
  inlined_.emplace(key, resolved);
  return resolved;
}

}  // namespace egress::study::detail
