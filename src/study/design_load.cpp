// Reading a design file: the file, its base run, kind, list rows, zip groups, maps and the
// whole-design checks (design_loader.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "design_loader.hpp"
#include "io/number.hpp"
#include "io/validate.hpp"
#include "study/csv.hpp"
#include "study/progress.hpp"
#include "study/sampling.hpp"

namespace egress::study {

namespace detail {

namespace {

const std::vector<std::string> kKinds = {"full_factorial", "list",        "lhs",  "sobol",
                                         "uncertain",      "sensitivity", "limit"};

std::vector<std::string> keys_of(const json& object) {
  std::vector<std::string> keys;
  for (auto it = object.begin(); it != object.end(); ++it) keys.push_back(it.key());
  return keys;
}

}  // namespace

// ---------------------------------------------------------------- pointers

/// A factor path: a JSON Pointer, or the dotted form "bank.parametric.slope_deg".
std::optional<std::string> to_pointer(const std::string& path, std::string& error) {
  if (path.empty()) {
    error = "must not be empty";
    return std::nullopt;
  }
  if (path.front() == '/') {
    if (!io::pointer_tokens(path, error)) return std::nullopt;
    return path;
  }
  std::string pointer;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string token = path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (token.empty()) {
      error = R"(dotted path has an empty part (use a JSON Pointer "/..." for keys with dots))";
      return std::nullopt;
    }
    pointer = io::child_pointer(pointer, token);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return pointer;
}

/// The "path exists" rule: every parent exists; the target is an existing array element or a
/// key of an existing object (a missing key is checked later against the run format). Returns
/// "" if the path exists, else the reason. `key_missing` tells whether the last key is absent.
std::string check_path(const json& doc, const std::vector<std::string>& tokens, bool& key_missing) {
  key_missing = false;
  const json* node = &doc;
  std::string here;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string& t = tokens[i];
    const bool last = i + 1 == tokens.size();
    const std::string next = io::child_pointer(here, t);
    const std::string where = here.empty() ? "the run" : here;
    if (node->is_object()) {
      const auto it = node->find(t);
      if (it == node->end()) {
        if (last) {
          key_missing = true;
          return "";
        }
        return next + " does not exist in the resolved base run" +
               io::did_you_mean(t, keys_of(*node));
      }
      node = &*it;
    } else if (node->is_array()) {
      const std::optional<std::size_t> index = io::array_index(t);
      if (!index || *index >= node->size()) {
        return next + " does not exist in the resolved base run (" + where + " is an array of " +
               std::to_string(node->size()) + " elements)";
      }
      node = &(*node)[*index];
    } else {
      return next + " does not exist in the resolved base run (" + where + " is a " +
             node->type_name() + ")";
    }
    here = next;
  }
  return "";
}

/// True if a value put at this pointer can hold a file reference (a vehicle, bank, driver or
/// soil slot at or below it).
bool may_hold_reference(const std::vector<std::string>& t) {
  if (t.empty()) return true;
  if (t[0] == "vehicle" || t[0] == "driver") return t.size() == 1;
  if (t[0] != "bank") return false;
  if (t.size() == 1) return true;
  if (t[1] != "soil_zones") return false;
  return t.size() <= 3 || (t.size() == 4 && t[3] == "soil");
}

/// `doc` is the design; its problems are reported against file_ at prefix + their pointer.
Design Loader::load(const json& doc, std::string hash, const std::string& prefix) {
  design_.file = file_;
  design_.design_hash = std::move(hash);
  {
    io::ObjectReader top(doc, "", problems_);
    if (top.is_object()) read_top(top);
    top.finish();
  }
  if (!problems_.empty() || !external_.empty()) {
    std::vector<io::InputProblem> all = io::to_input_error(problems_, {{"", label_}}).problems();
    all.insert(all.end(), external_.begin(), external_.end());
    if (!prefix.empty()) {
      for (io::InputProblem& p : all) {
        if (p.file == label_) p.json_path = prefix + p.json_path;
      }
    }
    throw io::InputError(std::move(all));
  }
  return std::move(design_);
}

void Loader::read_top(io::ObjectReader& top) {
  if (std::optional<std::string> name = top.string("name")) {
    if (const std::string rule = output_name_rule(*name); !rule.empty()) top.problem("name", rule);
    design_.name = *name;
  }
  if (const json* base = top.require("base")) read_base(*base);
  if (const json* kind = top.find("design")) read_kind(*kind);
  if (const json* factors = top.array("factors", 1)) read_factors(*factors);
  if (limit_search_ && !limit_node_.is_null()) read_limit_factor(limit_node_);
  // Rows, zip groups and maps name factors: read them whenever there are factors, so that
  // their problems are reported with the factors' own.
  const bool have_factors = !design_.factors.empty();
  if (const json* design = top.find("design"); design && design->is_object() && have_factors &&
                                               kind_ok_ && design_.kind == DesignKind::list) {
    read_list(*design);
  }
  const json* zip = top.find("zip");
  if (zip != nullptr && have_factors) read_zip(*zip);
  if (const json* maps = top.find("maps"); maps && have_factors) read_maps(*maps);
  if (have_factors && factors_ok_ && problems_.empty() && external_.empty()) check_counts();
  // Every factor whose path is otherwise sound is checked, so that all bad paths show at once.
  if (have_factors && base_ok_) check_missing_keys();
}

void Loader::read_base(const json& base) {
  try {
    if (base.is_string()) {
      const fs::path path = dir_ / base.get<std::string>();
      std::error_code ec;
      if (!fs::exists(path, ec)) {
        problems_.add(
            "/base", &base,
            "file not found: " + file_label(path) + " (relative to the design file's folder)");
        return;
      }
      if (fs::equivalent(path, file_, ec)) {
        problems_.add("/base", &base, "names the design file itself (a circular reference)");
        return;
      }
      // Read here, so that a number out of the range of a double is named with its JSON path.
      design_.base = io::resolve_run_document(read_design_json(path, file_label(path)), path);
    } else if (base.is_object()) {
      design_.base = io::resolve_run_document(base, file_);
    } else {
      problems_.add(
          "/base", &base,
          std::string("must be a run file path or a run object (is ") + base.type_name() + ")");
      return;
    }
    base_ok_ = true;
  } catch (const nlohmann::json::out_of_range& e) {
    problems_.add(
        "/base", &base,
        std::string("a file the base run names holds a number out of the range of a double: ") +
            e.what());
  } catch (const io::InputError& e) {
    for (io::InputProblem p : e.problems()) {
      // An inline base: its pointers are inside the design file's /base.
      if (base.is_object() && p.file == label_) p.json_path = "/base" + p.json_path;
      external_.push_back(std::move(p));
    }
  }
}

void Loader::read_kind(const json& kind) {
  if (kind.is_string()) {
    const std::string k = kind.get<std::string>();
    if (k == "full_factorial") return;
    if (k != "full_factorial" && std::find(kKinds.begin(), kKinds.end(), k) != kKinds.end()) {
      problems_.add("/design", &kind,
                    "a " + k + R"( design is an object: {"type": ")" + k + "\", ...}");
    } else {
      problems_.add(
          "/design", &kind,
          R"(must be "full_factorial" or an object with "type")" + io::did_you_mean(k, kKinds));
    }
    kind_ok_ = false;
    return;
  }
  io::ObjectReader r(kind, "/design", problems_);
  if (!r.is_object()) {
    kind_ok_ = false;
    return;
  }
  const json* type = r.require("type");
  if (type == nullptr) {
    kind_ok_ = false;
    return;
  }
  const std::string t = type->is_string() ? type->get<std::string>() : "";
  if (t == "full_factorial") {
    design_.kind = DesignKind::full_factorial;
  } else if (t == "list") {
    design_.kind = DesignKind::list;
    r.allow("rows");
    r.allow("csv");
  } else if (t == "lhs" || t == "sobol") {
    design_.kind = t == "lhs" ? DesignKind::lhs : DesignKind::sobol;
    const long long max_n =
        t == "lhs" ? static_cast<long long>(kMaxRuns) : static_cast<long long>(kSobolMaxIndex);
    design_.samples = static_cast<long>(r.integer("n", io::IntRange::closed(1, max_n)).value_or(0));
    design_.seed = static_cast<std::uint64_t>(
        r.integer_or("seed", 0, io::IntRange::closed(0, std::numeric_limits<long long>::max())));
  } else if (t == "uncertain") {
    design_.kind = DesignKind::uncertain;
    design_.replicates = static_cast<long>(
        r.integer("replicates", io::IntRange::closed(1, kSobolMaxIndex - 1)).value_or(0));
    const std::string sampling = r.string_or("sampling", "sobol");
    if (sampling == "lhs") {
      design_.sampler = UncertainSampler::lhs;
    } else if (sampling == "random") {
      design_.sampler = UncertainSampler::random;
    } else if (sampling != "sobol") {
      r.problem("sampling", R"(must be "sobol", "lhs" or "random")");
    }
    design_.scramblings = static_cast<long>(
        r.integer_or("scramblings", 1, io::IntRange::closed(1, kSobolMaxIndex - 1)));
    if (design_.scramblings > 1 && design_.sampler == UncertainSampler::random)
      r.problem("scramblings",
                "random samples are independent draws already: scramblings must be 1 (their "
                "interval is Wilson's, docs/study.md)");
    if (design_.replicates > 0 && design_.replicates % design_.scramblings != 0)
      r.problem("scramblings", "must divide replicates (" + std::to_string(design_.replicates) +
                                   "): each scrambling is replicates / scramblings points");
    design_.seed = static_cast<std::uint64_t>(
        r.integer_or("seed", 1, io::IntRange::closed(0, std::numeric_limits<long long>::max())));
  } else if (t == "sensitivity") {
    read_sensitivity_kind(r);
  } else if (t == "limit") {
    read_limit_kind(r);
  } else {
    std::string rule =
        R"(must be one of "full_factorial", "list", "lhs", "sobol", "uncertain", "sensitivity", "limit")";
    if (type->is_string()) rule += io::did_you_mean(t, kKinds);
    problems_.add("/design/type", type, rule);
    kind_ok_ = false;
  }
}

