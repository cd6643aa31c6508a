// egress-report: reports of the default run, the default study and the default optimisation
// (the last with a smaller budget), HTML that references nothing external with the expected
// sections and figures, geometry checked numerically in the SVG (wheels where the history puts
// them, the rut where the bank was lowered), same bytes twice, bad and partial folders, and a
// real browser (headless Chromium) screenshot that is not blank and shows the map below the header.
#include <gtest/gtest.h>
#include <plplot/plplot.h>
#include <png.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../../src/report/common.hpp"  // render(), FigureWriteError, PlotError
#include "bank_csv.hpp"
#include "egress/io/output.hpp"
#include "egress/report/report.hpp"
#include "svg_checks.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace egress::test;  // tests/support/test_support.hpp
using egress::report::make_report;
using nlohmann::json;

const fs::path kSource = fs::path(EGRESS_SOURCE_DIR);
const fs::path kBuild = fs::path(EGRESS_SIM_EXE).parent_path();

int sh(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::size_t count(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

/// The page is self-contained and well formed enough for any browser: every element of the
/// structural kinds is closed, nothing is loaded from elsewhere.
void expect_self_contained(const std::string& html) {
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  for (const char* tag : {"html", "head", "body", "figure", "table", "svg", "style", "h2"}) {
    EXPECT_EQ(count(html, std::string("<") + tag + ">") +
                  count(html, std::string("<") + tag + " ") +
                  count(html, std::string("<") + tag + "\n"),
              count(html, std::string("</") + tag + ">"))
        << tag;
  }
  for (const char* bad :
       {"<script", "<link", "<img", "<iframe", "src=", "href=\"http", "@import", "<object"}) {
    EXPECT_EQ(html.find(bad), std::string::npos) << bad;
  }
  // url(...) only to elements of the page itself (the SVG clip paths).
  for (std::size_t p = html.find("url("); p != std::string::npos; p = html.find("url(", p + 1)) {
    EXPECT_EQ(html[p + 4], '#') << html.substr(p, 40);
  }
}

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = egress::test::fresh_test_dir("egress_report_"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  int report(const fs::path& d) {
    std::ostringstream log;
    const int code = egress::test::report_exit_code(d, {}, log);
    log_ = log.str();
    return code;
  }
  /// The default run (studies/run.json) into dir_/run.
  fs::path default_run() {
    const fs::path out = dir_ / "run";
    EXPECT_EQ(sh(quote(EGRESS_SIM_EXE) + " " + quote((kSource / "studies/run.json").string()) +
                 " --out " + quote(out.string()) + " >/dev/null 2>&1"),
              0);
    return out;
  }
  fs::path dir_;
  std::string log_;
};

/// The text of an SVG's <tspan> elements, concatenated and decoded.
std::string svg_text(const std::string& svg) {
  std::string out;
  for (std::size_t p = svg.find("<tspan"); p != std::string::npos; p = svg.find("<tspan", p + 1)) {
    const std::size_t s0 = svg.find('>', p) + 1, s1 = svg.find("</tspan>", s0);
    out += decoded(svg.substr(s0, s1 - s0));
  }
  return out;
}

/// Value of attribute `name` inside element text `el`, or "".
std::string attribute(const std::string& el, const std::string& name) {
  const std::size_t p = el.find(name + "=\"");
  if (p == std::string::npos) return "";
  const std::size_t s0 = p + name.size() + 2;
  return el.substr(s0, el.find('"', s0) - s0);
}

/// Polylines of an SVG: stroke colour and points (page points, y up: PLplot draws in a
/// y-flipped group).
struct Polyline {
  std::string stroke;
  std::vector<std::pair<double, double>> pts;
};

std::vector<Polyline> polylines(const std::string& svg) {
  std::vector<Polyline> out;
  for (std::size_t p = svg.find("<polyline"); p != std::string::npos;
       p = svg.find("<polyline", p + 1)) {
    const std::string el = svg.substr(p, svg.find("/>", p) - p);
    Polyline line;
    line.stroke = attribute(el, "stroke");
    std::istringstream in(attribute(el, "points"));
    std::string tok;
    while (in >> tok) {
      const auto c = tok.find(',');
      line.pts.emplace_back(std::stod(tok.substr(0, c)), std::stod(tok.substr(c + 1)));
    }
    out.push_back(std::move(line));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

/// Rule: numbers in tables have at most 4 significant figures. Returns the first table cell
/// holding a decimal fraction with more, or "".
std::string long_number_cell(const std::string& html) {
  for (std::size_t p = html.find("<td>"); p != std::string::npos; p = html.find("<td>", p + 1)) {
    const std::size_t s0 = p + 4, s1 = html.find("</td>", s0);
    const std::string c = html.substr(s0, s1 - s0);
    if (c.find('.') == std::string::npos) continue;
    char* end = nullptr;
    std::strtod(c.c_str(), &end);
    if (end == c.c_str() || *end != '\0') continue;
    std::size_t digits = 0;
    bool leading = true;
    for (const char ch : c) {
      if (ch == 'e' || ch == 'E') break;
      if (!std::isdigit(static_cast<unsigned char>(ch))) continue;
      if (leading && ch == '0') continue;
      leading = false;
      ++digits;
    }
    if (digits > 4) return c;
  }
  return "";
}

TEST_F(ReportTest, DefaultRunReport) {
  const fs::path run = default_run();
  ASSERT_EQ(egress::report::detect(run), egress::report::FolderKind::run);
  ASSERT_EQ(report(run), 0) << log_;
  const std::string html = read_text(run / "report.html");
  expect_self_contained(html);
  for (const char* id : {"id=\"summary\"", "id=\"vehicle-on-bank\"", "id=\"time-histories\"",
                         "id=\"inputs\"", "egressed", "m151_default"}) {
    EXPECT_NE(html.find(id), std::string::npos) << id;
  }
  EXPECT_EQ(count(html, "<svg"), 4u);  // vehicle on bank, rut depth, time histories, side view
  EXPECT_EQ(long_number_cell(html), "") << "a table number with more than 4 significant figures";
  for (const char* f : {"vehicle_on_bank", "rut_depth", "time_histories", "vehicle_side_view"}) {
    EXPECT_GT(fs::file_size(run / "figures" / (std::string(f) + ".svg")), 1000u) << f;
    EXPECT_GT(fs::file_size(run / "figures" / (std::string(f) + ".png")), 1000u) << f;
  }
  // Units on every axis of the histories.
  for (const char* unit : {"[m/s]", "[deg]", "[mm]", "[rpm]", "[kN]", "time t [s]"}) {
    EXPECT_NE(svg_text(read_text(run / "figures/time_histories.svg")).find(unit), std::string::npos)
        << unit;
  }
  EXPECT_NE(log_.find("Report: " + (run / "report.html").generic_string()), std::string::npos)
      << log_;
  // Vehicle and soil data, and the validation verdict in the provenance.
  for (const char* id : {"id=\"vehicle\"", "id=\"soil\"", "id=\"validation\"", "static load [N]",
                         "kphi [N/m^(n+2)]", "tractive effort [N]", "fig-vehicle-side-view"}) {
    EXPECT_NE(html.find(id), std::string::npos) << id;
  }
  // Rules of every figure: only the sizes of the font table; no two texts overlap, none leaves
  // its page, as Chromium lays them out.
  EXPECT_GT(expect_table_font_sizes(run / "figures"), 40u);
  EXPECT_GT(expect_no_text_overlap(run / "figures", dir_ / "measure"), 40u);
}

// Rules of the vehicle-on-bank picture: at most 6 vehicles; no two snapshot labels overlap and
// each lies on the page; the frame reaches past the goal line; no snapshot is drawn in yellow
// (unreadable on white). The label boxes that the placement keeps apart are estimates (a width
// bound per character, the font's height): each label as Chromium renders it lies inside its
// box, so boxes apart means labels apart; and the rendered labels are checked apart too.
TEST_F(ReportTest, SnapshotLabelsDoNotOverlapAndTheGoalIsInTheFrame) {
  for (const std::string& variant :
       {std::string(""), std::string("--set /bank/parametric/slope_deg=45")}) {
    fs::path run = default_run();
    if (!variant.empty()) {  // a run that stops short of the crest
      run = dir_ / "steep";
      ASSERT_EQ(sh(quote((kBuild / "egress-sim").string()) + " " +
                   quote((kSource / "studies/run.json").string()) + " " + variant +
                   " --no-warnings --out " + quote(run.string()) + " >/dev/null 2>&1"),
                0);
    }
    const egress::report::Scene s = egress::report::vehicle_scene(run);
    ASSERT_FALSE(s.snapshots.empty());
    EXPECT_LE(s.snapshots.size(), 6u) << variant;
    for (std::size_t i = 0; i < s.snapshots.size(); ++i) {
      const auto& a = s.snapshots[i];
      // cmap0 indices 5 (yellow) and 3 (sky blue) of src/report/common.hpp are too pale on white.
      EXPECT_TRUE(a.colour != 5 && a.colour != 3)
          << "pale snapshot colour " << a.colour << " for " << a.label;
      EXPECT_GT(a.label_x1, a.label_x0) << a.label;
      EXPECT_GE(a.label_x0, 0.0) << a.label;
      EXPECT_LE(a.label_x1, s.page_w) << a.label;
      EXPECT_LE(a.label_y1, s.page_h) << a.label;
      for (std::size_t j = 0; j < i; ++j) {
        const auto& b = s.snapshots[j];
        const bool apart = a.label_x1 <= b.label_x0 || b.label_x1 <= a.label_x0 ||
                           a.label_y1 <= b.label_y0 || b.label_y1 <= a.label_y0;
        EXPECT_TRUE(apart) << "\"" << a.label << "\" overlaps \"" << b.label << "\" " << variant;
      }
    }
    ASSERT_EQ(report(run), 0) << log_;
    const auto measured =
        browser_text_boxes({run / "figures/vehicle_on_bank.svg"},
                           dir_ / (variant.empty() ? "measure_default" : "measure_steep"));
    ASSERT_EQ(measured.size(), 1u);
    std::vector<TextBox> rendered;
    for (const auto& a : s.snapshots) {
      const auto it = std::find_if(measured[0].begin(), measured[0].end(),
                                   [&](const TextBox& b) { return b.text == a.label; });
      ASSERT_NE(it, measured[0].end()) << "label not drawn: " << a.label;
      // Slack 0.1 pt: PLplot writes the text's position to 1e-6 pt, the browser lays out to
      // 1/64 px; anything beyond is a box that does not cover its text.
      EXPECT_GE(it->x0, a.label_x0 - 0.1) << a.label;
      EXPECT_LE(it->x1, a.label_x1 + 0.1) << a.label;
      EXPECT_GE(it->y0, a.label_y0 - 0.1) << a.label;
      EXPECT_LE(it->y1, a.label_y1 + 0.1) << a.label;
      for (const TextBox& o : rendered) {
        EXPECT_FALSE(boxes_overlap(*it, o))
            << "\"" << a.label << "\" overlaps \"" << o.text << "\"";
      }
      rendered.push_back(*it);
    }
    ASSERT_TRUE(std::isfinite(s.goal_x)) << variant;
    EXPECT_LT(s.goal_x, s.x1) << "the goal line is outside the frame " << variant;
    EXPECT_GT(s.goal_x, s.x0) << variant;
  }
}

// Rule: a discrete signal (the gear) is drawn as steps: every segment of its line is horizontal
// or vertical on the page (to 0.05 pt, PLplot's SVG coordinate resolution).
TEST_F(ReportTest, GearIsDrawnAsSteps) {
  const fs::path run = default_run();
  ASSERT_EQ(report(run), 0) << log_;
  std::size_t segments = 0;
  for (const Polyline& l : polylines(read_text(run / "figures/time_histories.svg"))) {
    if (l.stroke != "#CC79A7") continue;  // the gear's colour (kPurple), used by nothing else there
    for (std::size_t k = 1; k < l.pts.size(); ++k) {
      const double dx = std::abs(l.pts[k].first - l.pts[k - 1].first),
                   dy = std::abs(l.pts[k].second - l.pts[k - 1].second);
      EXPECT_TRUE(dx < 0.05 || dy < 0.05) << "a ramp in the gear line: " << dx << " x " << dy;
      ++segments;
    }
  }
  EXPECT_GT(segments, 2u) << "no gear line found";
}

// Rule: egress-report DIR --out DIR2 writes there and leaves DIR as it was.
TEST_F(ReportTest, OutFolderReceivesTheReport) {
  const fs::path run = default_run();
  const fs::path out = dir_ / "elsewhere";
  std::ostringstream log;
  const bool had_report = fs::exists(run / "report.html");
  ASSERT_EQ(egress::test::report_exit_code(run, out, log), 0) << log.str();
  EXPECT_TRUE(fs::exists(out / "report.html"));
  EXPECT_TRUE(fs::exists(out / "figures/vehicle_on_bank.svg"));
  EXPECT_EQ(fs::exists(run / "report.html"), had_report);
  // An --out that cannot be created: an OutputError naming it (egress-report exits 3 and
  // suggests --out: the CLI table's case "report --out under a file").
  std::ofstream(dir_ / "a_file") << "x";
  std::ostringstream log3;
  try {
    egress::report::make_report(run, dir_ / "a_file" / "x", log3);
    ADD_FAILURE() << "no OutputError";
  } catch (const egress::io::OutputError& e) {
    EXPECT_NE(e.path().find("a_file"), std::string::npos) << e.what();
  }
}

// The scene matches the files, and the SVG draws it there: each wheel outline is a circle
// centred (to 1.5 pt, PLplot's device rounding) on the history's wheel centre at the snapshot's
// time, and the rut line passes through the deepest rut of bank.csv.
TEST_F(ReportTest, VehicleDrawingGeometryMatchesHistoryAndBank) {
  const fs::path run = default_run();
  ASSERT_EQ(report(run), 0) << log_;
  const egress::report::Scene s = egress::report::vehicle_scene(run);
  ASSERT_GE(s.snapshots.size(), 4u);
  const auto page = [&](double x, double y) {
    return std::pair<double, double>{
        s.page_w * (s.vx0 + (x - s.x0) / (s.x1 - s.x0) * (s.vx1 - s.vx0)),
        s.page_h * (s.vy0 + (y - s.y0) / (s.y1 - s.y0) * (s.vy1 - s.vy0))};
  };
  // To scale: a metre is the same length across and up.
  EXPECT_NEAR((s.vx1 - s.vx0) * s.page_w / (s.x1 - s.x0),
              (s.vy1 - s.vy0) * s.page_h / (s.y1 - s.y0), 1e-9);

  // History rows at the snapshot times.
  std::ifstream hin(run / "history.csv");
  std::string header;
  std::getline(hin, header);
  std::vector<std::vector<double>> rows;
  for (std::string l; std::getline(hin, l);) {
    std::vector<double> r;
    std::stringstream ss(l);
    for (std::string c; std::getline(ss, c, ',');) r.push_back(std::stod(c));
    rows.push_back(r);
  }
  std::vector<std::string> cols;
  {
    std::stringstream ss(header);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
  }
  const auto ci = [&](const std::string& n) {
    return std::find(cols.begin(), cols.end(), n) - cols.begin();
  };
  const std::vector<Polyline> lines = polylines(read_text(run / "figures/vehicle_on_bank.svg"));
  std::vector<std::pair<double, double>> circle_centres;
  for (const Polyline& p : lines) {
    if (p.pts.size() != 49) continue;  // wheel outlines: 48 segments
    double cx = 0, cy = 0;
    for (std::size_t i = 0; i < 48; ++i) {
      cx += p.pts[i].first / 48;
      cy += p.pts[i].second / 48;
    }
    circle_centres.emplace_back(cx, cy);
  }
  std::size_t checked = 0;
  for (const auto& v : s.snapshots) {
    const auto row =
        std::find_if(rows.begin(), rows.end(), [&](const auto& r) { return r[0] == v.t; });
    ASSERT_NE(row, rows.end()) << v.t;
    for (std::size_t a = 0; a < v.wheel_centres.size(); ++a) {
      const std::string k = "axle" + std::to_string(a + 1);
      EXPECT_EQ(v.wheel_centres[a].x, (*row)[static_cast<std::size_t>(ci(k + "_x_m"))]);
      EXPECT_EQ(v.wheel_centres[a].y, (*row)[static_cast<std::size_t>(ci(k + "_elevation_m"))]);
      const auto expect = page(v.wheel_centres[a].x, v.wheel_centres[a].y);
      double best = 1e300;
      for (const auto& c : circle_centres)
        best = std::min(best, std::hypot(c.first - expect.first, c.second - expect.second));
      EXPECT_LT(best, 1.5) << v.label << " axle " << a + 1;
      ++checked;
    }
  }
  EXPECT_EQ(circle_centres.size(), checked);

  // The deepest rut in the window.
  std::ifstream bin(run / "bank.csv");
  std::getline(bin, header);
  double bx = 0, by = 0, depth = -1;
  for (std::string l; std::getline(bin, l);) {
    double x, o, c;
    char comma;
    std::stringstream ss(l);
    ss >> x >> comma >> o >> comma >> c;
    if (x >= s.x0 && x <= s.x1 && o - c > depth) {
      depth = o - c;
      bx = x;
      by = c;
    }
  }
  ASSERT_GT(depth, 0.005);  // the default run leaves a rut of centimetres
  const auto expect = page(bx, by);
  double best = 1e300;
  for (const Polyline& p : lines) {
    if (p.stroke != "#8C510A") continue;  // kRut
    for (const auto& q : p.pts)
      best = std::min(best, std::hypot(q.first - expect.first, q.second - expect.second));
  }
  EXPECT_LT(best, 1.5);
}

// bank.csv thinned (the default) or full (--bank-grid full; docs/formats.md, "bank.csv"): the
// same scene. Same window; both profiles reach the window's edges (a thinned file has no row
// near them on a straight stretch) and agree to the file's tolerance at every point drawn.
TEST_F(ReportTest, ThinnedAndFullBankGiveTheSameScene) {
  const fs::path thin = default_run(), full = dir_ / "full";
  ASSERT_EQ(sh(quote(EGRESS_SIM_EXE) + " " + quote((kSource / "studies/run.json").string()) +
               " --bank-grid full --out " + quote(full.string()) + " >/dev/null 2>&1"),
            0);
  ASSERT_LT(read_text(thin / "bank.csv").size(), read_text(full / "bank.csv").size());
  const egress::report::Scene a = egress::report::vehicle_scene(thin);
  const egress::report::Scene b = egress::report::vehicle_scene(full);
  constexpr double kTol = egress::io::kBankCsvTolerance;
  EXPECT_NEAR(a.x0, b.x0, kTol);
  EXPECT_NEAR(a.x1, b.x1, kTol);
  EXPECT_NEAR(a.y0, b.y0, kTol);
  EXPECT_NEAR(a.y1, b.y1, kTol);
  EXPECT_EQ(a.page_h, b.page_h);
  const auto rows = [](const egress::report::Scene& s) {
    BankRows r;
    for (std::size_t i = 0; i < s.original.size(); ++i) {
      r.x.push_back(s.original[i].x);
      r.original.push_back(s.original[i].y);
      r.current.push_back(s.current.at(i).y);
      EXPECT_EQ(s.current[i].x, s.original[i].x);
    }
    return r;
  };
  const BankRows ra = rows(a), rb = rows(b);
  ASSERT_GE(ra.x.size(), 2u);
  ASSERT_LT(ra.x.size(), rb.x.size());
  EXPECT_EQ(ra.x.front(), a.x0);
  EXPECT_EQ(ra.x.back(), a.x1);
  EXPECT_EQ(rb.x.front(), b.x0);
  EXPECT_EQ(rb.x.back(), b.x1);
  EXPECT_LE(bank_interpolation_error(ra, rb), kTol);
}

TEST_F(ReportTest, SameInputSameSvgBytes) {
  const fs::path run = default_run();
  ASSERT_EQ(report(run), 0) << log_;
  const std::string a = read_text(run / "figures/vehicle_on_bank.svg") +
                        read_text(run / "figures/time_histories.svg");
  const std::string page1 = read_text(run / "report.html");
  ASSERT_EQ(report(run), 0) << log_;
  EXPECT_EQ(a, read_text(run / "figures/vehicle_on_bank.svg") +
                   read_text(run / "figures/time_histories.svg"));
  EXPECT_EQ(page1, read_text(run / "report.html"));
}

// The default study (studies/grid.json, 288 runs) and its report; then a real browser.
TEST_F(ReportTest, DefaultStudyReportAndBrowserScreenshot) {
  const fs::path out = dir_ / "grid";
  ASSERT_EQ(sh(quote((kBuild / "egress-study").string()) + " " +
               quote((kSource / "studies/grid.json").string()) + " --quiet --out " +
               quote(out.string()) + " >/dev/null 2>&1"),
            0);
  ASSERT_EQ(report(out), 0) << log_;
  const std::string html = read_text(out / "report.html");
  expect_self_contained(html);
  EXPECT_EQ(long_number_cell(html), "") << "a table number with more than 4 significant figures";
  for (const char* id : {"id=\"maps\"", "id=\"outcomes\"", "id=\"egress-times\"",
                         "id=\"provenance\"", "fig-map-1", "fig-map-2", "expanded_hash"}) {
    EXPECT_NE(html.find(id), std::string::npos) << id;
  }
  // The map annotates each cell: the 35 deg LETE sand cell egresses half of its runs.
  EXPECT_NE(svg_text(read_text(out / "figures/map_1.svg")).find("0.5"), std::string::npos);
  // Rules of the maps: the colour bar is labelled at its true ticks (not 0.3 and 0.8, PLplot's
  // one-decimal rounding of 0.25 and 0.75); the axes carry human labels with units, a
  // categorical axis says so.
  {
    std::vector<std::string> spans;
    const std::string svg = read_text(out / "figures/map_1.svg");
    for (std::size_t p = svg.find("<tspan"); p != std::string::npos;
         p = svg.find("<tspan", p + 1)) {
      const std::size_t s0 = svg.find('>', p) + 1;
      spans.push_back(decoded(svg.substr(s0, svg.find("</tspan>", s0) - s0)));
    }
    const auto has = [&](const std::string& t) {
      return std::find(spans.begin(), spans.end(), t) != spans.end();
    };
    EXPECT_TRUE(has("0.25") && has("0.75")) << "colour bar ticks";
    EXPECT_FALSE(has("0.3") || has("0.8")) << "rounded colour bar ticks";
    EXPECT_TRUE(has("bank slope [deg]")) << "map axis label";
    EXPECT_TRUE(has("soil (category)")) << "map axis label";
    EXPECT_TRUE(has("egress fraction [-]"));
  }

  EXPECT_GT(expect_table_font_sizes(out / "figures"), 100u);
  EXPECT_GT(expect_no_text_overlap(out / "figures", dir_ / "measure"), 100u);

  // Headless Chromium renders the page (CI installs Debian's chromium).
  const fs::path shot = dir_ / "shot.png";
  const std::string cmd =
      "chromium --headless --no-sandbox --disable-gpu --no-first-run --disable-extensions "
      "--disable-background-networking --disable-sync --disable-dev-shm-usage --hide-scrollbars "
      "--user-data-dir=" +
      quote((dir_ / "chrome").string()) +
      " --window-size=1024,1400 --screenshot=" + quote(shot.string()) + " " +
      quote("file://" + (out / "report.html").string()) + " >" +
      quote((dir_ / "chrome.log").string()) + " 2>&1";
  ASSERT_EQ(sh(cmd), 0) << read_text(dir_ / "chrome.log");
  ASSERT_TRUE(fs::exists(shot)) << read_text(dir_ / "chrome.log");
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&img, shot.c_str()));
  img.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> px(PNG_IMAGE_SIZE(img));
  ASSERT_TRUE(png_image_finish_read(&img, nullptr, px.data(), 0, nullptr));
  const auto W = static_cast<int>(img.width), H = static_cast<int>(img.height);
  ASSERT_GE(H, 1000);
  long non_white = 0, map_above = 0, map_below = 0;
  int map_top = H, map_bottom = 0;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const unsigned char* p = &px[3 * (static_cast<std::size_t>(y) * W + x)];
      if (p[0] < 245 || p[1] < 245 || p[2] < 245) ++non_white;
      // The map's end colours: navy (0, 32, 77) for 0, yellow (253, 231, 55) for 1.
      const bool navy =
          std::abs(p[0] - 0) < 20 && std::abs(p[1] - 32) < 20 && std::abs(p[2] - 77) < 20;
      const bool yellow =
          std::abs(p[0] - 253) < 20 && std::abs(p[1] - 231) < 20 && std::abs(p[2] - 55) < 25;
      if (navy || yellow) {
        (y < 110 ? map_above : map_below)++;
        map_top = std::min(map_top, y);
        map_bottom = std::max(map_bottom, y);
      }
    }
  }
  EXPECT_GT(non_white, static_cast<long>(W) * H / 20)
      << "blank screenshot";  // a page of figures: >> 5 %
  // The first map, the answer, sits right under the design table ("What was studied": its
  // key/value rows and one row per factor), within the first screen. Bounds: the header ends at
  // 96 px (+ margin: 110); the design table of the grid's five factors takes about 300 px, and
  // the first map's cells start below the "Go/no-go maps" heading, about 470 px down, so 700
  // leaves room for font differences and is still the first screen (1400 px); its navy and
  // yellow cells cover about 150 000 px at this width, so 20 000 only rules out a stray icon or
  // text; the two maps together span about 700 px (900: room, and not the whole page).
  EXPECT_EQ(map_above, 0);
  EXPECT_GT(map_below, 20000);
  EXPECT_GT(map_top, 110);
  EXPECT_LT(map_top, 700);
  EXPECT_LT(map_bottom - map_top, 900);
  png_image_free(&img);
}

