// Internal pieces of egress-report, shared by its figure families: CSV tables (table.cpp), the
// PLplot figure wrapper and the font table (plot.cpp), map and category labels (plot_maps.cpp),
// human labels of input paths (labels.cpp), HTML (html.cpp); the reports' sections (report
// families: run_*.cpp, study_*.cpp, analysis_*.cpp, opt_report.cpp) at the end.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "egress/report/report.hpp"
#include "study/support.hpp"

namespace egress::report {

// ---- CSV tables

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  bool torn = false;  ///< the last record had no newline (a file being written)
  /// Column index, or -1.
  int col(const std::string& name) const;
  /// Number in row r, column c; NaN if empty or not a number.
  double num(std::size_t r, int c) const;
  const std::string& cell(std::size_t r, int c) const;
};

/// Reads a CSV file (RFC 4180); `skip` lines first (a journal's key line). Throws
/// std::runtime_error if it cannot be opened.
Table read_table(const std::filesystem::path& path, int skip = 0);

/// A JSON file, keys in the file's order (tables list them as written).
nlohmann::ordered_json read_json(const std::filesystem::path& path);

/// Levels of column c in order of first appearance.
std::vector<std::string> levels(const Table& t, int c);
/// True if the table has rows and every cell of column c is a number.
bool numeric_column(const Table& t, int c);
/// Median of the values (NaN if none).
double median(std::vector<double> v);

// ---- Figures (PLplot)

/// Colours of PLplot's cmap0 as set for every figure: Okabe-Ito (colour-blind safe) for
/// lines and categories, plus fills.
enum Colour : int {
  kWhite = 0,
  kBlack = 1,
  kOrange = 2,
  kSky = 3,
  kGreen = 4,
  kYellow = 5,
  kBlue = 6,
  kVermillion = 7,
  kPurple = 8,
  kGrey = 9,
  kWater = 10,
  kSoil1 = 11,
  kSoil2 = 12,
  kLightGrey = 13,
  kDarkGrey = 14,
  kRut = 15
};
/// The line colours in order of use (series 0, 1, ...).
int series_colour(std::size_t i);
/// RGB of a fraction in [0, 1] on the sequential map (cividis-like, colour-blind safe).
void fraction_rgb(double f, int& r, int& g, int& b);

/// A figure file that could not be written (egress-report exits 3 naming it).
struct FigureWriteError : std::runtime_error {
  FigureWriteError(std::string p, const std::string& why)
      : std::runtime_error(why), path(std::move(p)) {}
  std::string path;
};

/// PLplot reported an error while drawing (its abort or exit handler was called).
struct PlotError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct FigureFiles {
  std::string name;   ///< file stem, e.g. "vehicle_on_bank"
  std::string title;  ///< caption
  std::string svg;    ///< the SVG text (to inline)
};

/// Draws a figure twice, DIR/figures/<name>.svg (PLplot svg driver) and .png (pngcairo), on a
/// page of w x h points, white background, the project palette. `draw` makes PLplot calls.
/// A file that cannot be created: FigureWriteError, checked before PLplot opens it. PLplot's
/// own errors go to handlers set here (plsabort, plsexit) and become a PlotError instead of
/// messages on stderr and an exit of the process.
FigureFiles render(const std::filesystem::path& figures_dir, const std::string& name,
                   const std::string& title, double w, double h, const std::function<void()>& draw);

/// What a piece of figure text is. Every text of every figure is drawn at the size of its
/// role (use_font); the sizes are one table, font_size().
enum class Font { title, axis_label, tick_label, legend, annotation, marker };
/// Character height of a role as the font-size of the figure's SVG text (page points = SVG user
/// units; every figure is 1000 points wide, so these are also the sizes on screen at the
/// report's width): title 16, axis label 15, tick label, legend and annotation (map cells,
/// snapshot labels) 13, marker symbols 12.
int font_size(Font f);
/// Sets PLplot's character height (plschr; for Font::marker the symbol height, plssym) to the
/// size of `f`, whatever the page size (PLplot's own default grows with the page).
void use_font(Font f);
/// Width [page points] that a text of `chars` characters takes at most at the size of `f`:
/// 0.62 em per character, above the widest average of the sans-serif fonts a browser or
/// cairo picks (DejaVu Sans: digits 0.64 em, lower case ~0.55, space 0.32; measured by the
/// browser test, tests/report).
double text_width_bound(Font f, std::size_t chars);

