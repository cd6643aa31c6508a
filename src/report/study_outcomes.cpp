// The study report's outcome figures: the outcome counts table, outcome counts by factor level
// (stacked bars, one panel per factor) and the distribution of egress times.
#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;

const std::vector<std::string> kOutcomes = {
    "egressed",     "stuck",   "slid_back", "capsized",
    "high_centred", "flooded", "timeout",   "numerical_failure"};

namespace {

// Okabe-Ito, one per outcome (kOutcomes order; flooded the palette's yellow).
const int kOutcomeColour[] = {kBlue,  kOrange, kPurple, kVermillion,
                              kGreen, kYellow, kSky,    kDarkGrey};
static_assert(std::size(kOutcomeColour) == 8, "one colour per outcome");

// The panels' horizontal extent (page fractions) on the 1000 points wide figure.
constexpr double kPanelX0 = 0.1, kPanelX1 = 0.80, kFigureWidth = 1000.0;

std::size_t outcome_index(const std::string& outcome) {
  return static_cast<std::size_t>(std::find(kOutcomes.begin(), kOutcomes.end(), outcome) -
                                  kOutcomes.begin());
}

/// The bars of one factor: level names, each row's bar (names.size(): none), and the labels
/// drawn under the bars (category_labels: the names, or their numbers when they do not fit).
struct LevelBins {
  std::vector<std::string> names;
  std::vector<std::size_t> bin;
  std::vector<std::string> labels;
  std::size_t levels = 0;  ///< distinct levels in the rows (more than names when cut)
};

constexpr std::size_t kMaxNumericBars = 12;  // more numeric levels: 10 bins of the range
constexpr std::size_t kMaxCategoryBars = 24;

/// Few numeric levels: one bar each, in increasing order. Many numeric levels (sampled): 10
/// equal bins of the range, named by their middles. Categories: one bar each in the order met,
/// at most kMaxCategoryBars (rows of further levels left out); numbered when their names do
/// not fit under the bars (their key appended to `key`).
LevelBins bin_levels(const Table& t, int c, std::string& key) {
  std::vector<std::string> lv = levels(t, c);
  LevelBins b{{}, std::vector<std::size_t>(t.rows.size(), 0), {}, lv.size()};
  bool numeric = true;
  for (std::size_t r = 0; r < t.rows.size(); ++r) numeric = numeric && std::isfinite(t.num(r, c));
  if (lv.size() > kMaxNumericBars && numeric) {
    std::vector<double> v;
    for (std::size_t r = 0; r < t.rows.size(); ++r) v.push_back(t.num(r, c));
    const auto rg = range_of(v);
    const double width = (rg.second - rg.first) / 10.0;
    for (int bIdx = 0; bIdx < 10; ++bIdx) {
      // 3 significant figures, more for the integer digits of a large value (2590, not 2.59e3)
      const double mid = rg.first + width * (bIdx + 0.5);
      const int digits =
          std::abs(mid) >= 1000.0 ? 1 + static_cast<int>(std::log10(std::abs(mid))) : 3;
      b.names.push_back(fmt(mid, digits));
    }
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      b.bin[r] = width > 0
                     ? std::min<std::size_t>(9, static_cast<std::size_t>((v[r] - rg.first) / width))
                     : 0;
    }
    b.levels = b.names.size();
  } else {
    if (numeric) {
      std::sort(lv.begin(), lv.end(), [](const std::string& a, const std::string& z) {
        return std::stod(a) < std::stod(z);
      });
    } else if (lv.size() > kMaxCategoryBars) {
      lv.resize(kMaxCategoryBars);
    }
    b.names = lv;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      const auto it = std::find(lv.begin(), lv.end(), t.cell(r, c));
      b.bin[r] = it == lv.end() ? lv.size() : static_cast<std::size_t>(it - lv.begin());
    }
  }
  const double pitch = (kPanelX1 - kPanelX0) * kFigureWidth /
                       static_cast<double>(std::max<std::size_t>(1, b.names.size()));
  b.labels = category_labels(b.names, pitch, true, human_label(t.header[c]), "bar", key);
  return b;
}

