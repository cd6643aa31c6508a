// Go/no-go maps (see study/maps.hpp).
#include "study/maps.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "io/number.hpp"
#include "study/csv.hpp"

namespace egress::study {

using nlohmann::ordered_json;

namespace {

/// A summary cell as a number (NaN if it is not one: such a row falls in no bin edge).
double number_of(const std::string& text) {
  double v = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  return r.ec == std::errc() ? v : std::numeric_limits<double>::quiet_NaN();
}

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

bool passes(const MapSpec& spec, const std::vector<std::string>& row) {
  for (const MapSpec::Where& w : spec.where) {
    const std::string& v = row.at(static_cast<std::size_t>(w.index));
    if (std::find(w.levels.begin(), w.levels.end(), v) == w.levels.end()) return false;
  }
  return true;
}

}  // namespace

ordered_json MapSpec::to_json() const {
  ordered_json j;
  j["a"] = column_a;
  j["b"] = column_b;
  if (bins_a > 0) j["bins_a"] = bins_a;
  if (bins_b > 0) j["bins_b"] = bins_b;
  if (!facet_column.empty()) j["facet"] = facet_column;
  if (!where.empty()) {
    ordered_json w = ordered_json::object();
    for (const Where& x : where) w[x.column] = x.levels;
    j["where"] = w;
  }
  return j;
}

MapSpec MapSpec::from_json(const ordered_json& j, const std::vector<std::string>& header) {
  const auto index = [&](const std::string& column) {
    const auto it = std::find(header.begin(), header.end(), column);
    if (it == header.end())
      throw std::runtime_error("map column " + column + " not in summary.csv");
    return static_cast<int>(it - header.begin());
  };
  MapSpec s;
  s.column_a = j.at("a").get<std::string>();
  s.column_b = j.at("b").get<std::string>();
  s.index_a = index(s.column_a);
  s.index_b = index(s.column_b);
  s.bins_a = j.value("bins_a", 0);
  s.bins_b = j.value("bins_b", 0);
  if (j.contains("facet")) {
    s.facet_column = j["facet"].get<std::string>();
    s.facet_index = index(s.facet_column);
  }
  if (j.contains("where")) {
    for (const auto& [column, levels] : j["where"].items()) {
      s.where.push_back({column, index(column), levels.get<std::vector<std::string>>()});
    }
  }
  return s;
}

void GoNoGoMap::add(const std::vector<std::string>& row, bool egressed, double egress_time_s) {
  if (!passes(spec_, row)) return;
  const std::string& a = row.at(static_cast<std::size_t>(spec_.index_a));
  const std::string& b = row.at(static_cast<std::size_t>(spec_.index_b));
  if (spec_.bins_a > 0 || spec_.bins_b > 0) {
    pending_.push_back({a, b, egressed, egress_time_s});
    return;
  }
  count(a, b, egressed, egress_time_s);
}

void GoNoGoMap::count(const std::string& a_text, const std::string& b_text, bool egressed,
                      double egress_time_s) {
  const int a = level_index(a_text, levels_a_, index_a_);
  const int b = level_index(b_text, levels_b_, index_b_);
  Cell& cell = cells_[{a, b}];
  ++cell.runs;
  if (egressed) {
    ++cell.egressed;
    cell.egress_times.push_back(egress_time_s);
  }
}

void GoNoGoMap::finish() {
  if (pending_.empty()) return;
  // Per binned axis: its edges, and its labels registered in ascending order first.
  const auto axis = [&](int bins, bool first, std::vector<std::string>& levels,
                        std::map<std::string, int>& index) {
    std::vector<double> edges;
    if (bins <= 0) return edges;
    std::vector<double> v;
    for (const Pending& p : pending_) v.push_back(number_of(first ? p.a : p.b));
    edges = quantile_edges(v, bins);
    for (std::size_t k = 0; k + 1 < edges.size(); ++k)
      level_index(bin_label(edges, k), levels, index);
    return edges;
  };
  const std::vector<double> ea = axis(spec_.bins_a, true, levels_a_, index_a_);
  const std::vector<double> eb = axis(spec_.bins_b, false, levels_b_, index_b_);
  const auto label = [](const std::vector<double>& edges, const std::string& text) {
    if (edges.empty()) return text;
    const double x = number_of(text);
    std::size_t k = static_cast<std::size_t>(
        std::upper_bound(edges.begin() + 1, edges.end() - 1, x) - (edges.begin() + 1));
    return bin_label(edges, k);
  };
  for (const Pending& p : pending_) count(label(ea, p.a), label(eb, p.b), p.egressed, p.t);
  pending_.clear();
}

std::string GoNoGoMap::file_stem() const {
  std::string stem = sanitize(spec_.column_a) + "__" + sanitize(spec_.column_b);
  if (has_facet_) stem += "__" + sanitize(spec_.facet_column) + "_" + sanitize(facet_level_);
  return stem;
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

std::string GoNoGoMap::runs_csv() const {
  return pivot_csv([this](int a, int b) {
    const auto it = cells_.find({a, b});
    return std::to_string(it == cells_.end() ? 0L : it->second.runs);
  });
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
    out += " (columns)";
    if (has_facet_) out += ", " + spec_.facet_column + " = " + facet_level_;
    for (const MapSpec::Where& w : spec_.where) {
      out += ", " + w.column + " in {";
      for (std::size_t k = 0; k < w.levels.size(); ++k) out += (k > 0 ? ", " : "") + w.levels[k];
      out += "}";
    }
    out += "\n";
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

MapSet::MapSet(const std::vector<MapSpec>& specs) : specs_(specs) {
  for (const MapSpec& s : specs) {
    auto e = std::make_unique<Entry>();
    e->spec = s;
    if (s.facet_index < 0) e->single = std::make_unique<GoNoGoMap>(s);
    entries_.push_back(std::move(e));
  }
}

void MapSet::add(const std::vector<std::string>& row, bool egressed, double egress_time_s) {
  for (auto& e : entries_) {
    if (e->single) {
      e->single->add(row, egressed, egress_time_s);
      continue;
    }
    const std::string& level = row.at(static_cast<std::size_t>(e->spec.facet_index));
    auto it = e->by_level.find(level);
    if (it == e->by_level.end()) {
      e->facet_levels.push_back(level);
      it = e->by_level.emplace(level, std::make_unique<GoNoGoMap>(e->spec, level, true)).first;
    }
    it->second->add(row, egressed, egress_time_s);
  }
}

void MapSet::finish() {
  for (auto& e : entries_) {
    if (e->single) e->single->finish();
    for (auto& [level, m] : e->by_level) m->finish();
  }
}

std::vector<const GoNoGoMap*> MapSet::maps() const {
  std::vector<const GoNoGoMap*> out;
  for (const auto& e : entries_) {
    if (e->single) out.push_back(e->single.get());
    for (const std::string& level : e->facet_levels) out.push_back(e->by_level.at(level).get());
  }
  return out;
}

std::vector<double> quantile_edges(std::vector<double>& values, int bins) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double x) { return std::isnan(x); }),
               values.end());
  std::sort(values.begin(), values.end());
  std::vector<double> edges;
  if (values.empty() || bins < 1) return edges;
  const std::size_t n = values.size();
  edges.push_back(values.front());
  for (int k = 1; k < bins; ++k) {
    const std::size_t rank = n * static_cast<std::size_t>(k) / static_cast<std::size_t>(bins);
    const double e = values[std::min(rank, n - 1)];
    if (e > edges.back()) edges.push_back(e);
  }
  if (values.back() > edges.back() || edges.size() == 1) edges.push_back(values.back());
  return edges;
}

std::string bin_label(const std::vector<double>& edges, std::size_t bin) {
  char buf[80];
  const bool last = bin + 2 >= edges.size();
  std::snprintf(buf, sizeof buf, "[%.4g, %.4g%c", edges[bin],
                edges[std::min(bin + 1, edges.size() - 1)], last ? ']' : ')');
  return buf;
}

}  // namespace egress::study
