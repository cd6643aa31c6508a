// egress-report on the outputs of a limit search, an uncertain design and a sensitivity design
// (written here by hand, in the formats of docs/study.md): each gets its figure, in SVG and
// PNG, and its section in report.html; the numbers drawn are those of the files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "egress/report/report.hpp"
#include "svg_checks.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace egress::test;

/// A study folder with a summary, a manifest and the given extra files.
fs::path study_folder(const std::string& manifest_extra) {
  const fs::path d = fresh_test_dir("egress_analysis_report_");
  write_text(d / "summary.csv",
             "run_id,soil,water_level_m,outcome,egress_time_s\n0,a,0,egressed,5\n1,a,0.5,stuck,\n"
             "2,b,0,egressed,6\n3,b,0.5,egressed,7\n");
  write_text(d / "manifest.json",
             "{\"design_name\": \"t\", \"runs_total\": 4" + manifest_extra + "}\n");
  return d;
}

/// The text of an SVG's <tspan> elements, PLplot's character references (&#xNN;) decoded.
std::string svg_text(const std::string& svg) {
  std::string out;
  for (std::size_t p = svg.find("<tspan"); p != std::string::npos; p = svg.find("<tspan", p + 1)) {
    const std::size_t s0 = svg.find('>', p) + 1, s1 = svg.find("</tspan>", s0);
    const std::string t = svg.substr(s0, s1 - s0);
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t.compare(i, 3, "&#x") == 0) {
        const std::size_t e = t.find(';', i);
        out += static_cast<char>(std::strtol(t.substr(i + 3, e - i - 3).c_str(), nullptr, 16));
        i = e;
      } else {
        out += t[i];
      }
    }
  }
  return out;
}

/// "lo,hi,egressed,stuck,5,true,ok,lo..hi egressed>stuck,lo,hi,mid,no": a bracketed point's
/// limits.csv fields from critical_lo on.
std::string fmt_pair(double lo, double hi) {
  std::ostringstream o;
  o << lo << "," << hi << ",egressed,stuck,5,true,ok," << lo << ".." << hi << " egressed>stuck,"
    << lo << "," << hi << "," << 0.5 * (lo + hi) << ",no";
  return o.str();
}

/// A soil name longer than a legend line (wrapped onto two).
const std::string kLongSoil = "Sandy loam, 23 % moisture (Michigan)";

int report(const fs::path& d, std::string& log_text) {
  std::ostringstream log;
  const int code = egress::test::report_exit_code(d, {}, log);
  log_text = log.str();
  return code;
}

TEST(AnalysisReport, LimitCurvesProbabilityMapAndSensitivityBars) {
  const fs::path d = study_folder(R"(, "analysis": {"type": "limit", "column": "slope_deg"},
    "maps": [{"a": "soil", "b": "water_level_m", "facet": "x"}], "map_files": ["maps/soil__water_level_m__x_1.csv"])");
  write_text(d / "limits.csv",
             "soil,water_level_m,critical_lo,critical_hi,outcome_lo,outcome_hi,runs,monotone,"
             "status,transitions\n"
             "\"" +
                 kLongSoil +
                 "\",0,28.28125,28.4375,egressed,stuck,13,true,ok,"
                 "28.28125..28.4375 egressed>stuck\n\"" +
                 kLongSoil +
                 "\",0.5,34.84375,35,egressed,stuck,13,true,ok,34.84375..35 egressed>stuck\n"
                 "b,0,,,egressed,egressed,8,true,no transition in range,\n");
  write_text(d / "probability.csv",
             "slope_deg,water_level_m,runs,egressed,p_egress,p_lo,p_hi\n20,0,32,31,0.96875,0."
             "8425573617998744,0.9944621398359969\n"
             "30,0,32,10,0.3125,0.17952541633609737,0.48566678300955407\n");
  write_text(d / "sensitivity.csv",
             "factor,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi\nslope_deg,0.15,-0.07,0.39,0.43,0.32,0.57\nphi,"
             "0.22,-0.1,0.5,0.67,0.53,0.82\n");
  fs::create_directories(d / "maps");
  write_text(d / "maps/soil__water_level_m__x_1.csv", "soil\\water_level_m,0,0.5\na,1,0\nb,1,1\n");
  std::string log;
  ASSERT_EQ(report(d, log), 0) << log;
  for (const char* f :
       {"limit_curves", "probability_map", "sensitivity_bars", "conditioned_map_1"}) {
    EXPECT_TRUE(fs::exists(d / "figures" / (std::string(f) + ".svg"))) << f;
    EXPECT_TRUE(fs::exists(d / "figures" / (std::string(f) + ".png"))) << f;
  }
  const std::string html = read_text(d / "report.html");
  for (const char* id :
       {"id=\"limits\"", "id=\"probability\"", "id=\"sensitivity\"", "id=\"conditioned-maps\""}) {
    EXPECT_NE(html.find(id), std::string::npos) << id;
  }
  // The limit's y axis names the limit factor by its human label and unit, the x axis too; the
  // series' long names are whole in the legend (over two lines); the flagged combination is
  // counted in the caption.
  const std::string svg = svg_text(read_text(d / "figures" / "limit_curves.svg"));
  EXPECT_NE(svg.find("critical bank slope [deg]"), std::string::npos) << svg;
  EXPECT_NE(svg.find("water level [m]"), std::string::npos) << svg;
  // A limit search's runs are bisection points, not chosen levels: no outcome-by-level bars, no
  // egress-time histogram, only the counts.
  EXPECT_EQ(html.find("id=\"egress-times\""), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "figures" / "outcomes_by_level.svg"));
  // Each computed point names its failure mode (the bracket's outcome that is not egressed).
  EXPECT_NE(svg.find("stuck"), std::string::npos) << svg;
  {
    const std::vector<std::string> spans = svg_spans(read_text(d / "figures" / "limit_curves.svg"));
    bool whole = false;
    for (std::size_t i = 0; i + 1 < spans.size(); ++i)
      whole = whole || spans[i] + " " + spans[i + 1] == kLongSoil;
    EXPECT_TRUE(whole) << "legend entry not whole: " << kLongSoil;
  }
  EXPECT_NE(html.find("1 flagged in the table"), std::string::npos);
  // The tables head their columns in words with units (column_heading), not with CSV names.
  EXPECT_NE(html.find("<th>critical value, low end</th>"), std::string::npos);
  EXPECT_NE(html.find("<th>egress probability [-]</th>"), std::string::npos);
  EXPECT_NE(html.find("<th>total-effect index ST [-]</th>"), std::string::npos);
  EXPECT_EQ(html.find("<th>p_egress</th>"), std::string::npos);
  // The Wilson interval of a cell is printed with it (3 significant digits).
  EXPECT_NE(svg_text(read_text(d / "figures" / "probability_map.svg")).find("[0.18, 0.486]"),
            std::string::npos);
  EXPECT_GT(expect_table_font_sizes(d / "figures"), 50u);
  EXPECT_GT(expect_no_text_overlap(d / "figures", d / "measure"), 50u);
  fs::remove_all(d);
}