/// Panel k: the stacked bars of one factor, top and height as page fractions.
void level_panel(const StudyRows& s, std::size_t k, const LevelBins& b, double top, double hgt) {
  const Table& t = s.t;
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
  panel({.x0 = kPanelX0, .x1 = kPanelX1, .y0 = top - hgt + 0.35 * hgt, .y1 = top - 0.08 * hgt},
        {.x0 = -0.5,
         .x1 = static_cast<double>(names.size()) - 0.5,
         .y0 = 0,
         .y1 = static_cast<double>(maxn) * 1.1},
        "", "runs [-]", human_label(s.factors[k]), false);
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
  category_axis_labels(b.labels, true);
}

/// The outcomes' key, right of the first panel (outside the data).
void outcome_key(const std::vector<long>& counts, double top, double hgt) {
  plvpor(0.82, 0.99, top - hgt + 0.35 * hgt, top - 0.08 * hgt);
  plwind(0, 1, 0, 1);
  int row = 0, present = 0;
  for (std::size_t o = 0; o < kOutcomes.size(); ++o) present += counts[o] > 0 ? 1 : 0;
  // 0.14 apart (seven keys fit, the last at 0.08); all eight outcomes at once: closer, to fit.
  const double step = present <= 7 ? 0.14 : 0.84 / (present - 1);
  for (std::size_t o = 0; o < kOutcomes.size(); ++o) {
    if (counts[o] == 0) continue;
    const double yy = 0.92 - step * row++;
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
  // One panel per factor, at most kMaxPanels; the bars' labels and any numbering's key first,
  // for the caption.
  constexpr std::size_t kMaxPanels = 10;
  const std::size_t nf = std::min<std::size_t>(s.factors.size(), kMaxPanels);
  std::vector<LevelBins> bins;
  std::string caption =
      "Outcome counts by factor level (stacked); numeric factors with more than " +
      std::to_string(kMaxNumericBars) + " levels are binned";
  if (nf < s.factors.size())
    caption += "; the first " + std::to_string(nf) + " of " + std::to_string(s.factors.size()) +
               " factors";
  caption += ".";
  for (std::size_t k = 0; k < nf; ++k) {
    std::string key;
    bins.push_back(bin_levels(s.t, s.t.col(s.factors[k]), key));
    const LevelBins& b = bins.back();
    if (b.names.size() < b.levels) {
      // Appended piece by piece (GCC 12 warns, wrongly, on a chain of string + string here).
      caption += ' ';
      caption += human_label(s.factors[k]);
      caption += ": the first " + std::to_string(b.names.size());
      caption += " of " + std::to_string(b.levels);
      caption += " levels.";
    }
    caption += key;
  }
  const FigureFiles f = render(
      figs, "outcomes_by_level", caption, kFigureWidth, 200.0 * static_cast<double>(nf) + 60, [&] {
        for (std::size_t k = 0; k < nf; ++k) {
          const double top =
              1.0 - 30.0 / (200.0 * nf + 60) -
              static_cast<double>(k) / static_cast<double>(nf) * (1.0 - 60.0 / (200.0 * nf + 60));
          const double hgt = (1.0 - 60.0 / (200.0 * nf + 60)) / static_cast<double>(nf);
          level_panel(s, k, bins[k], top, hgt);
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
  const FigureFiles f = render(
      figs, "egress_times",
      "Distribution of egress times of the runs that egressed (" + std::to_string(et.size()) +
          " runs; median " + fmt(median(et), 4) + " s).",
      1000, 340, [&] {
        panel({.x0 = 0.1, .x1 = 0.98, .y0 = 0.17, .y1 = 0.92},
              {.x0 = rg.first, .x1 = rg.second, .y0 = 0, .y1 = static_cast<double>(hmax) * 1.1},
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