/// PLplot's character height at the size of `f` [page points]: the unit of plmtex's
/// displacement (0.75 of the SVG font-size).
double char_height_pt(Font f);
/// The text of a map cell centred at (x, y) (world units: cells 1 wide and high), cell_w x
/// cell_h page points: `upper` and, below it, `lower` (if not empty), at the annotation size;
/// a line that does not fit in the cell is left out (the colour still shows the value).
/// The 50 % edge of a map of egress fractions frac[row][column] (rows: levels la, columns: lb):
/// on the cell boundaries between a cell at or above 0.5 and a neighbour below, only along
/// numeric axes (a contour would interpolate between categories such as soils). In the current
/// map window.
void draw_fraction_edge(const std::vector<std::string>& la, const std::vector<std::string>& lb,
                        const std::vector<std::vector<double>>& frac);
/// The egress-fraction colour bar right of a map whose viewport spans [vy0, vy1] vertically.
void draw_fraction_colour_bar(double vy0, double vy1);
/// A map cell's upper line: the fraction with the cell's run count, "0.5 (4 runs)", shortened
/// to "0.5 (4)" or "0.5" where the cell is too narrow; "no runs" for NaN.
std::string fraction_label(double f, long runs, double cell_w);
/// The size of a map cell on the page [points] (its text is fitted to it).
struct CellSize {
  double w, h;
};
void annotate_cell(double x, double y, const CellSize& cell, const std::string& upper,
                   const std::string& lower, int colour);

/// The labels category_axis_labels is to draw for categories `names` on an axis `pitch` page
/// points per category: the names where they fit (as it draws them: longer than 22 characters
/// on two lines, shorter ones staggered over two rows when `stagger`), else the numbers 1..n,
/// with " <axis> by <what>: 1 name; 2 name; ..." appended to `key` for the figure's caption
/// (names may hold commas: entries apart by semicolons).
std::vector<std::string> category_labels(const std::vector<std::string>& names, double pitch,
                                         bool stagger, const std::string& axis,
                                         const std::string& what, std::string& key);
/// A label split at the space nearest its middle when longer than 22 characters (the second
/// part empty if it is short or has no space), so that a long category name (a soil) is shown
/// whole on two lines.
std::pair<std::string, std::string> wrap_label(const std::string& s);
/// The left edge (page fraction, at least `min_vx0`) of a map whose row labels are `rows`
/// (wrapped by wrap_label) with the axis label beyond them on a page `w` points wide, and the
/// axis label's displacement (plmtex, in axis-label character heights).
struct MapMargin {
  double vx0 = 0.14, label_disp = 5.5;
};
MapMargin map_margin(const std::vector<std::string>& rows, double w, double min_vx0);
/// Row labels of the map in the current viewport (rows bottom to top), whole, wrapped onto two
/// lines either side of the row's middle; `plot_h` the viewport's height [page points].
void map_row_labels(const std::vector<std::string>& rows, double plot_h);
/// The frame of a horizontal bar chart with one labelled row per category (the optimisation
/// report's figures): viewport from mm.vx0 to 0.76 and from 70 points above the page's bottom to
/// 40 below its top, x from 0 to xmax, a light grid, the axes, the x label and "`category`
/// (category)" on the left, the row labels.
void category_bar_frame(const MapMargin& mm, double xmax, const std::vector<std::string>& rows,
                        const std::string& x_label, const std::string& category);
/// Category labels under a map or bar chart, whole: wrapped onto two lines when one is long, else
/// staggered on two lines when `stagger` (many short labels).
void category_axis_labels(const std::vector<std::string>& cols, bool stagger);

/// A panel's place on the page (plvpor): left, right, bottom and top edges as fractions of the
/// page's width and height. A struct, not four doubles, so that a call names each edge.
struct Viewport {
  double x0, x1, y0, y1;
};
/// The data a panel shows (plwind): its x and y ranges in the axes' units. Its own type, not
/// another Viewport, so that the two cannot be passed in each other's place.
struct Window {
  double x0, x1, y0, y1;
};
/// A panel: `window` drawn in `viewport`, a box with ticks and labels.
void panel(const Viewport& viewport, const Window& window, const std::string& xlabel,
           const std::string& ylabel, const std::string& title, bool x_numbers = true);
void line(const std::vector<double>& x, const std::vector<double>& y, int colour,
          double width = 1.5, int style = 1);
void fill_area(const std::vector<double>& x, const std::vector<double>& y, int colour);
/// A map cell centred on (x, y), 1 x 1, filled with the colour of fraction f (grey when f is
/// not finite); returns the colour its text is readable in (white on the dark end).
int fill_fraction_cell(double x, double y, double f);
void text(double x, double y, const std::string& s, double just = 0.5, int colour = kBlack,
          Font font = Font::annotation);
/// A legend entry, row k: in the margin right of the panel (outside the data) when the panel
/// leaves at least 0.225 of the page width there, else in the panel's top-left corner.
void legend(int k, const std::string& s, int colour, int style = 1);
/// A vertical error bar with caps (half width `cap`) at x from y0 to y1.
void error_bar(double x, double y0, double y1, double cap, int colour);
/// Height [points] of the page being drawn by render().
double plgpage_height();
/// min and max of the finite values (NaN pair if none).
std::pair<double, double> range_of(const std::vector<double>& v);
/// Pads a range by a fraction; a zero-width range becomes +-0.5 (or +-5 % of |v|).
std::pair<double, double> padded(std::pair<double, double> r, double frac = 0.05);