// Numbers never break inside a token: the report of an uncertain design (its probability table
// has 20 columns), in a window narrow enough that the tables cannot fit (480 px), has every
// numeric cell of every table laid out by the browser on one line (the page's script counts the
// distinct line tops of each cell's text). With the former style (overflow-wrap: anywhere) 7 of
// this page's 61 numeric cells broke (72 of 146 in studies/probability.json's report), a 0.9688
// reading 0.96 / 88.
TEST_F(ReportTest, TableNumbersNeverBreakInABrowser) {
  const fs::path out = dir_ / "uncertain";
  ASSERT_EQ(sh(quote((kBuild / "egress-study").string()) + " " +
               quote((kSource / "tests/study/analysis_data/uncertain_random.json").string()) +
               " --quiet --out " + quote(out.string()) + " >/dev/null 2>&1"),
            0);
  ASSERT_EQ(report(out), 0) << log_;
  std::string probe = read_text(out / "report.html");
  const std::string script =
      "<script>let n=0,bad=0;for(const td of document.querySelectorAll('td')){"
      "const t=td.textContent.trim();if(!/^[-+0-9.eE\\[\\], %/=]+$/.test(t)||!/[0-9]/.test(t))"
      "continue;n++;const r=document.createRange();r.selectNodeContents(td);"
      "const tops=new Set(Array.from(r.getClientRects()).map(x=>Math.round(x.top)));"
      "if(tops.size>1)bad++;}document.title='numeric cells '+n+' broken '+bad;</script>";
  probe.insert(probe.rfind("</body>"), script);
  write_text(dir_ / "probe.html", probe);
  const std::string dump =
      "chromium --headless --no-sandbox --disable-gpu --no-first-run --disable-extensions "
      "--disable-background-networking --disable-sync --disable-dev-shm-usage "
      "--user-data-dir=" +
      quote((dir_ / "chrome2").string()) + " --window-size=480,800 --dump-dom " +
      quote("file://" + (dir_ / "probe.html").string()) + " >" +
      quote((dir_ / "dom.html").string()) + " 2>" + quote((dir_ / "chrome2.log").string());
  ASSERT_EQ(sh(dump), 0) << read_text(dir_ / "chrome2.log");
  const std::string dom = read_text(dir_ / "dom.html");
  const std::size_t t0 = dom.find("<title>"), t1 = dom.find("</title>");
  ASSERT_NE(t0, std::string::npos);
  const std::string title = dom.substr(t0 + 7, t1 - t0 - 7);
  long cells = -1, broken = -1;
  ASSERT_EQ(std::sscanf(title.c_str(), "numeric cells %ld broken %ld", &cells, &broken), 2)
      << title;
  EXPECT_GT(cells, 40) << title;
  EXPECT_EQ(broken, 0) << title;
}

