// Reading a list design's rows: inline, or from a CSV file (design_loader.hpp).
#include <sstream>

#include "design_loader.hpp"
#include "io/validate.hpp"
#include "study/csv.hpp"

namespace egress::study::detail {

/// A CSV cell: a JSON number if the whole cell is one, else the string.
json csv_value(const std::string& cell) {
  if (!cell.empty() && (cell.front() == '-' || (cell.front() >= '0' && cell.front() <= '9')) &&
      !std::isspace(static_cast<unsigned char>(cell.back()))) {
    json v = json::parse(cell, nullptr, /*allow_exceptions=*/false);
    if (!v.is_discarded() && v.is_number()) return v;
  }
  return cell;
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
        problems_.add(p.pointer, p.value,
                      "factor " + std::to_string(j) + " (" + drafts_[j].path_text + "): " + p.rule);
      }
    }
    design_.rows.push_back(std::move(values));
  }
}

namespace {

struct CsvRecord {
  std::size_t line = 0;
  std::vector<std::string> fields;
};

/// Every record of a user's CSV file (strict mode); "" or the error with its line.
std::string read_csv_records(const fs::path& path, std::vector<CsvRecord>& records) {
  std::istringstream in(read_file_bytes(path));
  CsvReader reader(in, 0, CsvReader::Mode::strict);
  try {
    for (CsvRecord r; reader.next(r.fields); r = {}) {
      r.line = reader.line();
      records.push_back(std::move(r));
    }
  } catch (const CsvError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

void Loader::read_csv(const fs::path& path) {
  const std::string label = file_label(path);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    problems_.add("/design/csv", value_text_of(path), "file not found: " + label);
    return;
  }
  std::vector<CsvRecord> records;
  const std::string error = read_csv_records(path, records);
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
      fail("line 1: no column for factor " + std::to_string(j) + " (" + design_.factors[j].column +
           ")");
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

}  // namespace egress::study::detail