// ---- Labels

/// The human label with its unit of a factor column or input path: "/bank/parametric/slope_deg"
/// or "slope_deg" -> "bank slope [deg]"; a known category (a soil, a vehicle, a driver file)
/// -> "soil (category)"; an unknown key -> its words and the unit of its suffix (_m, _s, _deg,
/// _rpm, _kg, _m_s, _N_per_m, _Pa, ...), "[-]" when it has none. One table for every figure.
/// A design overrides it per factor by naming the factor's column with a label and unit
/// ("name": "Bank slope [deg]", or "... (category)"), which is used as it is.
std::string human_label(const std::string& column);

/// The heading of a column of the analyses' files (limits.csv, probability.csv, sensitivity.csv)
/// in a report's table: their own columns by name ("p_egress" -> "egress probability [-]",
/// "critical_slope_deg_lo" -> "critical bank slope, low end [deg]", "S1_n4" -> "S1 at N/4 [-]",
/// "n_stuck" -> "stuck runs"), the factor columns through human_label.
std::string column_heading(const std::string& column);
/// column_heading of each column.
std::vector<std::string> column_headings(const std::vector<std::string>& columns);

/// True if every value is a number (a numeric axis); else the axis is categorical.
bool all_numeric(const std::vector<std::string>& values);

// ---- HTML

std::string escape(const std::string& s);
/// The <svg> element of an SVG file's text (XML prolog and DOCTYPE removed).
std::string inline_svg(const std::string& svg_text);
std::string figure_html(const FigureFiles& f, const std::string& id);
/// A table cell as shown: a decimal fraction to 4 significant figures ("2333.333333333333" ->
/// "2333"), anything else as it is. Every table goes through it.
std::string table_number(const std::string& cell);
/// A two-column table of key / value pairs.
std::string kv_table(const std::vector<std::pair<std::string, std::string>>& rows);
/// A table with a header row.
std::string table_html(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows);
/// The whole page: title, subtitle, a note list (problems found), sections.
std::string page(const std::string& title, const std::string& subtitle,
                 const std::vector<std::string>& notes, const std::string& body);
/// Text of a JSON value for a table: study::value_text (numbers shortest round-trip).
using study::value_text;
/// The "Provenance (manifest.json)" section: the manifest's keys and values (objects and
/// arrays as JSON text).
std::string provenance_section(const nlohmann::ordered_json& manifest);
/// The folder's name, also for "DIR/" (whose filename() is empty).
std::string folder_name(const std::filesystem::path& dir);
/// Number with `digits` significant figures.
std::string fmt(double v, int digits = 4);

// ---- The reports (report.cpp calls these three), each page made of its families' sections;
// a section returns its HTML (heading, figures, tables), "" when it has nothing to show, and
// adds to `notes` what is missing.

std::string run_report(const std::filesystem::path& dir, const std::filesystem::path& figures,
                       std::vector<std::string>& notes);
std::string study_report(const std::filesystem::path& dir, const std::filesystem::path& figures,
                         std::vector<std::string>& notes);
std::string optimisation_report(const std::filesystem::path& dir,
                                const std::filesystem::path& figures,
                                std::vector<std::string>& notes);

// ---- Run report families (run_scene.cpp, run_bank.cpp, run_histories.cpp, run_vehicle.cpp).

/// Column `name` as numbers (NaN where empty or absent).
std::vector<double> column(const Table& t, const std::string& name);
/// First bank contact time, or -1 (null in summary.json when the wheels never touched the bank).
double first_contact(const nlohmann::ordered_json& summary);
/// Number of axles in a history (axle1_x_m, axle2_x_m, ...).
int axle_count(const Table& history);
/// The goal line x [m] of summary.json (NaN if absent).
double goal_of(const nlohmann::ordered_json& summary);
/// The polyline `pts` (x increasing, any spacing) over [a, b]: its points there and, where a
/// segment crosses a or b, the point on it there. bank.csv is thinned where the bank is straight
/// (docs/formats.md, "bank.csv"): its rows need not reach a window's edges.
std::vector<Point> clip_polyline(const std::vector<Point>& pts, double a, double b);
/// The vehicle-on-bank scene from the run's files, read once by the caller. t_contact: first
/// bank contact (-1: none); outcome: the label of the last snapshot.
Scene build_scene(const Table& bank, const Table& hist, const nlohmann::ordered_json& inputs,
                  double t_contact, const std::string& outcome, double goal_x);
