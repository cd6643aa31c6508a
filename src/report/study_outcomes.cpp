// The study report's outcome figures: the outcome counts table, outcome counts by factor level
// (stacked bars, one panel per factor) and the distribution of egress times.
#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;

const std::vector<std::string> kOutcomes = {
    "egressed", "stuck", "slid_back", "capsized", "high_centred", "timeout", "numerical_failure"};

namespace {

const int kOutcomeColour[] = {kBlue, kOrange, kPurple, kVermillion, kGreen, kSky, kDarkGrey};

std::size_t outcome_index(const std::string& outcome) {
  return static_cast<std::size_t>(std::find(kOutcomes.begin(), kOutcomes.end(), outcome) -
                                  kOutcomes.begin());
}

/// The bars of one factor: level names and each row's bar (names.size(): none).
struct LevelBins {
  std::vector<std::string> names;
  std::vector<std::size_t> bin;
};

/// Few levels: one bar each (at most 12, rows of further levels left out). Many levels of a
/// numeric factor (sampled): 10 equal bins of its range, named by their middles.
LevelBins bin_levels(const Table& t, int c) {
  std::vector<std::string> lv = levels(t, c);
  LevelBins b{{}, std::vector<std::size_t>(t.rows.size(), 0)};
  bool numeric = true;
  for (std::size_t r = 0; r < t.rows.size(); ++r) numeric = numeric && std::isfinite(t.num(r, c));
  if (lv.size() > 12 && numeric) {
    std::vector<double> v;
    for (std::size_t r = 0; r < t.rows.size(); ++r) v.push_back(t.num(r, c));
    const auto rg = range_of(v);
    const double width = (rg.second - rg.first) / 10.0;
    for (int bIdx = 0; bIdx < 10; ++bIdx)
      b.names.push_back(fmt(rg.first + width * (bIdx + 0.5), 3));
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      b.bin[r] = width > 0
                     ? std::min<std::size_t>(9, static_cast<std::size_t>((v[r] - rg.first) / width))
                     : 0;
    }
  } else {
    if (lv.size() > 12) lv.resize(12);
    b.names = lv;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      const auto it = std::find(lv.begin(), lv.end(), t.cell(r, c));
      b.bin[r] = it == lv.end() ? lv.size() : static_cast<std::size_t>(it - lv.begin());
    }
  }
  return b;
}

/// Panel k: the stacked bars of one factor, top and height as page fractions.
void level_panel(const StudyRows& s, std::size_t k, double top, double hgt) {
  const Table& t = s.t;
  const LevelBins b = bin_levels(t, t.col(s.factors[k]));
  const std::vector<std::string>& names = b.names;
  std::vector<std::vector<long>> n(names.size(), std::vector<long>(kOutcomes.size(), 0));
  long maxn = 1;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (b.bin[r] >= names.size()) continue;
    const std::size_t o = outcome_index(t.cell(r, s.c_out));
    if (o < kOutcomes.size()) ++n[b.bin[r]][o];
  }
  for (const auto& row : n) {
    long sum = 0;
    for (long x : row) sum += x;
    maxn = std::max(maxn, sum);
  }
  panel(0.1, 0.80, top - hgt + 0.35 * hgt, top - 0.08 * hgt, -0.5,
        static_cast<double>(names.size()) - 0.5, 0, static_cast<double>(maxn) * 1.1, "", "runs [-]",
        human_label(s.factors[k]), false);
  for (std::size_t i = 0; i < names.size(); ++i) {
    double y = 0;
    const double x = static_cast<double>(i);
    for (std::size_t o = 0; o < kOutcomes.size(); ++o) {
      if (n[i][o] == 0) continue;
      const double y2 = y + static_cast<double>(n[i][o]);
      fill_area({x - 0.35, x + 0.35, x + 0.35, x - 0.35}, {y, y, y2, y2}, kOutcomeColour[o]);
      y = y2;
    }
  }
  category_axis_labels(names, true);
}