void Loader::read_sensitivity_kind(io::ObjectReader& r) {
  design_.kind = DesignKind::sensitivity;
  design_.samples =
      static_cast<long>(r.integer("n", io::IntRange::closed(2, 1L << 31)).value_or(0));
  design_.seed = static_cast<std::uint64_t>(
      r.integer_or("seed", 1, io::IntRange::closed(0, std::numeric_limits<long long>::max())));
  static const std::vector<std::string> outputs = {"egressed", "egress_time_s", "final_x_m",
                                                   "max_slip"};
  SensitivitySpec& s = design_.sensitivity;
  const char* rule =
      R"(must be one of "egressed", "egress_time_s", "final_x_m", "max_slip", or {"limit": {...}} (the critical value of a limit search per Saltelli point))";
  if (const json* o = r.find("output"); o != nullptr && o->is_object()) {
    // {"limit": {"factor", "scan_count", "tolerance", "success", "direction"}}: the critical
    // value of a limit search per Saltelli point (docs/study.md).
    s.output = "limit";
    io::ObjectReader out(*o, "/design/output", problems_);
    if (const json* l = out.require("limit")) {
      io::ObjectReader lr(*l, "/design/output/limit", problems_);
      if (lr.is_object()) {
        limit_prefix_ = "/design/output/limit";
        read_limit_params(lr);
      } else {
        kind_ok_ = false;
      }
    } else {
      kind_ok_ = false;
    }
  } else if (o != nullptr && !o->is_string()) {
    r.problem("output", rule);
    kind_ok_ = false;
  } else {
    s.output = r.string_or("output", "egressed");
    if (std::find(outputs.begin(), outputs.end(), s.output) == outputs.end()) {
      r.problem("output", rule + io::did_you_mean(s.output, outputs));
    }
  }
  s.bootstrap = static_cast<int>(r.integer_or("bootstrap", 1000, io::IntRange::closed(0, 100000)));
  s.confidence = r.number_or("confidence", 0.95, io::Range::open(0.0, 1.0));
}

