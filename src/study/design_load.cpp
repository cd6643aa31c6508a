// Reading a design file: the file, its base run, kind, list rows, zip groups, maps and the
// whole-design checks (design_loader.hpp).
#include "design_loader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "egress/io/number.hpp"
#include "egress/study/csv.hpp"
#include "egress/study/sampling.hpp"

namespace egress::study {

namespace detail {

namespace {

const std::vector<std::string> kKinds = {"full_factorial", "list", "lhs", "sobol", "uncertain",
                                         "sensitivity", "limit"};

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

/// A CSV cell: a JSON number if the whole cell is one, else the string.
json csv_value(const std::string& cell) {
  if (!cell.empty() && (cell.front() == '-' || (cell.front() >= '0' && cell.front() <= '9')) &&
      !std::isspace(static_cast<unsigned char>(cell.back()))) {
    json v = json::parse(cell, nullptr, /*allow_exceptions=*/false);
    if (!v.is_discarded() && v.is_number()) return v;
  }
  return cell;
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

void Loader::read_base(const json& base) {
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

void Loader::read_kind(const json& kind) {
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

void Loader::read_list(const json& design) {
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

void Loader::read_rows(const json& rows) {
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

void Loader::read_csv(const fs::path& path) {
  const std::string label = file_label(path);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    problems_.add("/design/csv", value_text_of(path), "file not found: " + label);
    return;
  }
  struct CsvRecord {
    std::size_t line = 0;
    std::vector<std::string> fields;
  };
  std::vector<CsvRecord> records;
  std::string error;
  {
    std::istringstream in(read_file_bytes(path));
    CsvReader reader(in, 0, CsvReader::Mode::strict);
    try {
      for (CsvRecord r; reader.next(r.fields); r = {}) {
        r.line = reader.line();
        records.push_back(std::move(r));
      }
    } catch (const CsvError& e) {
      error = e.what();
    }
  }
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

std::string Loader::value_text_of(const fs::path& path) {
  return io::value_text(json(path.generic_string()));
}

/// Index of the factor a reference names: its column name, its path as written, or its
/// pointer (a dotted reference is converted); -1 if none.
int Loader::find_factor(const std::string& ref) const {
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
std::string Loader::factor_hint(const std::string& ref) const {
  std::string hint = io::did_you_mean(ref, factor_names());
  const std::string list = "; valid keys: ";
  if (hint.rfind(list, 0) == 0) hint = "; factors: " + hint.substr(list.size());
  return hint;
}

std::vector<std::string> Loader::factor_names() const {
  std::vector<std::string> names;
  for (const Factor& f : design_.factors) names.push_back(f.column);
  return names;
}

/// Reads a factor reference at `pointer`; -1 (with a problem) if it names no factor.
int Loader::read_ref(const json& ref, const std::string& pointer) {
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

void Loader::read_zip(const json& zip) {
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

void Loader::build_groups() {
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

void Loader::read_maps(const json& maps) {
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
void Loader::check_missing_keys() {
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

}  // namespace detail

Design load_design(const std::filesystem::path& file) { return detail::Loader(file).load(); }

Design load_design(const nlohmann::json& doc, const std::filesystem::path& file, const std::string& pointer_prefix) {
  return detail::Loader(file).load(doc, fnv1a_hex(doc.dump()), pointer_prefix);
}

}  // namespace egress::study