// A study over every bundled soil (23 categories with long names) and gears given as 4, 2, 3:
// the outcome-by-level panels and the gear x soil map number the soils' bars and columns (their
// names would overlap: 1000 points hold 23 of them only as numbers) and give the key in the
// caption, the panels sort the numeric levels, and no text of any figure overlaps another as
// Chromium lays them out. Before, the panel showed the first 12 soils with overlapping names
// and the gears as 4, 2, 3, and the map's soil names overlapped.
TEST_F(ReportTest, StudyReportNumbersManyCategoriesAndSortsNumericLevels) {
  json soils = json::array();
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kSource / "studies/soils")) {
    soils.push_back(e.path().string());
    names.push_back(json::parse(read_text(e.path()))["name"].get<std::string>());
  }
  ASSERT_GE(soils.size(), 20u);
  const json design = {
      {"name", "many_soils"},
      {"base", (kSource / "studies/run.json").string()},
      {"factors",
       {{{"name", "soil"}, {"path", "/bank/soil_zones/0/soil"}, {"values", soils}},
        {{"name", "highest_gear"}, {"path", "/driver/highest_gear"}, {"values", {4, 2, 3}}},
        {{"name", "time_limit_s"}, {"path", "/simulation/time_limit_s"}, {"values", {1.0}}}}},
      {"maps", json::array({json::array({"highest_gear", "soil"})})}};
  const fs::path file = dir_ / "many_soils.json", out = dir_ / "many_soils";
  std::ofstream(file) << design.dump(1);
  ASSERT_EQ(sh(quote((kBuild / "egress-study").string()) + " " + quote(file.string()) +
               " --quiet --no-warnings --out " + quote(out.string()) + " >/dev/null 2>&1"),
            0);
  ASSERT_EQ(report(out), 0) << log_;

  std::vector<std::string> spans;
  const std::string svg = read_text(out / "figures/outcomes_by_level.svg");
  for (std::size_t p = svg.find("<tspan"); p != std::string::npos; p = svg.find("<tspan", p + 1)) {
    const std::size_t s0 = svg.find('>', p) + 1;
    spans.push_back(decoded(svg.substr(s0, svg.find("</tspan>", s0) - s0)));
  }
  // Every soil's bar is numbered 1..n, and the caption names them in that order.
  for (std::size_t i = 1; i <= soils.size(); ++i)
    EXPECT_NE(std::find(spans.begin(), spans.end(), std::to_string(i)), spans.end()) << i;
  const std::string html = read_text(out / "report.html");
  const std::size_t key = html.find("soil (category) by bar: 1 ");
  ASSERT_NE(key, std::string::npos);
  for (const std::string& n : names) EXPECT_NE(html.find(n, key), std::string::npos) << n;
  // The go/no-go map numbers its soil columns the same way, the key in its caption.
  {
    const std::string map = svg_text(read_text(out / "figures/map_1.svg"));
    EXPECT_EQ(map.find("Sandy loam"), std::string::npos) << "soil names under the map";
    const std::size_t mkey = html.find("soil (category) by column: 1 ");
    ASSERT_NE(mkey, std::string::npos);
    for (const std::string& n : names) EXPECT_NE(html.find(n, mkey), std::string::npos) << n;
  }
  // The gears' bars in increasing order: the panel's labels follow its axis label.
  const auto g = std::find(spans.begin(), spans.end(), "highest gear [-]");
  ASSERT_TRUE(g != spans.end() && spans.end() - g > 3);
  EXPECT_EQ((std::vector<std::string>(g + 1, g + 4)), (std::vector<std::string>{"2", "3", "4"}));

  EXPECT_GT(expect_no_text_overlap(out / "figures", dir_ / "measure"), 40u);
}