void Loader::read_limit_kind(io::ObjectReader& r) {
  design_.kind = DesignKind::limit;
  read_limit_params(r);
}

void Loader::read_limit_params(io::ObjectReader& r) {
  limit_search_ = true;
  LimitSpec& l = design_.limit;
  if (const json* f = r.require("factor")) limit_node_ = *f;
  l.scan_count = static_cast<int>(r.integer_or("scan_count", 8, io::IntRange::closed(2, 10000)));
  l.tolerance = r.number("tolerance", io::Range::gt(0.0)).value_or(0.0);
  if (const json* success = r.find("success")) {
    l.success.clear();
    if (!success->is_array() || success->empty()) {
      r.problem("success", "must be a non-empty array of outcome names");
    } else {
      for (std::size_t k = 0; k < success->size(); ++k) {
        const json& o = (*success)[k];
        const std::string name = o.is_string() ? o.get<std::string>() : "";
        const std::vector<std::string> all(outcome_names().begin(), outcome_names().end());
        if (outcome_index(name) < 0) {
          problems_.add(io::child_pointer(limit_prefix_ + "/success", k), &o,
                        "is not an outcome" + io::did_you_mean(name, all));
        } else {
          l.success.push_back(name);
        }
      }
    }
  }
  const std::string direction = r.string_or("direction", "success_to_failure");
  if (direction != "success_to_failure" && direction != "failure_to_success") {
    r.problem("direction", R"(must be "success_to_failure" or "failure_to_success")");
  }
  l.success_to_failure = direction != "failure_to_success";
}