// The report says what was studied before anything else: the manifest's design (kind, runs,
// vehicle, driver, seed; each factor with its levels, distribution or limit range).
TEST(AnalysisReport, DesignTableComesFirst) {
  const fs::path d = study_folder(R"(, "design": {"kind": "uncertain", "runs": 4, "seed": 7,
    "vehicle": "M151", "driver": "Hysteresis", "samples_per_combination": 2, "sampling": "sobol",
    "scramblings": 2, "factors": [{"name": "soil", "path": "/bank/soil_zones/0/soil",
    "levels": ["a", "b"], "level_count": 2}, {"name": "phi", "path": "/x/phi",
    "distribution": {"type": "normal", "mean": 35, "sd": 2, "truncate": [28, 42]}}]})");
  std::string log;
  ASSERT_EQ(report(d, log), 0) << log;
  const std::string html = read_text(d / "report.html");
  const std::size_t design = html.find("id=\"design\""), maps = html.find("id=\"outcomes\"");
  ASSERT_NE(design, std::string::npos);
  EXPECT_LT(design, maps);
  for (const char* text : {"M151", "Hysteresis", "uncertain", "a, b",
                           "normal, mean 35, sd 2, truncated to [28, 42]", "/x/phi"}) {
    EXPECT_NE(html.find(text), std::string::npos) << text;
  }
  fs::remove_all(d);
}

TEST(AnalysisReport, NoAnalysisFilesNoSections) {
  const fs::path d = study_folder("");
  std::string log;
  ASSERT_EQ(report(d, log), 0) << log;
  const std::string html = read_text(d / "report.html");
  EXPECT_EQ(html.find("id=\"limits\""), std::string::npos);
  EXPECT_EQ(html.find("id=\"sensitivity\""), std::string::npos);
  fs::remove_all(d);
}