// The default optimisation (studies/driver.json) with a budget of 30 evaluations (the minimum
// for its 15 gear combinations is 29), then the same folder made older and partial.
TEST_F(ReportTest, DefaultOptimisationReport) {
  const fs::path out = dir_ / "opt";
  ASSERT_EQ(sh(quote((kBuild / "egress-optimize").string()) + " " +
               quote((kSource / "studies/driver.json").string()) +
               " --quiet --max-evaluations 30 --out " + quote(out.string()) + " >/dev/null 2>&1"),
            0);
  ASSERT_EQ(egress::report::detect(out), egress::report::FolderKind::optimisation);
  ASSERT_EQ(report(out), 0) << log_;
  const std::string html = read_text(out / "report.html");
  expect_self_contained(html);
  for (const char* id :
       {"id=\"summary\"", "id=\"recommended-driver\"", "id=\"scenario-set\"", "id=\"tied\"",
        "id=\"no-effect\"", "id=\"ranking\"", "id=\"combinations\"", "id=\"objective\"",
        "id=\"scenarios\"", "id=\"provenance\"", "baseline outcome", "fig-combinations"}) {
    EXPECT_NE(html.find(id), std::string::npos) << id;
  }
  // The answer first: the recommendation leads, before the definitions and the search.
  EXPECT_LT(html.find("id=\"summary\""), html.find("id=\"ranking\""));
  EXPECT_LT(html.find("id=\"ranking\""), html.find("id=\"combinations\""));
  EXPECT_LT(html.find("id=\"combinations\""), html.find("id=\"objective\""));
  EXPECT_EQ(count(html, "<svg"), 3u);
  EXPECT_EQ(html.find("Incomplete folder"), std::string::npos) << "a complete folder has no notes";

  // The numbers of best.json: the estimates with their intervals, the ties, the no-effect names.
  const json best = json::parse(read_text(out / "best.json"));
  const auto interval = [](const json& e) {
    char buf[120];
    std::snprintf(buf, sizeof buf, "%ld/%ld = %.2f [%.2f, %.2f]", e.at("successes").get<long>(),
                  e.at("scenarios").get<long>(), e.at("p").get<double>(), e.at("lo").get<double>(),
                  e.at("hi").get<double>());
    return std::string(buf);
  };
  for (const json* e : {&best.at("training"), &best.at("baseline").at("training")})
    EXPECT_NE(html.find(interval(*e)), std::string::npos) << interval(*e);
  if (best.at("validation").is_object()) {
    EXPECT_NE(html.find(interval(best["validation"])), std::string::npos);
  }
  const std::size_t tied = html.find("id=\"tied\"");
  ASSERT_NE(tied, std::string::npos);
  EXPECT_NE(html.substr(tied, 200).find(std::to_string(best.at("tied_count").get<long>()) +
                                        " evaluated strategies"),
            std::string::npos)
      << html.substr(tied, 200);
  const std::size_t none = html.find("id=\"no-effect\"");
  ASSERT_NE(none, std::string::npos);
  const std::string none_text = html.substr(none, html.find("</p>", none) - none);
  for (const json& name : best.at("no_effect"))
    EXPECT_NE(none_text.find("<code>" + name.get<std::string>() + "</code>"), std::string::npos)
        << name;
  // The studied set: population (studies/driver.json has no uncertain factor).
  ASSERT_TRUE(best["training"].at("population").get<bool>());
  EXPECT_NE(html.find("the whole population"), std::string::npos);
  // The recommended driver in words, from best_driver.json.
  const json driver = json::parse(read_text(out / "best_driver.json"));
  const std::string gears =
      driver.at("lowest_gear") == driver.at("highest_gear")
          ? "gear " + std::to_string(driver["lowest_gear"].get<int>()) + " only"
          : "gears " + std::to_string(driver["lowest_gear"].get<int>()) + " to " +
                std::to_string(driver["highest_gear"].get<int>()) + ", starting in " +
                std::to_string(driver.at("start_gear").get<int>());
  EXPECT_NE(html.find("<b>Recommended driver:</b> " + gears), std::string::npos) << gears;
  // The ranking's numbers come from the manifest, not from the code.
  const json manifest = json::parse(read_text(out / "manifest.json"));
  char eps[64];
  std::snprintf(eps, sizeof eps, "%.4g",
                manifest.at("algorithm").at("secondary_weight").get<double>());
  EXPECT_NE(html.find(std::string("&epsilon; = ") + eps), std::string::npos) << eps;
  // One row per gear combination of the manifest; scenarios named by their factor values.
  for (const json& c : manifest.at("gear_combinations"))
    EXPECT_NE(html.find("<td>" + c.at("gears").get<std::string>() + "</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>bank slope 30 deg, LETE sand, water level 0 m</td>"), std::string::npos);
  EXPECT_EQ(long_number_cell(html), "") << "a table number with more than 4 significant figures";
  EXPECT_GT(expect_table_font_sizes(out / "figures"), 20u);
  EXPECT_GT(expect_no_text_overlap(out / "figures", dir_ / "measure"), 20u);

  // An older folder (best.json and manifest.json without the new keys, evaluations.csv with
  // the old columns) and a partial one (evaluations.csv only, its last row torn): reported,
  // saying what is missing.
  const fs::path old = dir_ / "old";
  fs::create_directories(old);
  fs::copy_file(out / "comparison.csv", old / "comparison.csv");
  json old_best = best;
  for (const char* k : {"training", "validation", "scenario_set", "tied_count", "simplest",
                        "no_effect", "probed", "validated", "margin_m_s"})
    old_best.erase(k);
  std::ofstream(old / "best.json") << old_best.dump(1);
  json old_manifest = manifest;
  old_manifest.erase("ranking");
  old_manifest.erase("gear_combinations");
  std::ofstream(old / "manifest.json") << old_manifest.dump(1);
  {
    std::istringstream in(read_text(out / "evaluations.csv"));
    std::ofstream ev(old / "evaluations.csv");
    std::string line;
    std::vector<std::size_t> keep;  // the old columns, found by name in the header
    for (int i = 0; i < 20 && std::getline(in, line); ++i) {
      std::vector<std::string> f;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
      if (i == 0) {
        for (const char* c : {"eval_id", "phase", "status", "lowest_gear", "highest_gear",
                              "start_gear", "objective", "success_fraction", "successes"}) {
          const auto it = std::find(f.begin(), f.end(), c);
          ASSERT_NE(it, f.end()) << c;
          keep.push_back(static_cast<std::size_t>(it - f.begin()));
        }
      }
      for (std::size_t k = 0; k < keep.size(); ++k)
        ev << (k == 0 ? "" : ",") << (keep[k] < f.size() ? f[keep[k]] : "");
      ev << '\n';
    }
  }
  ASSERT_EQ(report(old), 0) << log_;
  const std::string old_html = read_text(old / "report.html");
  expect_self_contained(old_html);
  for (const char* s : {"best.json lacks training", "no ranking settings", "recounted from",
                        "id=\"combinations\"", "id=\"objective\"", "id=\"scenarios\""})
    EXPECT_NE(old_html.find(s), std::string::npos) << s;

  const fs::path partial = dir_ / "partial_opt";
  fs::create_directories(partial);
  {
    const std::string ev = read_text(out / "evaluations.csv");
    std::ofstream(partial / "evaluations.csv") << ev.substr(0, ev.size() / 3);
  }
  ASSERT_EQ(report(partial), 0) << log_;
  const std::string part_html = read_text(partial / "report.html");
  expect_self_contained(part_html);
  for (const char* s : {"No recommendation yet", "best.json is missing", "manifest.json is missing",
                        "id=\"combinations\"", "id=\"objective\""})
    EXPECT_NE(part_html.find(s), std::string::npos) << s;
  EXPECT_EQ(long_number_cell(part_html), "");
}