void Loader::check_counts() {
  build_groups();
  switch (design_.kind) {
    case DesignKind::full_factorial: {
      long total = 1;
      for (const std::vector<int>& group : design_.groups) {
        const auto size = static_cast<long>(design_.factors[group[0]].levels.size());
        if (total > kMaxRuns / size) {
          problems_.add("/factors", "", "the full factorial has more than 2^62 runs");
          return;
        }
        total *= size;
      }
      break;
    }
    case DesignKind::list:
      break;
    case DesignKind::lhs:
      break;
    case DesignKind::uncertain:
    case DesignKind::sensitivity:
    case DesignKind::limit:
      check_counts_new_kinds();
      break;
    case DesignKind::sobol:
      if (static_cast<int>(design_.factors.size()) > kSobolDimensions) {
        problems_.add("/factors", "",
                      "a sobol design takes at most " + std::to_string(kSobolDimensions) +
                          " factors (has " + std::to_string(design_.factors.size()) + ")");
      }
      if (design_.seed == 0 && static_cast<std::uint64_t>(design_.samples) > kSobolMaxIndex - 1) {
        problems_.add("/design/n", "", "an unscrambled sobol design takes at most 2^32 - 2 runs");
      }
      break;
  }
}

/// The uncertain, sensitivity and limit designs' own counts and limits.
void Loader::check_counts_new_kinds() {
  int sampled = 0;
  for (const Factor& f : design_.factors) sampled += f.continuous ? 1 : 0;
  const auto capped_product = [&](long a, long b, const char* what) {
    if (b != 0 && a > kMaxRuns / b) {
      problems_.add("/factors", "", std::string("the ") + what + " has more than 2^62 runs");
      return false;
    }
    return true;
  };
  long combos = 1;
  for (const std::vector<int>& group : design_.groups) {
    const auto size = static_cast<long>(design_.factors[group[0]].levels.size());
    if (!capped_product(combos, size, "design")) return;
    combos *= size;
  }
  if (design_.kind == DesignKind::uncertain) {
    if (sampled == 0) {
      problems_.add(
          "/factors", "",
          R"(an uncertain design needs at least one factor with "distribution" or "bounds")");
    } else if (design_.sampler == UncertainSampler::sobol && sampled > kSobolDimensions) {
      problems_.add("/factors", "",
                    "sobol sampling takes at most " + std::to_string(kSobolDimensions) +
                        " uncertain factors (has " + std::to_string(sampled) + ")");
    }
    capped_product(combos, design_.replicates, "uncertain design");
  } else if (design_.kind == DesignKind::sensitivity) {
    check_sensitivity();
  } else if (design_.limit.grid_points > 0) {
    capped_product(combos, design_.limit.grid_points, "limit search");
  }
}

