// The report of a study (egress-study's folder): go/no-go maps, outcome counts by factor level,
// the distribution of egress times, the manifest. Maps are recounted from the summary rows, so a
// partial or running study is reported with what has finished.
#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "common.hpp"
#include "egress/report/report.hpp"

namespace egress::report {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the files' order

namespace {

const std::vector<std::string> kOutcomes = {
    "egressed", "stuck", "slid_back", "capsized", "high_centred", "timeout", "numerical_failure"};
const int kOutcomeColour[] = {kBlue, kOrange, kPurple, kVermillion, kGreen, kSky, kDarkGrey};

/// Levels of a column in order of first appearance.
std::vector<std::string> levels(const Table& t, int c) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (seen.insert(t.cell(r, c)).second) out.push_back(t.cell(r, c));
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}


}  // namespace

std::string study_report(const fs::path& dir, const fs::path& figs,
                         std::vector<std::string>& notes) {
  json manifest;
  if (fs::exists(dir / "manifest.json")) {
    manifest = read_json(dir / "manifest.json");
  } else {
    notes.push_back("manifest.json is missing: the study has not finished (no provenance table)");
  }
  Table t;
  if (fs::exists(dir / "summary.csv")) {
    t = read_table(dir / "summary.csv");
  } else if (fs::exists(dir / "summary.partial.csv")) {
    t = read_table(dir / "summary.partial.csv");
    notes.push_back("the study was interrupted: summary.partial.csv holds the " +
                    std::to_string(t.rows.size()) +
                    " finished runs (continue with egress-study DESIGN --resume)");
  } else if (fs::exists(dir / "journal.csv")) {
    t = read_table(dir / "journal.csv", 1);
    notes.push_back("the study is still running or was killed: journal.csv holds " +
                    std::to_string(t.rows.size()) + " finished runs, in completion order");
    // Journal rows are in completion order: sort by run id for the level order.
    const int id = t.col("run_id");
    if (id < 0) throw std::runtime_error("journal.csv has no run_id column");
    std::stable_sort(t.rows.begin(), t.rows.end(), [&](const auto& a, const auto& b) {
      const auto key = [&](const std::vector<std::string>& r) {
        return static_cast<std::size_t>(id) < r.size()
                   ? std::atol(r[static_cast<std::size_t>(id)].c_str())
                   : -1L;
      };
      return key(a) < key(b);
    });
  } else {
    throw std::runtime_error("no summary.csv, summary.partial.csv or journal.csv");
  }
  if (t.torn) notes.push_back("the last row was being written and is left out");
  const int c_out = t.col("outcome"), c_time = t.col("egress_time_s"), c_id = t.col("run_id");
  if (c_out < 0 || c_id < 0) throw std::runtime_error("summary has no run_id or outcome column");
  std::vector<std::string> factors;
  for (int c = c_id + 1; c < c_out; ++c) factors.push_back(t.header[static_cast<std::size_t>(c)]);
  if (manifest.contains("runs_total") &&
      manifest.value("runs_total", 0L) != static_cast<long>(t.rows.size())) {
    notes.push_back(std::to_string(t.rows.size()) + " of " + value_text(manifest["runs_total"]) +
                    " runs are in the summary");
  }

  std::string body;
  // Counts.
  std::vector<long> counts(kOutcomes.size(), 0);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto it = std::find(kOutcomes.begin(), kOutcomes.end(), t.cell(r, c_out));
    if (it != kOutcomes.end()) ++counts[static_cast<std::size_t>(it - kOutcomes.begin())];
  }
  std::vector<std::vector<std::string>> count_rows;
  for (std::size_t k = 0; k < kOutcomes.size(); ++k) {
    if (counts[k] > 0) count_rows.push_back({kOutcomes[k], std::to_string(counts[k])});
  }
  std::string counts_html = table_html({"outcome", "runs"}, count_rows);

  // ---- Maps: the manifest's pairs, else the first two factors with few levels.
  std::vector<std::pair<std::string, std::string>> pairs;
  if (manifest.contains("maps")) {
    for (const json& m : manifest["maps"]) {
      // A map that bins sampled factors is drawn from the study's binned file (the conditioned
      // and binned maps): its raw levels are one run each.
      if (m.contains("bins_a") || m.contains("bins_b")) continue;
      pairs.emplace_back(m.value("a", ""), m.value("b", ""));
    }
  } else if (factors.size() >= 2) {
    pairs.emplace_back(factors[0], factors[1]);
  }
  std::string maps_html;
  int map_no = 0;
  for (const auto& [a, b] : pairs) {
    const int ca = t.col(a), cb = t.col(b);
    if (ca < 0 || cb < 0) continue;
    const std::vector<std::string> la = levels(t, ca), lb = levels(t, cb);
    if (la.size() > 40 || lb.size() > 40) {
      notes.push_back("map " + a + " x " + b + " skipped: more than 40 levels (a sampled design)");
      continue;
    }
    const std::size_t na = la.size(), nb = lb.size();
    std::vector<std::vector<double>> frac(
        na, std::vector<double>(nb, std::numeric_limits<double>::quiet_NaN()));
    std::vector<std::vector<double>> med(
        na, std::vector<double>(nb, std::numeric_limits<double>::quiet_NaN()));
    {
      std::map<std::pair<std::string, std::string>, std::pair<long, long>> cnt;
      std::map<std::pair<std::string, std::string>, std::vector<double>> times;
      for (std::size_t r = 0; r < t.rows.size(); ++r) {
        auto& c = cnt[{t.cell(r, ca), t.cell(r, cb)}];
        ++c.second;
        if (t.cell(r, c_out) == "egressed") {
          ++c.first;
          times[{t.cell(r, ca), t.cell(r, cb)}].push_back(t.num(r, c_time));
        }
      }
      for (std::size_t i = 0; i < na; ++i) {
        for (std::size_t j = 0; j < nb; ++j) {
          const auto it = cnt.find({la[i], lb[j]});
          if (it == cnt.end()) continue;
          frac[i][j] =
              static_cast<double>(it->second.first) / static_cast<double>(it->second.second);
          med[i][j] = median(times[{la[i], lb[j]}]);
        }
      }
    }
    // Rows: levels of a (bottom to top); columns: levels of b.
    const double w = 1000, h = std::max(320.0, 90.0 + 46.0 * static_cast<double>(na));
    const MapMargin margin = map_margin(la, w, 0.14);
    const FigureFiles f = render(
        figs, "map_" + std::to_string(++map_no),
        "Go/no-go map " + human_label(a) + " x " + human_label(b) +
            ": egress fraction per cell (colour, upper number) and median egress time [s] of the "
            "runs "
            "that egressed (lower number); black line: the 50 % edge, on cell boundaries along "
            "numeric axes.",
        w, h, [&] {
          const double vx0 = margin.vx0, vx1 = 0.86, vy0 = 0.2, vy1 = 0.93;
          const double cell_w = w * (vx1 - vx0) / static_cast<double>(nb),
                       cell_h = h * (vy1 - vy0) / static_cast<double>(na);
          plvpor(vx0, vx1, vy0, vy1);
          plwind(-0.5, static_cast<double>(nb) - 0.5, -0.5, static_cast<double>(na) - 0.5);
          for (std::size_t i = 0; i < na; ++i) {
            for (std::size_t j = 0; j < nb; ++j) {
              const double x = static_cast<double>(j), y = static_cast<double>(i);
              int r = 221, g = 221, bl = 221;
              if (std::isfinite(frac[i][j])) fraction_rgb(frac[i][j], r, g, bl);
              plscol0(kYellow, r, g, bl);  // a scratch entry for the cell colour
              fill_area({x - 0.5, x + 0.5, x + 0.5, x - 0.5}, {y - 0.5, y - 0.5, y + 0.5, y + 0.5},
                        kYellow);
              const bool dark = std::isfinite(frac[i][j]) && frac[i][j] < 0.55;
              const int tc = dark ? kWhite : kBlack;
              annotate_cell(x, y, cell_w, cell_h,
                            std::isfinite(frac[i][j]) ? fmt(frac[i][j], 2) : "no runs",
                            std::isfinite(med[i][j]) ? fmt(med[i][j], 3) + " s" : "", tc);
            }
          }
          plscol0(kYellow, 240, 228, 66);
          // The 50 % edge: drawn on the cell boundaries between a cell at or above 0.5 and its
          // neighbour below it, only along numeric axes (a contour would interpolate between
          // categories such as soils, and would cross the cell text).
          const bool a_numeric = all_numeric(la), b_numeric = all_numeric(lb);
          plcol0(kBlack);
          plwidth(2.5);
          const auto side = [&](std::size_t i, std::size_t j) {
            return std::isfinite(frac[i][j]) ? (frac[i][j] >= 0.5 ? 1 : 0) : -1;
          };
          for (std::size_t i = 0; i < na; ++i) {
            for (std::size_t j = 0; j < nb; ++j) {
              const double x = static_cast<double>(j), y = static_cast<double>(i);
              if (a_numeric && i + 1 < na && side(i, j) >= 0 && side(i + 1, j) >= 0 &&
                  side(i, j) != side(i + 1, j)) {
                line({x - 0.5, x + 0.5}, {y + 0.5, y + 0.5}, kBlack, 2.5);
              }
              if (b_numeric && j + 1 < nb && side(i, j) >= 0 && side(i, j + 1) >= 0 &&
                  side(i, j) != side(i, j + 1)) {
                line({x + 0.5, x + 0.5}, {y - 0.5, y + 0.5}, kBlack, 2.5);
              }
            }
          }
          plwidth(1.0);
          plcol0(kBlack);
          plbox("bc", 0, 0, "bc", 0, 0);
          // Labels whole: wrapped onto two lines at a space when long (soil names), columns
          // staggered only when short labels would still crowd.
          category_axis_labels(lb, true);
          map_row_labels(la, h * (vy1 - vy0));
          const double tick_chr = char_height_pt(Font::tick_label),
                       axis_chr = char_height_pt(Font::axis_label);
          plmtex("b", 4.6 * tick_chr / axis_chr, 0.5, 0.5, human_label(b).c_str());
          plmtex("l", margin.label_disp, 0.5, 0.5, human_label(a).c_str());
          // Colour bar.
          plvpor(0.89, 0.91, vy0, vy1);
          plwind(0, 1, 0, 1);
          for (int k = 0; k < 20; ++k) {
            int r, g, bl;
            fraction_rgb((k + 0.5) / 20.0, r, g, bl);
            plscol0(kYellow, r, g, bl);
            fill_area({0, 1, 1, 0}, {k / 20.0, k / 20.0, (k + 1) / 20.0, (k + 1) / 20.0}, kYellow);
          }
          plscol0(kYellow, 240, 228, 66);
          plcol0(kBlack);
          plbox("bc", 0, 0, "bcstv", 0.25, 0);
          // Tick labels written out: PLplot's own round 0.25 and 0.75 to one decimal.
          use_font(Font::tick_label);
          for (const char* tick : {"0", "0.25", "0.5", "0.75", "1"}) {
            plmtex("rv", 0.6, std::strtod(tick, nullptr), 0.0, tick);
          }
          use_font(Font::axis_label);
          plmtex("r", 4.0, 0.5, 0.5, "egress fraction [-]");
        });
    maps_html += figure_html(f, "fig-map-" + std::to_string(map_no));
  }

  // ---- Outcome counts by factor level (one panel per factor, at most 6).
  std::string outcomes_html;
  if (!factors.empty()) {
    const std::size_t nf = std::min<std::size_t>(factors.size(), 6);
    const FigureFiles f = render(
        figs, "outcomes_by_level",
        "Outcome counts by factor level (stacked); factors with more than 12 levels are binned.",
        1000, 200.0 * static_cast<double>(nf) + 60, [&] {
          for (std::size_t k = 0; k < nf; ++k) {
            const int c = t.col(factors[k]);
            std::vector<std::string> lv = levels(t, c);
            // Many levels (sampled factors): 10 equal bins of the numeric range.
            std::vector<std::size_t> bin(t.rows.size(), 0);
            std::vector<std::string> names;
            bool numeric = true;
            for (std::size_t r = 0; r < t.rows.size(); ++r)
              numeric = numeric && std::isfinite(t.num(r, c));
            if (lv.size() > 12 && numeric) {
              std::vector<double> v;
              for (std::size_t r = 0; r < t.rows.size(); ++r) v.push_back(t.num(r, c));
              const auto rg = range_of(v);
              const double width = (rg.second - rg.first) / 10.0;
              for (int bIdx = 0; bIdx < 10; ++bIdx)
                names.push_back(fmt(rg.first + width * (bIdx + 0.5), 3));
              for (std::size_t r = 0; r < t.rows.size(); ++r) {
                bin[r] = width > 0 ? std::min<std::size_t>(
                                         9, static_cast<std::size_t>((v[r] - rg.first) / width))
                                   : 0;
              }
            } else {
              if (lv.size() > 12) lv.resize(12);
              names = lv;
              for (std::size_t r = 0; r < t.rows.size(); ++r) {
                const auto it = std::find(lv.begin(), lv.end(), t.cell(r, c));
                bin[r] = it == lv.end() ? lv.size() : static_cast<std::size_t>(it - lv.begin());
              }
            }
            std::vector<std::vector<long>> n(names.size(), std::vector<long>(kOutcomes.size(), 0));
            long maxn = 1;
            for (std::size_t r = 0; r < t.rows.size(); ++r) {
              if (bin[r] >= names.size()) continue;
              const auto it = std::find(kOutcomes.begin(), kOutcomes.end(), t.cell(r, c_out));
              if (it != kOutcomes.end())
                ++n[bin[r]][static_cast<std::size_t>(it - kOutcomes.begin())];
            }
            for (const auto& row : n) {
              long s = 0;
              for (long x : row) s += x;
              maxn = std::max(maxn, s);
            }
            const double top =
                1.0 - 30.0 / (200.0 * nf + 60) -
                static_cast<double>(k) / static_cast<double>(nf) * (1.0 - 60.0 / (200.0 * nf + 60));
            const double hgt = (1.0 - 60.0 / (200.0 * nf + 60)) / static_cast<double>(nf);
            panel(0.1, 0.80, top - hgt + 0.35 * hgt, top - 0.08 * hgt, -0.5,
                  static_cast<double>(names.size()) - 0.5, 0, static_cast<double>(maxn) * 1.1, "",
                  "runs [-]", human_label(factors[k]), false);
            for (std::size_t i = 0; i < names.size(); ++i) {
              double y = 0;
              const double x = static_cast<double>(i);
              for (std::size_t o = 0; o < kOutcomes.size(); ++o) {
                if (n[i][o] == 0) continue;
                const double y2 = y + static_cast<double>(n[i][o]);
                fill_area({x - 0.35, x + 0.35, x + 0.35, x - 0.35}, {y, y, y2, y2},
                          kOutcomeColour[o]);
                y = y2;
              }

            }
            category_axis_labels(names, true);
            if (k == 0) {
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
          }
        });
    outcomes_html = figure_html(f, "fig-outcomes");
  }

  // ---- Egress times.
  std::vector<double> et;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (t.cell(r, c_out) == "egressed" && std::isfinite(t.num(r, c_time)))
      et.push_back(t.num(r, c_time));
  }
  std::string times_html;
  if (!et.empty()) {
    const auto rg = padded(range_of(et), 0.02);
    const int nbins =
        std::clamp(static_cast<int>(std::sqrt(static_cast<double>(et.size()))), 5, 30);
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
                 panel(0.1, 0.98, 0.17, 0.92, rg.first, rg.second, 0,
                       static_cast<double>(hmax) * 1.1, "egress time [s]", "runs", "");
                 for (int k = 0; k < nbins; ++k) {
                   const double x0 = rg.first + k * bw;
                   const double hh = static_cast<double>(hist[static_cast<std::size_t>(k)]);
                   fill_area({x0, x0 + bw, x0 + bw, x0}, {0, 0, hh, hh}, kBlue);
                   line({x0, x0 + bw, x0 + bw, x0, x0}, {0, 0, hh, hh, 0}, kWhite, 0.8);
                 }
               });
    times_html = figure_html(f, "fig-egress-times");
  }

  // Maps first (what people read before tables), then counts and provenance.
  if (!maps_html.empty()) body += "<h2 id=\"maps\">Go/no-go maps</h2>\n" + maps_html;
  body += "<h2 id=\"outcomes\">Outcomes</h2>\n" + counts_html + outcomes_html;
  if (!times_html.empty()) body += "<h2 id=\"egress-times\">Egress times</h2>\n" + times_html;
  body += analysis_sections(dir, figs, notes);
  if (manifest.is_object()) {
    std::vector<std::pair<std::string, std::string>> rows;
    for (const auto& [k, v] : manifest.items()) {
      if (v.is_object() || v.is_array()) {
        rows.emplace_back(k, v.dump());
      } else {
        rows.emplace_back(k, value_text(v));
      }
    }
    body += "<h2 id=\"provenance\">Provenance (manifest.json)</h2>\n" + kv_table(rows);
  }
  const std::string name =
      manifest.is_object() ? manifest.value("design_name", folder_name(dir)) : folder_name(dir);
  long eg = counts[0];
  return page(
      "Study report: " + name,
      std::to_string(t.rows.size()) + " runs: " + std::to_string(eg) + " egressed (" +
          fmt(t.rows.empty() ? 0.0
                             : 100.0 * static_cast<double>(eg) / static_cast<double>(t.rows.size()),
              3) +
          " %)",
      notes, body);
}

}  // namespace egress::report
