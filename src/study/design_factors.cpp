// Reading a design's factors: paths, levels (values, range, linspace), bounds, distributions
// and the limit factor (design_loader.hpp).
#include "design_loader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "egress/io/number.hpp"
#include "egress/study/csv.hpp"
#include "egress/study/sampling.hpp"

namespace egress::study::detail {

void Loader::read_factors(const json& factors) {
  drafts_.resize(factors.size());
  for (std::size_t i = 0; i < factors.size(); ++i) {
    // Each factor's problems are collected apart, to name the factor in every rule.
    io::Problems local;
    Factor f;
    read_factor(factors[i], i, f, local);
    const std::string who =
        "factor " + std::to_string(i) +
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
  const char* keys[] = {"values", "range", "linspace", "bounds"};
  std::vector<std::string> present;
  for (const char* k : keys) {
    if (r.find(k) != nullptr) present.emplace_back(k);
  }
  const DesignKind kind = design_.kind;
  if (!kind_ok_) return;
  if (kind == DesignKind::list) {
    for (const std::string& k : present) {
      r.problem(k, "a list design takes its values from design.rows or design.csv; remove \"" +
                       k + "\"");
    }
    return;
  }
  const bool sampled = kind == DesignKind::lhs || kind == DesignKind::sobol;
  const std::string choices = sampled ? R"("bounds", "values", "range" or "linspace")"
                                      : R"("values", "range" or "linspace")";
  if (present.empty()) {
    r.problem_here("needs exactly one of " + choices +
                   (sampled ? " (lhs and sobol factors need \"bounds\": [lower, upper])" : ""));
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
  if (k == "bounds") {
    if (!sampled) {
      r.problem(k, R"(bounds are for lhs and sobol designs; use "range" or "linspace")");
      return;
    }
    read_bounds(v, vp, f, problems);
  } else if (k == "values") {
    read_values(v, vp, f, problems);
  } else if (k == "range") {
    read_range(v, vp, f, problems);
  } else {
    read_linspace(v, vp, f, problems);
  }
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
                        rr.find("to")->is_number_integer() &&
                        rr.find("step")->is_number_integer();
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

void Loader::read_linspace(const json& v, const std::string& vp, Factor& f, io::Problems& problems) {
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
  }
  json resolved = scratch.doc.at(json::json_pointer(pointer));
  inlined_.emplace(key, resolved);
  return resolved;
}

}  // namespace egress::study::detail
