// Go/no-go maps (see egress/study/maps.hpp).
#include "egress/study/maps.hpp"

#include <algorithm>
#include <cstdio>

#include "egress/io/number.hpp"
#include "egress/study/csv.hpp"

namespace egress::study {

namespace {

int level_index(const std::string& level, std::vector<std::string>& levels,
                std::map<std::string, int>& index) {
  const auto [it, inserted] = index.emplace(level, static_cast<int>(levels.size()));
  if (inserted) levels.push_back(level);
  return it->second;
}

std::string sanitize(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '-' || c == '_';
    out += ok ? c : '_';
  }
  const std::size_t first = out.find_first_not_of('_');
  return first == std::string::npos ? std::string("factor") : out.substr(first);
}

/// Right-aligned in `width` characters; longer text cut, its last character shown as '~'.
std::string fit(const std::string& s, std::size_t width) {
  std::string out;
  if (s.size() > width) {
    out.assign(s, 0, width - 1);
    out.push_back('~');
  } else {
    out.assign(width - s.size(), ' ');
    out.append(s);
  }
  return out;
}

}  // namespace

void GoNoGoMap::add(const std::vector<std::string>& row, bool egressed, double egress_time_s) {
  const int a = level_index(row.at(static_cast<std::size_t>(spec_.index_a)), levels_a_, index_a_);
  const int b = level_index(row.at(static_cast<std::size_t>(spec_.index_b)), levels_b_, index_b_);
  Cell& cell = cells_[{a, b}];
  ++cell.runs;
  if (egressed) {
    ++cell.egressed;
    cell.egress_times.push_back(egress_time_s);
  }
}

std::string GoNoGoMap::file_stem() const {
  return sanitize(spec_.column_a) + "__" + sanitize(spec_.column_b);
}

std::string GoNoGoMap::cell_fraction(int a, int b) const {
  const auto it = cells_.find({a, b});
  if (it == cells_.end() || it->second.runs == 0) return "";
  return io::format_double(static_cast<double>(it->second.egressed) /
                           static_cast<double>(it->second.runs));
}

bool GoNoGoMap::median(int a, int b, double& value) const {
  const auto it = cells_.find({a, b});
  if (it == cells_.end() || it->second.egress_times.empty()) return false;
  std::vector<double> t = it->second.egress_times;
  std::sort(t.begin(), t.end());
  const std::size_t n = t.size();
  value = n % 2 == 1 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
  return true;
}

std::string GoNoGoMap::cell_median(int a, int b) const {
  double m = 0.0;
  return median(a, b, m) ? io::format_double(m) : std::string();
}

template <typename CellText>
std::string GoNoGoMap::pivot_csv(CellText text) const {
  std::string out;
  std::vector<std::string> fields{spec_.column_a + "\\" + spec_.column_b};
  fields.insert(fields.end(), levels_b_.begin(), levels_b_.end());
  append_record(out, fields);
  for (int a = 0; a < static_cast<int>(levels_a_.size()); ++a) {
    fields.assign(1, levels_a_[static_cast<std::size_t>(a)]);
    for (int b = 0; b < static_cast<int>(levels_b_.size()); ++b) fields.push_back(text(a, b));
    append_record(out, fields);
  }
  return out;
}

std::string GoNoGoMap::fraction_csv() const {
  return pivot_csv([this](int a, int b) { return cell_fraction(a, b); });
}

std::string GoNoGoMap::median_time_csv() const {
  return pivot_csv([this](int a, int b) { return cell_median(a, b); });
}

std::string GoNoGoMap::text_table() const {
  // Row labels up to 40 characters; columns 9 wide, headed by the level when it fits, else by
  // a key (b1, b2, ...) explained under the table.
  constexpr std::size_t kMaxFirst = 40, kCell = 9;
  std::size_t first = spec_.column_a.size();
  for (const std::string& l : levels_a_) first = std::max(first, l.size());
  first = std::min(first, kMaxFirst);
  bool keyed = false;
  for (const std::string& l : levels_b_) keyed = keyed || l.size() > kCell;
  std::string out;
  for (int block = 0; block < 2; ++block) {
    out += block == 0 ? "egress fraction" : "median egress time [s]";
    out += " by ";
    out += spec_.column_a;
    out += " (rows) x ";
    out += spec_.column_b;
    out += " (columns)\n";
    out += fit(spec_.column_a, first);
    for (std::size_t b = 0; b < levels_b_.size(); ++b) {
      out += ' ';
      std::string key(1, 'b');
      key += std::to_string(b + 1);
      out += fit(keyed ? key : levels_b_[b], kCell);
    }
    out += '\n';
    for (int a = 0; a < static_cast<int>(levels_a_.size()); ++a) {
      out += fit(levels_a_[static_cast<std::size_t>(a)], first);
      for (int b = 0; b < static_cast<int>(levels_b_.size()); ++b) {
        char buf[32] = "-";
        const auto it = cells_.find({a, b});
        if (it != cells_.end() && it->second.runs > 0) {
          if (block == 0) {
            std::snprintf(buf, sizeof buf, "%.2f",
                          double(it->second.egressed) / double(it->second.runs));
          } else if (double m = 0.0; median(a, b, m)) {
            std::snprintf(buf, sizeof buf, "%.2f", m);
          }
        }
        out += ' ';
        out += fit(buf, kCell);
      }
      out += '\n';
    }
  }
  if (keyed) {
    for (std::size_t b = 0; b < levels_b_.size(); ++b) {
      out += "  b";
      out += std::to_string(b + 1);
      out += " = ";
      out += levels_b_[b];
      out += '\n';
    }
  }
  return out;
}

}  // namespace egress::study