// Bad and partial folders: a clear message (exit 2) or a report of what is there.
TEST_F(ReportTest, BadAndPartialFolders) {
  EXPECT_EQ(report(dir_ / "missing"), 2);
  EXPECT_NE(log_.find("not a folder"), std::string::npos) << log_;
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(report(dir_ / "empty"), 2);
  EXPECT_NE(log_.find("not an output folder"), std::string::npos) << log_;

  // A run folder without its bank and inputs: the histories and a note.
  const fs::path run = default_run();
  fs::remove(run / "bank.csv");
  fs::remove(run / "inputs.json");
  ASSERT_EQ(report(run), 0) << log_;
  EXPECT_NE(read_text(run / "report.html").find("inputs.json is missing"), std::string::npos);
  EXPECT_NE(read_text(run / "report.html").find("id=\"time-histories\""), std::string::npos);

  // A run that never reaches the bank (first_contact_time_s is null): reported.
  const fs::path shortrun = dir_ / "short";
  ASSERT_EQ(sh(quote(EGRESS_SIM_EXE) + " " + quote((kSource / "studies/run.json").string()) +
               " --set /simulation/time_limit_s=0.5 --out " + quote(shortrun.string()) +
               " >/dev/null 2>&1"),
            0);
  ASSERT_TRUE(json::parse(read_text(shortrun / "summary.json"))["first_contact_time_s"].is_null());
  EXPECT_EQ(report(shortrun), 0) << log_;

  // A journal without a run_id column: a message, no crash.
  const fs::path badj = dir_ / "badjournal";
  fs::create_directories(badj);
  std::ofstream(badj / "journal.csv") << "# egress-study journal v1\na,b\n1,2\n";
  EXPECT_EQ(report(badj), 2);
  EXPECT_NE(log_.find("run_id"), std::string::npos) << log_;

  // Malformed JSON: a message naming the file, no crash.
  const fs::path bad = dir_ / "bad";
  fs::create_directories(bad);
  std::ofstream(bad / "summary.json") << "{ not json";
  EXPECT_EQ(report(bad), 2);
  EXPECT_NE(log_.find("summary.json"), std::string::npos) << log_;

  // An interrupted study: summary.partial.csv, reported with a note.
  const fs::path st = dir_ / "partial";
  const std::string design = (kSource / "tests/study/runner_data/design_slow.json").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl((kBuild / "egress-study").c_str(), "egress-study", design.c_str(), "--out", st.c_str(),
          "-j", "1", "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0;
       i < 3000 && !(fs::exists(st / "journal.csv") && fs::file_size(st / "journal.csv") > 2000);
       ++i) {
    usleep(10000);
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(fs::exists(st / "summary.partial.csv"));
  ASSERT_EQ(report(st), 0) << log_;
  EXPECT_NE(read_text(st / "report.html").find("interrupted"), std::string::npos);

  // A study still running (journal only, torn last line).
  fs::remove(st / "summary.partial.csv");
  fs::remove(st / "manifest.json");
  std::ofstream(st / "journal.csv", std::ios::app) << "999,1";
  ASSERT_EQ(report(st), 0) << log_;
  EXPECT_NE(read_text(st / "report.html").find("still running"), std::string::npos);
}

}  // namespace