/// The vehicle on the bank and the rut depth (DIR/bank.csv).
std::string bank_figures(const std::filesystem::path& dir, const Table& hist,
                         const nlohmann::ordered_json& summary,
                         const nlohmann::ordered_json& inputs, const std::filesystem::path& figs);
/// Time histories on aligned axes.
std::string time_histories(const Table& hist, const nlohmann::ordered_json& summary,
                           const std::filesystem::path& figs);
/// Vehicle data (side view, masses, axles, tyres, suspension, drivetrain, and the static sheet
/// of egress-sim --check) and soil data (Bekker and Janosi-Hanamoto values per zone), from the
/// resolved inputs; numbers to 4 significant figures. Inputs that no longer validate (an older
/// format): a sentence instead of the tables.
std::string vehicle_and_soil_tables(const nlohmann::ordered_json& inputs,
                                    const std::filesystem::path& dir,
                                    const std::filesystem::path& figs);

// ---- Study report families (study_maps.cpp, study_outcomes.cpp, study_binned_maps.cpp,
// analysis_*.cpp).

/// The summary rows of a study and their columns.
struct StudyRows {
  Table t;
  int c_out = -1, c_time = -1, c_id = -1;
  std::vector<std::string> factors;  ///< the factor columns (between run_id and outcome)
};
/// The outcomes in the order of every table and key.
extern const std::vector<std::string> kOutcomes;
/// Runs per outcome (kOutcomes order).
std::vector<long> outcome_counts(const StudyRows& s);
std::string outcome_table(const std::vector<long>& counts);
/// Outcome counts by factor level (stacked bars, at most 6 factors).
std::string outcomes_by_level(const StudyRows& s, const std::vector<long>& counts,
                              const std::filesystem::path& figs);
/// The distribution of the egress times of the runs that egressed.
std::string egress_times(const StudyRows& s, const std::filesystem::path& figs);
/// The go/no-go maps (figures only; the caller adds the heading).
std::string go_no_go_maps(const StudyRows& s, const nlohmann::ordered_json& manifest,
                          const std::filesystem::path& figs, std::vector<std::string>& notes);
/// Sections of a limit search, an uncertain or a sensitivity design (analysis_report.cpp):
/// limit curves, probability map with intervals, Sobol' index bars, then the conditioned and
/// binned maps; "" if none applies.
std::string analysis_sections(const std::filesystem::path& dir,
                              const std::filesystem::path& figures,
                              std::vector<std::string>& notes);
std::string limit_section(const std::filesystem::path& dir, const std::filesystem::path& figs,
                          std::vector<std::string>& notes);
std::string probability_section(const std::filesystem::path& dir,
                                const std::filesystem::path& figs);
std::string sensitivity_section(const std::filesystem::path& dir,
                                const std::filesystem::path& figs);
/// The maps the study conditioned (facet, where) or binned (sampled factors), from their files.
std::string conditioned_maps_section(const std::filesystem::path& dir,
                                     const std::filesystem::path& figs);

// ---- Optimisation report families (opt_report.cpp: the answer and the definitions;
// opt_search.cpp: search history, gear combinations; opt_scenarios.cpp: scenario by scenario).

/// A driver block in words: logic, gear range and start gear, shift points (per gear when they
/// are arrays), dwell, the hold rule, approach speed, throttle ("" for a non-object).
std::string driver_words(const nlohmann::ordered_json& driver);
/// An estimate {successes, scenarios, p, lo, hi, population} as "12/16 = 0.75 [0.50, 0.90]"
/// (two decimals); "not estimated" for anything else (null: no validation sample).
std::string estimate_text(const nlohmann::ordered_json& estimate);
/// The name of a scenario from its factor values: "bank slope 26 deg, LETE sand, water level
/// 0.5 m" (numbers with the unit of human_label, categories as they are).
std::string scenario_name(const std::vector<std::string>& factor_columns,
                          const std::vector<std::string>& values);
/// Objective against evaluation (evaluations.csv, read by column name): every simulated
/// evaluation by phase, the best so far, the baseline.
std::string opt_search_section(const std::filesystem::path& dir, const std::filesystem::path& figs,
                               std::vector<std::string>& notes);
/// The best of every gear combination: a table and a bar figure, from the manifest's
/// gear_combinations or, when the manifest lacks them (a partial or older folder), recounted
/// from evaluations.csv. `baseline_fraction`: the baseline's success fraction (NaN if unknown).
std::string opt_combinations_section(const std::filesystem::path& dir,
                                     const nlohmann::ordered_json& manifest,
                                     double baseline_fraction, const std::filesystem::path& figs,
                                     std::vector<std::string>& notes);
/// Baseline against best, scenario by scenario (comparison.csv), scenarios named by their
/// factor values.
std::string opt_scenarios_section(const std::filesystem::path& dir,
                                  const std::filesystem::path& figs,
                                  std::vector<std::string>& notes);

}  // namespace egress::report