// Rule: category labels of a map are shown whole, on rows as on columns: a long soil name
// wraps onto two lines at a space (no cut, no "~"), and the rows' labels, the axis label beyond
// them and the cells' text do not overlap as Chromium renders them.
TEST(AnalysisReport, MapRowLabelsAreWholeSoilNames) {
  const std::vector<std::string> soils = {"Sandy loam, 23 % moisture (Michigan)", "LETE sand",
                                          "Clayey soil (Thailand), 55 % moisture",
                                          "Heavy clay (Vicksburg), 40 % moisture"};
  const fs::path d = fresh_test_dir("egress_analysis_report_");
  std::string summary = "run_id,soil,water_level_m,outcome,egress_time_s\n";
  int id = 0;
  for (const std::string& soil : soils) {
    for (const char* water : {"0", "0.5"}) {
      summary += std::to_string(id) + ",\"" + soil + "\"," + water +
                 (id % 3 == 2 ? ",stuck,\n" : ",egressed,5.5\n");
      ++id;
    }
  }
  write_text(d / "summary.csv", summary);
  write_text(
      d / "manifest.json",
      R"({"design_name": "rows", "runs_total": 8, "maps": [{"a": "soil", "b": "water_level_m"}]})");
  std::string log;
  ASSERT_EQ(report(d, log), 0) << log;
  const std::vector<std::string> spans = svg_spans(read_text(d / "figures/map_1.svg"));
  for (const std::string& soil : soils) {
    bool whole = false;
    for (std::size_t i = 0; i < spans.size(); ++i) {
      whole = whole || spans[i] == soil ||
              (i + 1 < spans.size() && spans[i] + " " + spans[i + 1] == soil);
    }
    EXPECT_TRUE(whole) << "row label not shown whole: " << soil;
  }
  for (const std::string& s : spans) {
    EXPECT_TRUE(s.empty() || s.back() != '~') << "a cut label: " << s;
  }
  EXPECT_NE(std::find(spans.begin(), spans.end(), "soil (category)"), spans.end());
  EXPECT_GT(expect_no_text_overlap(d / "figures", d / "measure"), 20u);
  fs::remove_all(d);
}

}  // namespace

namespace {

// A sensitivity design whose output is the critical slope (docs/study.md): the section leads
// with the answer (which factor decides it, resolved or not) and draws the critical values of
// the A and B points as a histogram; limits.csv by Saltelli point gets no limit curves.
TEST(AnalysisReport, CriticalValueSensitivityLeadsWithTheAnswerAndItsHistogram) {
  const fs::path d = study_folder(R"(, "analysis": {"type": "sensitivity", "output": "limit"})");
  std::string limits =
      "point,base_sample,matrix,phi,c,critical_lo,critical_hi,outcome_lo,outcome_hi,runs,"
      "monotone,status,transitions,critical_slope_deg_lo,critical_slope_deg_hi,"
      "critical_slope_deg,censored\n";
  const char* m[] = {"A", "B", "AB_phi", "AB_c"};
  for (int p = 0; p < 16; ++p) {
    const double lo = 20.0 + p, hi = lo + 0.25;
    const bool censored = p == 15;
    limits += std::to_string(p) + "," + std::to_string(p / 4) + "," + m[p % 4] + ",35,9000," +
              (censored ? std::string(",,egressed,egressed,3,true,no transition in range,,,,40,to")
                        : fmt_pair(lo, hi)) +
              "\n";
  }
  write_text(d / "limits.csv", limits);
  write_text(d / "sensitivity.csv",
             "factor,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi,S1_excludes_0,ST_excludes_0,ST_rank,"
             "ST_rank_resolved\nphi,0.65,0.56,0.75,0.67,0.59,0.76,yes,yes,1,yes\n"
             "c,0.08,0.04,0.12,0.1,0.09,0.12,yes,yes,2,yes\n");
  std::string log;
  ASSERT_EQ(report(d, log), 0) << log;
  const std::string html = read_text(d / "report.html");
  const std::size_t lead = html.find("<b>phi decides most</b> of the critical bank slope [deg]");
  ASSERT_NE(lead, std::string::npos) << html;
  EXPECT_NE(html.find("ST 0.67 [0.59, 0.76]", lead), std::string::npos);
  EXPECT_NE(html.find("resolved (its interval overlaps no other factor", lead), std::string::npos);
  EXPECT_LT(lead, html.find("fig-sensitivity"));  // before the bars
  EXPECT_TRUE(fs::exists(d / "figures" / "critical_values.svg"));
  // 8 A and B points (rows 0, 1, 4, 5, ...), none censored among them (point 15 is AB_c).
  EXPECT_NE(html.find("the 8 A and B points"), std::string::npos) << html;
  EXPECT_NE(html.find("0 censored at the range's start, 0 at its end"), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "figures" / "limit_curves.svg"));
  fs::remove_all(d);
}

// An uncertain design's probability section says the sample size per cell and the interval
// method of its rows, in words.
TEST(AnalysisReport, ProbabilitySectionStatesRunsPerCellAndTheIntervalMethod) {
  const fs::path d = study_folder(R"(, "analysis": {"type": "probability"})");
  write_text(d / "probability.csv",
             "water_level_m,runs,egressed,p_egress,p_lo,p_hi,interval,p_se,scramblings\n"
             "0,64,40,0.625,0.55,0.70,student_t,0.03,8\n0.5,64,64,1,0.94,1,wilson_pooled,0,8\n");
  std::string log;
  ASSERT_EQ(report(d, log), 0) << log;
  const std::string html = read_text(d / "report.html");
  EXPECT_NE(html.find("rests on 64 sampled runs"), std::string::npos) << html;
  EXPECT_NE(html.find("95 % Student t interval over the 8 scramblings (8 - 1 degrees of freedom)"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("the pooled Wilson interval"), std::string::npos) << html;
  fs::remove_all(d);
}

}  // namespace