// plexit() is exported by libplplot but declared only in its private header plplotP.h.
extern "C" void plexit(const char* errormsg);

namespace {

// PLplot's fatal errors end in plexit(), which would exit the process: render() turns them into
// a PlotError and removes the half-written file; the next figure draws normally. A figure that
// cannot be created is a FigureWriteError naming the file, before PLplot is involved.
TEST(ReportRender, PlplotErrorsAreExceptionsNotAnExit) {
  namespace rep = egress::report;
  const fs::path dir = fs::temp_directory_path() / ("egress_render_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  EXPECT_THROW(
      rep::render(dir, "broken", "t", 300, 200, [] { plexit("test: a fatal PLplot error"); }),
      rep::PlotError);
  EXPECT_FALSE(fs::exists(dir / "broken.svg.tmp"));
  EXPECT_FALSE(fs::exists(dir / "broken.svg"));
  const rep::FigureFiles ok = rep::render(dir, "fine", "t", 300, 200, [] {
    rep::panel({.x0 = 0.1, .x1 = 0.9, .y0 = 0.1, .y1 = 0.9}, {.x0 = 0, .x1 = 1, .y0 = 0, .y1 = 1},
               "x [m]", "y [m]", "");
  });
  EXPECT_NE(ok.svg.find("<svg"), std::string::npos);
  // A non-fatal PLplot error (plabort: invalid window limits) fails the figure too, with its
  // message.
  try {
    rep::render(dir, "badwindow", "t", 300, 200, [] { plwind(0, 0, 0, 0); });
    ADD_FAILURE() << "no PlotError for an invalid window";
  } catch (const rep::PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("plwind"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "a_file") << "x";
  EXPECT_THROW(rep::render(dir / "a_file", "x", "t", 300, 200, [] {}), rep::FigureWriteError);
  fs::remove_all(dir);
}

}  // namespace

namespace {

// Rule: the reports' tables of the analyses' files head their columns in words with units, not
// with the files' column names; the factor columns as the figures label them.
TEST(ReportLabels, AnalysisColumnsAreHeadedInWordsWithUnits) {
  namespace rep = egress::report;
  EXPECT_EQ(rep::column_heading("critical_slope_deg_lo"), "critical bank slope, low end [deg]");
  EXPECT_EQ(rep::column_heading("critical_slope_deg_hi"), "critical bank slope, high end [deg]");
  EXPECT_EQ(rep::column_heading("critical_slope_deg"), "critical bank slope [deg]");
  EXPECT_EQ(rep::column_heading("p_egress"), "egress probability [-]");
  EXPECT_EQ(rep::column_heading("n_high_centred"), "high centred runs");
  EXPECT_EQ(rep::column_heading("S1_n4"), "S1 at N/4 [-]");
  EXPECT_EQ(rep::column_heading("egress_time_s_q50"), "egress time, median [s]");
  EXPECT_EQ(rep::column_heading("water_level_m"), rep::human_label("water_level_m"));
  // Every column the analyses write gets a heading that is not its own name.
  for (const char* c : {"critical_lo",
                        "critical_hi",
                        "outcome_lo",
                        "outcome_hi",
                        "S1",
                        "S1_lo",
                        "S1_hi",
                        "ST",
                        "ST_lo",
                        "ST_hi",
                        "S1_excludes_0",
                        "ST_excludes_0",
                        "ST_rank",
                        "ST_rank_resolved",
                        "S1_n2",
                        "ST_n2",
                        "ST_n4",
                        "p_lo",
                        "p_hi",
                        "p_se",
                        "interval",
                        "egressed",
                        "egress_time_s_q05",
                        "egress_time_s_q95",
                        "base_sample",
                        "point"}) {
    EXPECT_NE(rep::column_heading(c), c) << c;
  }
}

// Rule: every axis label of a factor has a unit or says it is a category; one table gives
// them, and a design's own "Label [unit]" name overrides it.
TEST(ReportLabels, EveryFactorOfTheBundledDesignsHasAUnitOrIsACategory) {
  namespace rep = egress::report;
  EXPECT_EQ(rep::human_label("/bank/parametric/slope_deg"), "bank slope [deg]");
  EXPECT_EQ(rep::human_label("slope_deg"), "bank slope [deg]");
  EXPECT_EQ(rep::human_label("bank.parametric.slope_deg"), "bank slope [deg]");
  EXPECT_EQ(rep::human_label("/bank/soil_zones/0/soil"), "soil (category)");
  EXPECT_EQ(rep::human_label("Bank slope [deg]"), "Bank slope [deg]");
  EXPECT_EQ(rep::human_label("/vehicle/axles/0/suspension/damping_rebound_N_s_per_m"),
            "damping rebound [N s/m]");
  const auto labelled = [](const std::string& l) {
    return (l.find(" [") != std::string::npos && l.back() == ']') ||
           l.find("(category)") != std::string::npos;
  };
  std::size_t factors = 0;
  for (const char* design : {"studies/grid.json", "studies/lhs.json"}) {
    const json d = json::parse(read_text(kSource / design));
    for (const json& f : d.at("factors")) {
      for (const char* key : {"name", "path"}) {
        if (!f.contains(key)) continue;
        const std::string label = rep::human_label(f[key].get<std::string>());
        EXPECT_TRUE(labelled(label)) << design << ": " << f[key] << " -> " << label;
        ++factors;
      }
    }
  }
  EXPECT_GT(factors, 4u);
}

}  // namespace