void Loader::check_sensitivity() {
  // A critical-value output's limit factor is the last factor, not a Saltelli dimension.
  const int k = static_cast<int>(design_.factors.size()) - (limit_search_ ? 1 : 0);
  if (k < 2) {
    problems_.add("/factors", "",
                  "a sensitivity design needs at least 2 uncertain factors (has " +
                      std::to_string(k) + (k == 1 ? ": " + design_.factors[0].column : "") + ")");
  } else if (2 * k > kSobolDimensions) {
    problems_.add("/factors", "",
                  "a sensitivity design takes at most " + std::to_string(kSobolDimensions / 2) +
                      " factors (has " + std::to_string(k) + ")");
  }
  if (limit_search_ && design_.limit.grid_points > 0 && k >= 2) {
    // The run id space: N (k + 2) Saltelli points, each a limit search's combination.
    const long points = design_.samples * (k + 2);
    if (points > kMaxRuns / design_.limit.grid_points) {
      problems_.add(limit_prefix_ + "/tolerance", "",
                    "N (k + 2) Saltelli points x the limit grid of " +
                        std::to_string(design_.limit.grid_points) +
                        " points exceed 2^62 run ids: a coarser tolerance or a smaller N");
    }
  }
  if (design_.sensitivity.output != "egress_time_s") return;
  for (const Factor& f : design_.factors) {
    if (f.pointer == "/simulation/time_limit_s") {
      problems_.add("/design/output", "",
                    "egress_time_s is censored at the time limit: /simulation/time_limit_s "
                    "cannot be a factor");
    }
  }
  try {
    design_.sensitivity.time_limit_s = io::parse_run(design_.base).numerics.time_limit;
  } catch (const std::exception&) {
    // the base's problems are reported with the runs'
  }
}

/// A factor whose last key is absent from the base: the key must be one the run format
/// knows (an optional key). Checked by setting a sample level and validating the base: an
/// "unknown key" at the factor's pointer is an error naming the factor.
void Loader::check_missing_keys() {
  for (std::size_t j = 0; j < design_.factors.size(); ++j) {
    const Factor& f = design_.factors[j];
    bool key_missing = false;
    std::string error;
    const std::optional<std::vector<std::string>> tokens = io::pointer_tokens(f.pointer, error);
    if (!tokens || !check_path(design_.base.doc, *tokens, key_missing).empty() || !key_missing) {
      continue;
    }
    json sample = f.uncertain    ? json(f.distribution.quantile(0.5))
                  : f.continuous ? json(f.lower)
                                 : json(0);
    if (!f.levels.empty()) sample = f.levels[0];
    if (!design_.rows.empty()) sample = design_.rows[0][j];
    io::ResolvedRun scratch = design_.base;
    try {
      io::apply_value(scratch, f.pointer, sample, dir_);
      (void)io::parse_run(scratch);
    } catch (const io::InputError& e) {
      for (const io::InputProblem& p : e.problems()) {
        if (p.file == io::kOverrideOrigin && p.json_path == f.pointer &&
            p.rule.rfind("unknown key", 0) == 0) {
          const bool limit = limit_search_ && j + 1 == design_.factors.size();
          problems_.add(
              limit ? limit_prefix_ + "/factor/path" : io::child_pointer("/factors", j) + "/path",
              io::value_text(json(drafts_[j].path_text)),
              "factor " + std::to_string(j) + " (" + drafts_[j].path_text + "): " + f.pointer +
                  " does not exist in the resolved base run and is not an "
                  "optional key: " +
                  p.rule);
        }
      }
    }
  }
}

}  // namespace detail

Design load_design(const std::filesystem::path& file) { return detail::Loader(file).load(); }

Design load_design(const nlohmann::json& doc, const std::filesystem::path& file,
                   const std::string& pointer_prefix) {
  return detail::Loader(file).load(doc, fnv1a_hex(doc.dump()), pointer_prefix);
}

}  // namespace egress::study