/// The outcomes' key, right of the first panel (outside the data).
void outcome_key(const std::vector<long>& counts, double top, double hgt) {
  plvpor(0.82, 0.99, top - hgt + 0.35 * hgt, top - 0.08 * hgt);
  plwind(0, 1, 0, 1);
  int row = 0;
  for (std::size_t o = 0; o < kOutcomes.size(); ++o) {
    if (counts[o] == 0) continue;
    const double yy = 0.92 - 0.14 * row++;
    fill_area({0.02, 0.12, 0.12, 0.02}, {yy - 0.05, yy - 0.05, yy + 0.05, yy + 0.05},
              kOutcomeColour[o]);
    text(0.16, yy - 0.03, kOutcomes[o], 0.0, kBlack, Font::legend);
  }
}

}  // namespace

std::vector<long> outcome_counts(const StudyRows& s) {
  std::vector<long> counts(kOutcomes.size(), 0);
  for (std::size_t r = 0; r < s.t.rows.size(); ++r) {
    const std::size_t o = outcome_index(s.t.cell(r, s.c_out));
    if (o < kOutcomes.size()) ++counts[o];
  }
  return counts;
}

std::string outcome_table(const std::vector<long>& counts) {
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k = 0; k < kOutcomes.size(); ++k) {
    if (counts[k] > 0) rows.push_back({kOutcomes[k], std::to_string(counts[k])});
  }
  return table_html({"outcome", "runs"}, rows);
}

std::string outcomes_by_level(const StudyRows& s, const std::vector<long>& counts,
                              const fs::path& figs) {
  if (s.factors.empty()) return "";
  // One panel per factor, at most 6.
  const std::size_t nf = std::min<std::size_t>(s.factors.size(), 6);
  const FigureFiles f = render(
      figs, "outcomes_by_level",
      "Outcome counts by factor level (stacked); factors with more than 12 levels are binned.",
      1000, 200.0 * static_cast<double>(nf) + 60, [&] {
        for (std::size_t k = 0; k < nf; ++k) {
          const double top =
              1.0 - 30.0 / (200.0 * nf + 60) -
              static_cast<double>(k) / static_cast<double>(nf) * (1.0 - 60.0 / (200.0 * nf + 60));
          const double hgt = (1.0 - 60.0 / (200.0 * nf + 60)) / static_cast<double>(nf);
          level_panel(s, k, top, hgt);
          if (k == 0) outcome_key(counts, top, hgt);
        }
      });
  return figure_html(f, "fig-outcomes");
}

std::string egress_times(const StudyRows& s, const fs::path& figs) {
  std::vector<double> et;
  for (std::size_t r = 0; r < s.t.rows.size(); ++r) {
    if (s.t.cell(r, s.c_out) == "egressed" && std::isfinite(s.t.num(r, s.c_time)))
      et.push_back(s.t.num(r, s.c_time));
  }
  if (et.empty()) return "";
  const auto rg = padded(range_of(et), 0.02);
  const int nbins = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(et.size()))), 5, 30);
  std::vector<long> hist(static_cast<std::size_t>(nbins), 0);
  const double bw = (rg.second - rg.first) / nbins;
  for (double v : et)
    ++hist[static_cast<std::size_t>(
        std::clamp(static_cast<int>((v - rg.first) / bw), 0, nbins - 1))];
  const long hmax = *std::max_element(hist.begin(), hist.end());
  const FigureFiles f =
      render(figs, "egress_times",
             "Distribution of egress times of the runs that egressed (" +
                 std::to_string(et.size()) + " runs; median " + fmt(median(et), 4) + " s).",
             1000, 340, [&] {
               panel(0.1, 0.98, 0.17, 0.92, rg.first, rg.second, 0, static_cast<double>(hmax) * 1.1,
                     "egress time [s]", "runs", "");
               for (int k = 0; k < nbins; ++k) {
                 const double x0 = rg.first + k * bw;
                 const double hh = static_cast<double>(hist[static_cast<std::size_t>(k)]);
                 fill_area({x0, x0 + bw, x0 + bw, x0}, {0, 0, hh, hh}, kBlue);
                 line({x0, x0 + bw, x0 + bw, x0, x0}, {0, 0, hh, hh, 0}, kWhite, 0.8);
               }
             });
  return figure_html(f, "fig-egress-times");
}

}  // namespace egress::report
