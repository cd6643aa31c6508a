// Reading, validating and expanding a design of experiments (docs/study.md, "Design file").
#include "egress/study/design.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include "egress/io/number.hpp"
#include "egress/study/sampling.hpp"
#include "egress/study/support.hpp"

namespace egress::study {

namespace fs = std::filesystem;
using nlohmann::json;

static_assert(sizeof(long) == 8, "run ids are 64-bit longs");

namespace {

/// Largest number of runs of a design (run ids stay far from overflow in any arithmetic).
constexpr long kMaxRuns = long{1} << 62;
/// Largest number of levels of one factor (levels are held in memory).
constexpr long long kMaxLevels = 1000000;
/// A range includes `to` when (to - from) / step is within this relative distance of an integer.
constexpr double kRangeTolerance = 1e-9;

const std::vector<std::string> kKinds = {"full_factorial", "list", "lhs", "sobol"};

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

std::vector<std::string> keys_of(const json& object) {
  std::vector<std::string> keys;
  for (auto it = object.begin(); it != object.end(); ++it) keys.push_back(it.key());
  return keys;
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

// ---------------------------------------------------------------- CSV (RFC 4180)

struct CsvRecord {
  std::size_t line = 0;  ///< line of the record's first character (1-based)
  std::vector<std::string> fields;
};

/// Parses RFC 4180 text (LF or CRLF line ends, optional UTF-8 BOM, empty lines skipped).
/// Returns "" or the error with its line.
std::string parse_csv(const std::string& text, std::vector<CsvRecord>& records) {
  std::size_t i = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  std::size_t line = 1;
  const std::size_t n = text.size();
  auto at_line_end = [&](std::size_t k) {
    return k < n && (text[k] == '\n' || (text[k] == '\r' && k + 1 < n && text[k + 1] == '\n'));
  };
  auto skip_line_end = [&](std::size_t& k) {
    k += text[k] == '\r' ? 2 : 1;
    ++line;
  };
  while (i < n) {
    if (at_line_end(i)) {
      skip_line_end(i);
      continue;
    }
    CsvRecord record;
    record.line = line;
    while (true) {
      std::string field;
      if (i < n && text[i] == '"') {
        const std::size_t open_line = line;
        ++i;
        while (true) {
          if (i >= n) return "line " + std::to_string(open_line) + ": unterminated quoted field";
          if (text[i] == '"') {
            if (i + 1 < n && text[i + 1] == '"') {
              field += '"';
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          if (text[i] == '\n') ++line;
          field += text[i++];
        }
        if (i < n && text[i] != ',' && !at_line_end(i)) {
          return "line " + std::to_string(line) + ": text after a closing quote";
        }
      } else {
        while (i < n && text[i] != ',' && !at_line_end(i)) {
          if (text[i] == '"') {
            return "line " + std::to_string(line) +
                   R"(: a quote in an unquoted field (quote the field and double the quote))";
          }
          field += text[i++];
        }
      }
      record.fields.push_back(std::move(field));
      if (i < n && text[i] == ',') {
        ++i;
        continue;
      }
      if (i < n) skip_line_end(i);
      break;
    }
    records.push_back(std::move(record));
  }
  return "";
}

/// A CSV cell: a JSON number if the whole cell is one, else the string.
json csv_value(const std::string& cell) {
  if (!cell.empty() && (cell.front() == '-' || (cell.front() >= '0' && cell.front() <= '9')) &&
      !std::isspace(static_cast<unsigned char>(cell.back()))) {
    json v = json::parse(cell, nullptr, /*allow_exceptions=*/false);
    if (!v.is_discarded() && v.is_number()) return v;
  }
  return cell;
}

// ---------------------------------------------------------------- loader

/// A factor while loading: the parts of Factor plus what validation needs.
struct FactorDraft {
  std::string path_text;
  std::optional<std::vector<std::string>> tokens;
  bool has_name = false;
  bool path_ok = false;  ///< the path exists in the resolved base run
  bool ok = false;       ///< no problem at all in the factor
};

class Loader {
 public:
  explicit Loader(const fs::path& file)
      : file_(file), label_(file_label(file)), dir_(file.parent_path()) {}

  Design load() {
    const json doc = io::read_json_file(file_, label_);
    return load(doc, fnv1a_hex(read_file_bytes(file_)), "");
  }

  /// `doc` is the design; its problems are reported against file_ at prefix + their pointer.
  Design load(const json& doc, std::string hash, const std::string& prefix) {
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

 private:
  void read_top(io::ObjectReader& top) {
    if (std::optional<std::string> name = top.string("name")) {
      if (const std::string rule = output_name_rule(*name); !rule.empty()) top.problem("name", rule);
      design_.name = *name;
    }
    if (const json* base = top.require("base")) read_base(*base);
    if (const json* kind = top.find("design")) read_kind(*kind);
    if (const json* factors = top.array("factors", 1)) read_factors(*factors);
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
    if (have_factors && factors_ok_ && problems_.empty() && external_.empty()) {
      check_counts();
      check_missing_keys();
    }
  }

  // ---- base

  void read_base(const json& base) {
    try {
      if (base.is_string()) {
        design_.base = io::resolve_run_file(dir_ / base.get<std::string>());
      } else if (base.is_object()) {
        design_.base = io::resolve_run_document(base, file_);
      } else {
        problems_.add(
            "/base", &base,
            std::string("must be a run file path or a run object (is ") + base.type_name() + ")");
        return;
      }
      base_ok_ = true;
    } catch (const io::InputError& e) {
      for (io::InputProblem p : e.problems()) {
        // An inline base: its pointers are inside the design file's /base.
        if (base.is_object() && p.file == label_) p.json_path = "/base" + p.json_path;
        external_.push_back(std::move(p));
      }
    }
  }

  // ---- design kind

  void read_kind(const json& kind) {
    if (kind.is_string()) {
      const std::string k = kind.get<std::string>();
      if (k == "full_factorial") return;
      if (k == "list" || k == "lhs" || k == "sobol") {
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
      design_.samples =
          static_cast<long>(r.integer("n", io::IntRange::closed(1, max_n)).value_or(0));
      design_.seed = static_cast<std::uint64_t>(
          r.integer_or("seed", 0, io::IntRange::closed(0, std::numeric_limits<long long>::max())));
    } else {
      std::string rule = R"(must be one of "full_factorial", "list", "lhs", "sobol")";
      if (type->is_string()) rule += io::did_you_mean(t, kKinds);
      problems_.add("/design/type", type, rule);
      kind_ok_ = false;
    }
  }

  // ---- factors

  void read_factors(const json& factors) {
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

  void read_factor(const json& node, std::size_t i, Factor& f, io::Problems& problems) {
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

  void check_factor_path(io::ObjectReader& r, const Factor& f, std::size_t i,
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

  void read_levels(io::ObjectReader& r, Factor& f, io::Problems& problems) {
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

  void read_bounds(const json& v, const std::string& vp, Factor& f, io::Problems& problems) {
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

  void read_values(const json& v, const std::string& vp, Factor& f, io::Problems& problems) {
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

  void read_range(const json& v, const std::string& vp, Factor& f, io::Problems& problems) {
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

  void read_linspace(const json& v, const std::string& vp, Factor& f, io::Problems& problems) {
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
  json inline_level(const std::string& pointer, const json& value, const std::string& where,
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

  // ---- list rows

  void read_list(const json& design) {
    const json* rows = design.contains("rows") ? &design["rows"] : nullptr;
    const json* csv = design.contains("csv") ? &design["csv"] : nullptr;
    if ((rows == nullptr) == (csv == nullptr)) {
      problems_.add("/design", "", R"(a list design needs exactly one of "rows" or "csv")");
      return;
    }
    if (rows != nullptr) {
      read_rows(*rows);
    } else if (!csv->is_string()) {
      problems_.add("/design/csv", csv, "must be a CSV file path (relative to the design file)");
    } else {
      read_csv(dir_ / csv->get<std::string>());
    }
  }

  void read_rows(const json& rows) {
    const std::size_t n = design_.factors.size();
    if (!rows.is_array() || rows.empty()) {
      problems_.add("/design/rows", &rows, "must be a non-empty array of rows");
      return;
    }
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const std::string rp = io::child_pointer("/design/rows", r);
      const json& row = rows[r];
      if (!row.is_array() || row.size() != n) {
        problems_.add(rp, &row,
                      "must be an array of " + std::to_string(n) +
                          " values, one per factor in the order of \"factors\"");
        continue;
      }
      std::vector<json> values;
      for (std::size_t j = 0; j < n; ++j) {
        io::Problems local;
        path_ok_ = drafts_[j].path_ok;
        values.push_back(
            inline_level(design_.factors[j].pointer, row[j], io::child_pointer(rp, j), local));
        for (const io::DocProblem& p : local.items()) {
          problems_.add(
              p.pointer, p.value,
              "factor " + std::to_string(j) + " (" + drafts_[j].path_text + "): " + p.rule);
        }
      }
      design_.rows.push_back(std::move(values));
    }
  }

  void read_csv(const fs::path& path) {
    const std::string label = file_label(path);
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      problems_.add("/design/csv", value_text_of(path), "file not found: " + label);
      return;
    }
    std::vector<CsvRecord> records;
    const std::string error = parse_csv(read_file_bytes(path), records);
    bool ok = true;
    auto fail = [&](std::string rule) {
      external_.push_back({label, "", "", std::move(rule)});
      ok = false;
    };
    if (!error.empty()) {
      fail("malformed CSV at " + error);
      return;
    }
    if (records.size() < 2) {
      fail("needs a header row of factor names or paths and at least one row of values");
      return;
    }
    // Header: each column names a factor (its name, its path or its pointer), each factor once.
    const std::size_t n = design_.factors.size();
    std::vector<int> factor_of(records[0].fields.size(), -1);
    std::vector<int> column_of(n, -1);
    for (std::size_t c = 0; c < records[0].fields.size(); ++c) {
      const std::string& h = records[0].fields[c];
      const int j = find_factor(h);
      if (j < 0) {
        fail("line 1, column " + std::to_string(c + 1) + ": \"" + h + "\" is not a factor" +
             factor_hint(h));
      } else if (column_of[j] >= 0) {
        fail("line 1, column " + std::to_string(c + 1) + ": factor " + std::to_string(j) +
             " is already column " + std::to_string(column_of[j] + 1));
      } else {
        factor_of[c] = j;
        column_of[j] = static_cast<int>(c);
      }
    }
    for (std::size_t j = 0; j < n; ++j) {
      if (column_of[j] < 0) {
        fail("line 1: no column for factor " + std::to_string(j) + " (" +
             design_.factors[j].column + ")");
      }
    }
    if (!ok) return;
    for (std::size_t r = 1; r < records.size(); ++r) {
      const CsvRecord& rec = records[r];
      const std::string at = "line " + std::to_string(rec.line);
      if (rec.fields.size() != factor_of.size()) {
        fail(at + ": " + std::to_string(rec.fields.size()) + " fields, the header has " +
             std::to_string(factor_of.size()));
        continue;
      }
      std::vector<json> values(n);
      for (std::size_t j = 0; j < n; ++j) {
        const std::string& cell = rec.fields[column_of[j]];
        const std::string where = at + ", column " + std::to_string(column_of[j] + 1);
        if (cell.empty()) {
          fail(where + ": empty cell for factor " + std::to_string(j));
          continue;
        }
        io::Problems local;
        path_ok_ = drafts_[j].path_ok;
        values[j] = inline_level(design_.factors[j].pointer, csv_value(cell), "", local);
        for (const io::DocProblem& p : local.items()) fail(where + ": " + p.rule);
      }
      design_.rows.push_back(std::move(values));
    }
  }

  static std::string value_text_of(const fs::path& path) {
    return io::value_text(json(path.generic_string()));
  }

  // ---- factor references (zip, maps, CSV header)

  /// Index of the factor a reference names: its column name, its path as written, or its
  /// pointer (a dotted reference is converted); -1 if none.
  int find_factor(const std::string& ref) const {
    if (ref.empty()) return -1;
    for (std::size_t j = 0; j < design_.factors.size(); ++j) {
      if (design_.factors[j].column == ref || drafts_[j].path_text == ref ||
          design_.factors[j].pointer == ref) {
        return static_cast<int>(j);
      }
    }
    std::string error;
    if (const std::optional<std::string> pointer = to_pointer(ref, error)) {
      for (std::size_t j = 0; j < design_.factors.size(); ++j) {
        if (design_.factors[j].pointer == *pointer) return static_cast<int>(j);
      }
    }
    return -1;
  }

  /// `; did you mean "x"?` or `; factors: a, b, ...` after a reference that names no factor.
  std::string factor_hint(const std::string& ref) const {
    std::string hint = io::did_you_mean(ref, factor_names());
    const std::string list = "; valid keys: ";
    if (hint.rfind(list, 0) == 0) hint = "; factors: " + hint.substr(list.size());
    return hint;
  }

  std::vector<std::string> factor_names() const {
    std::vector<std::string> names;
    for (const Factor& f : design_.factors) names.push_back(f.column);
    return names;
  }

  /// Reads a factor reference at `pointer`; -1 (with a problem) if it names no factor.
  int read_ref(const json& ref, const std::string& pointer) {
    if (!ref.is_string()) {
      problems_.add(pointer, &ref, "must be a factor name or path (a string)");
      return -1;
    }
    const int j = find_factor(ref.get<std::string>());
    if (j < 0) {
      problems_.add(pointer, &ref,
                    "is not a factor's name or path" + factor_hint(ref.get<std::string>()));
    }
    return j;
  }

  // ---- zip groups

  void read_zip(const json& zip) {
    if (design_.kind != DesignKind::full_factorial) {
      problems_.add("/zip", &zip, "zip groups are for full_factorial designs only");
      return;
    }
    if (!zip.is_array()) {
      problems_.add("/zip", &zip, "must be an array of groups (arrays of factor names or paths)");
      return;
    }
    const std::size_t n = design_.factors.size();
    std::vector<int> group_of(n, -1);
    for (std::size_t g = 0; g < zip.size(); ++g) {
      const std::string gp = io::child_pointer("/zip", g);
      const json& group = zip[g];
      if (!group.is_array() || group.size() < 2) {
        problems_.add(gp, &group, "must be an array of at least 2 factor names or paths");
        continue;
      }
      std::vector<int> members;
      for (std::size_t k = 0; k < group.size(); ++k) {
        const std::string mp = io::child_pointer(gp, k);
        const int j = read_ref(group[k], mp);
        if (j < 0) continue;
        if (group_of[j] >= 0) {
          problems_.add(mp, &group[k],
                        "factor " + std::to_string(j) + " (" + design_.factors[j].column +
                            ") is already in zip group " + std::to_string(group_of[j]));
          continue;
        }
        group_of[j] = static_cast<int>(g);
        members.push_back(j);
      }
      for (int j : members) {
        if (!drafts_[j].ok || !drafts_[members[0]].ok) continue;  // levels not read
        const Factor& first = design_.factors[members[0]];
        const Factor& f = design_.factors[j];
        if (f.levels.size() != first.levels.size()) {
          problems_.add(gp, &group,
                        "factors of a zip group need equal level counts: factor " +
                            std::to_string(members[0]) + " (" + first.column + ") has " +
                            std::to_string(first.levels.size()) + ", factor " + std::to_string(j) +
                            " (" + f.column + ") has " + std::to_string(f.levels.size()));
          break;
        }
      }
      zip_groups_.push_back(std::move(members));
    }
    // Groups in the order of their first factor; every other factor is a group of its own.
    zip_group_of_ = group_of;
  }

  void build_groups() {
    const std::size_t n = design_.factors.size();
    std::vector<bool> done(zip_groups_.size(), false);
    for (std::size_t j = 0; j < n; ++j) {
      const int g = zip_group_of_.empty() ? -1 : zip_group_of_[j];
      if (g < 0) {
        design_.groups.push_back({static_cast<int>(j)});
      } else if (!done[g]) {
        std::vector<int> members = zip_groups_[g];
        std::sort(members.begin(), members.end());
        design_.groups.push_back(std::move(members));
        done[g] = true;
      }
    }
  }

  // ---- maps

  void read_maps(const json& maps) {
    if (!maps.is_array()) {
      problems_.add("/maps", &maps, "must be an array of [factor, factor] pairs");
      return;
    }
    for (std::size_t m = 0; m < maps.size(); ++m) {
      const std::string mp = io::child_pointer("/maps", m);
      const json& pair = maps[m];
      if (!pair.is_array() || pair.size() != 2) {
        problems_.add(mp, &pair, "must be a pair [factor, factor] of names or paths");
        continue;
      }
      const int a = read_ref(pair[0], io::child_pointer(mp, 0));
      const int b = read_ref(pair[1], io::child_pointer(mp, 1));
      if (a < 0 || b < 0) continue;
      if (a == b) {
        problems_.add(mp, &pair, "must name two different factors");
        continue;
      }
      design_.maps.emplace_back(a, b);
    }
  }

  // ---- whole-design checks

  void check_counts() {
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

  /// A factor whose last key is absent from the base: the key must be one the run format
  /// knows (an optional key). Checked by setting a sample level and validating the base: an
  /// "unknown key" at the factor's pointer is an error naming the factor.
  void check_missing_keys() {
    for (std::size_t j = 0; j < design_.factors.size(); ++j) {
      const Factor& f = design_.factors[j];
      bool key_missing = false;
      std::string error;
      const std::optional<std::vector<std::string>> tokens = io::pointer_tokens(f.pointer, error);
      if (!tokens || !check_path(design_.base.doc, *tokens, key_missing).empty() || !key_missing) {
        continue;
      }
      json sample = f.continuous ? json(f.lower) : json(0);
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
            problems_.add(io::child_pointer("/factors", j) + "/path",
                          io::value_text(json(drafts_[j].path_text)),
                          "factor " + std::to_string(j) + " (" + drafts_[j].path_text +
                              "): " + f.pointer +
                              " does not exist in the resolved base run and is not an "
                              "optional key: " +
                              p.rule);
          }
        }
      }
    }
  }

  fs::path file_;
  std::string label_;
  fs::path dir_;
  io::Problems problems_;                   ///< problems in the design file (its pointers)
  std::vector<io::InputProblem> external_;  ///< problems in other files (base, CSV)
  Design design_;
  std::vector<FactorDraft> drafts_;
  std::vector<std::vector<int>> zip_groups_;
  std::vector<int> zip_group_of_;
  std::map<std::string, json> inlined_;  ///< pointer + level text -> inlined level
  bool base_ok_ = false;
  bool path_ok_ = false;  ///< the pointer of the factor being read (or of every factor) exists
  bool kind_ok_ = true;
  bool factors_ok_ = true;
};

/// A factor's value at coordinate x in [0, 1): continuous, or a level chosen uniformly.
json sampled_value(const Factor& f, double x) {
  if (f.continuous) return std::min(f.upper, f.lower + x * (f.upper - f.lower));
  const auto count = static_cast<double>(f.levels.size());
  const auto k = std::min(f.levels.size() - 1, static_cast<std::size_t>(x * count));
  return f.levels[k];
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

Design load_design(const fs::path& file) { return Loader(file).load(); }

Design load_design(const json& doc, const fs::path& file, const std::string& pointer_prefix) {
  return Loader(file).load(doc, fnv1a_hex(doc.dump()), pointer_prefix);
}

long run_count(const Design& d) {
  switch (d.kind) {
    case DesignKind::full_factorial: {
      long total = 1;
      for (const std::vector<int>& group : d.groups) {
        const auto size = static_cast<long>(d.factors[group[0]].levels.size());
        if (size == 0) return 0;
        total = total > kMaxRuns / size ? kMaxRuns : total * size;
      }
      return d.groups.empty() ? 0 : total;
    }
    case DesignKind::list:
      return static_cast<long>(d.rows.size());
    case DesignKind::lhs:
    case DesignKind::sobol:
      return d.samples;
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
    case DesignKind::full_factorial: {
      long rest = run_id;  // mixed radix, the last group the fastest digit
      for (std::size_t g = d.groups.size(); g-- > 0;) {
        const auto size = static_cast<long>(d.factors[d.groups[g][0]].levels.size());
        const auto digit = static_cast<std::size_t>(rest % size);
        rest /= size;
        for (int j : d.groups[g]) out[j] = d.factors[j].levels[digit];
      }
      break;
    }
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
  }
  return out;
}

io::ResolvedRun expand_run(const Design& d, long run_id) {
  const std::vector<json> levels = run_levels(d, run_id);
  io::ResolvedRun run = d.base;
  const fs::path dir = d.file.parent_path();
  for (std::size_t j = 0; j < d.factors.size(); ++j) {
    io::apply_value(run, d.factors[j].pointer, levels[j], dir);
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
  return h.hex();
}

std::string fnv1a_hex(std::string_view bytes) {
  Fnv1a h;
  h.add(bytes);
  return h.hex();
}

}  // namespace egress::study
