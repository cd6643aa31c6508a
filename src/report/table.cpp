// CSV tables (RFC 4180, the study's reader) and JSON files of egress-report, and small
// statistics of their columns.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <stdexcept>

#include "common.hpp"
#include "study/csv.hpp"

namespace egress::report {

namespace fs = std::filesystem;

int Table::col(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

const std::string& Table::cell(std::size_t r, int c) const {
  static const std::string empty;
  if (c < 0 || r >= rows.size() || static_cast<std::size_t>(c) >= rows[r].size()) return empty;
  return rows[r][static_cast<std::size_t>(c)];
}

double Table::num(std::size_t r, int c) const {
  const std::string& s = cell(r, c);
  if (s.empty()) return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end != nullptr && *end == '\0' ? v : std::numeric_limits<double>::quiet_NaN();
}

Table read_table(const fs::path& path, int skip) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.generic_string());
  for (int i = 0; i < skip; ++i) {
    std::string ignored;
    std::getline(in, ignored);
  }
  study::CsvReader reader(in);
  Table t;
  std::vector<std::string> f;
  if (reader.next(f)) t.header = f;
  while (reader.next(f)) t.rows.push_back(f);
  t.torn = reader.torn();
  return t;
}

nlohmann::ordered_json read_json(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.generic_string());
  try {
    return nlohmann::ordered_json::parse(in);
  } catch (const nlohmann::ordered_json::parse_error& e) {
    throw std::runtime_error(path.generic_string() + ": malformed JSON: " + e.what());
  }
}

std::vector<std::string> levels(const Table& t, int c) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (seen.insert(t.cell(r, c)).second) out.push_back(t.cell(r, c));
  }
  return out;
}

bool numeric_column(const Table& t, int c) {
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (!std::isfinite(t.num(r, c))) return false;
  }
  return !t.rows.empty();
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace egress::report
