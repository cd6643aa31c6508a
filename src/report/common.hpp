// Internal pieces of egress-report: CSV tables, the PLplot figure wrapper, HTML helpers.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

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

/// A panel: viewport (page fractions) and world window, box with ticks and labels.
void panel(double vx0, double vx1, double vy0, double vy1, double x0, double x1, double y0,
           double y1, const std::string& xlabel, const std::string& ylabel,
           const std::string& title, bool x_numbers = true);
void line(const std::vector<double>& x, const std::vector<double>& y, int colour,
          double width = 1.5, int style = 1);
void fill_area(const std::vector<double>& x, const std::vector<double>& y, int colour);
void text(double x, double y, const std::string& s, double just = 0.5, int colour = kBlack,
          double scale = 0.8);
/// A legend entry, row k: in the margin right of the panel (outside the data) when the panel
/// leaves at least 0.225 of the page width there, else in the panel's top-left corner.
void legend(int k, const std::string& s, int colour, int style = 1);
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
/// The folder's name, also for "DIR/" (whose filename() is empty).
std::string folder_name(const std::filesystem::path& dir);
/// Number with `digits` significant figures.
std::string fmt(double v, int digits = 4);

// ---- The three reports: each returns the page text; notes collects what is missing.

std::string run_report(const std::filesystem::path& dir, const std::filesystem::path& figures,
                       std::vector<std::string>& notes);
std::string study_report(const std::filesystem::path& dir, const std::filesystem::path& figures,
                         std::vector<std::string>& notes);
/// Sections of a limit search, an uncertain or a sensitivity design (analysis_report.cpp):
/// limit curves, probability map with intervals, Sobol' index bars; "" if none applies.
std::string analysis_sections(const std::filesystem::path& dir,
                              const std::filesystem::path& figures,
                              std::vector<std::string>& notes);
std::string optimisation_report(const std::filesystem::path& dir,
                                const std::filesystem::path& figures,
                                std::vector<std::string>& notes);

}  // namespace egress::report
