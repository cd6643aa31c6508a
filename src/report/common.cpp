// CSV tables, the PLplot figure wrapper and HTML helpers of egress-report.
//
// Why PLplot: a plotting library from Debian's packages with axes, ticks, labels, text, fills and
// contours (the 50 % edge of a map), a plain SVG driver that writes real <text> elements
// (selectable, legible in print, no embedded fonts) and the same bytes for the same calls, and a
// cairo PNG driver for the bitmaps; its C API has no global state that outlives plend().
#include "common.hpp"

#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "io/number.hpp"
#include "study/csv.hpp"
#include "study/support.hpp"

namespace egress::report {

namespace fs = std::filesystem;
using nlohmann::json;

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

// ---------------------------------------------------------------------------------------------

namespace {

struct Rgb {
  int r, g, b;
};

// cmap0: see the Colour enum.
const Rgb kPalette[] = {{255, 255, 255}, {0, 0, 0},       {230, 159, 0},   {86, 180, 233},
                        {0, 158, 115},   {240, 228, 66},  {0, 114, 178},   {213, 94, 0},
                        {204, 121, 167}, {153, 153, 153}, {207, 232, 247}, {232, 220, 196},
                        {217, 199, 163}, {221, 221, 221}, {85, 85, 85},    {140, 81, 10}};

// A cividis-like sequential map (dark blue -> grey -> yellow), readable with every common
// colour-vision deficiency and in grey print.
const Rgb kSequential[] = {{0, 32, 77},     {49, 68, 107},  {87, 92, 109}, {124, 123, 120},
                           {166, 157, 117}, {210, 193, 97}, {253, 231, 55}};

}  // namespace

int series_colour(std::size_t i) {
  static const int order[] = {kBlue,   kOrange, kGreen,    kVermillion,
                              kPurple, kSky,    kDarkGrey, kYellow};
  return order[i % 8];
}

void fraction_rgb(double f, int& r, int& g, int& b) {
  f = std::clamp(std::isfinite(f) ? f : 0.0, 0.0, 1.0);
  const double s = f * 6.0;
  const int i = std::min(5, static_cast<int>(s));
  const double u = s - i;
  const Rgb& a = kSequential[i];
  const Rgb& c = kSequential[i + 1];
  r = static_cast<int>(std::lround(a.r + u * (c.r - a.r)));
  g = static_cast<int>(std::lround(a.g + u * (c.g - a.g)));
  b = static_cast<int>(std::lround(a.b + u * (c.b - a.b)));
}

namespace {

/// The first message PLplot gave through plabort during the current figure.
std::string g_plot_error;

void on_plot_abort(PLCHAR_VECTOR message) {
  if (g_plot_error.empty()) g_plot_error = message != nullptr ? message : "PLplot error";
}

/// plexit: PLplot cannot go on (it would call exit()). Unwind out of the library instead; the
/// figure is abandoned and the report fails with the message.
int on_plot_exit(PLCHAR_VECTOR message) {
  throw PlotError(std::string("PLplot: ") + (message != nullptr ? message : "fatal error"));
}

}  // namespace

namespace {
double g_page_height = 500;  // points, of the figure being drawn
}  // namespace

double plgpage_height() { return g_page_height; }

FigureFiles render(const fs::path& figures_dir, const std::string& name, const std::string& title,
                   double w, double h, const std::function<void()>& draw) {
  {
    std::error_code ec;
    fs::create_directories(figures_dir, ec);
    if (ec)
      throw FigureWriteError(figures_dir.generic_string(),
                             "cannot create the folder: " + ec.message());
  }
  plsabort(on_plot_abort);
  plsexit(on_plot_exit);
  FigureFiles out{name, title, ""};
  for (const char* dev : {"svg", "pngcairo"}) {
    const bool svg = std::string(dev) == "svg";
    const fs::path file = figures_dir / (name + (svg ? ".svg" : ".png"));
    const fs::path tmp = file.string() + ".tmp";
    {
      // PLplot reports an unopenable file on stderr and retries; find out first.
      std::ofstream probe(tmp, std::ios::binary);
      if (!probe) throw FigureWriteError(file.generic_string(), "cannot create the file");
    }
    g_plot_error.clear();
    g_page_height = h;
    plsdev(dev);
    plsfnam(tmp.c_str());
    plspage(0, 0, static_cast<PLINT>(w), static_cast<PLINT>(h), 0, 0);
    const int n = static_cast<int>(std::size(kPalette));
    PLINT r[16], g[16], b[16];
    for (int i = 0; i < n; ++i) {
      r[i] = kPalette[i].r;
      g[i] = kPalette[i].g;
      b[i] = kPalette[i].b;
    }
    plscmap0(r, g, b, n);
    plsfam(0, 0, 0);
    plinit();
    // Errors of this stream into a buffer instead of stderr (the abort handler records them).
    static PLINT error_code = 0;
    static char error_message[320] = "";
    error_code = 0;
    plsError(&error_code, error_message);
    pladv(0);
    plschr(0, 0.9);
    try {
      draw();
    } catch (...) {
      plend();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw;
    }
    plend();
    if (!g_plot_error.empty()) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw PlotError("figure " + name + ": PLplot: " + g_plot_error);
    }
    std::error_code ec;
    if (fs::file_size(tmp, ec) == 0 || ec) {
      fs::remove(tmp, ec);
      throw FigureWriteError(file.generic_string(), "the figure file is empty (disk full?)");
    }
    fs::rename(tmp, file, ec);
    if (ec)
      throw FigureWriteError(file.generic_string(), "cannot rename into place: " + ec.message());
    if (svg) {
      std::ifstream in(file, std::ios::binary);
      out.svg.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
  }
  return out;
}

void panel(double vx0, double vx1, double vy0, double vy1, double x0, double x1, double y0,
           double y1, const std::string& xlabel, const std::string& ylabel,
           const std::string& title, bool x_numbers) {
  plvpor(vx0, vx1, vy0, vy1);
  plwind(x0, x1, y0, y1);
  plcol0(kLightGrey);
  plwidth(0.5);
  plbox("g", 0, 0, "g", 0, 0);
  plcol0(kBlack);
  plwidth(1.0);
  plbox(x_numbers ? "bcnst" : "bcst", 0, 0, "bcnstv", 0, 0);
  if (!xlabel.empty()) plmtex("b", 3.1, 0.5, 0.5, xlabel.c_str());  // clear of the tick labels
  if (!ylabel.empty())
    plmtex("l", 5.2, 0.5, 0.5, ylabel.c_str());  // clear of 4-digit tick labels (rpm)
  if (!title.empty()) plmtex("t", 0.8, 0.0, 0.0, title.c_str());
}

void line(const std::vector<double>& x, const std::vector<double>& y, int colour, double width,
          int style) {
  plcol0(colour);
  plwidth(width);
  pllsty(style);
  // Break the line at NaN values.
  std::vector<PLFLT> xs, ys;
  const auto flush = [&] {
    if (xs.size() >= 2) plline(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
    xs.clear();
    ys.clear();
  };
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      xs.push_back(x[i]);
      ys.push_back(y[i]);
    } else {
      flush();
    }
  }
  flush();
  pllsty(1);
  plwidth(1.0);
  plcol0(kBlack);
}

void fill_area(const std::vector<double>& x, const std::vector<double>& y, int colour) {
  if (x.size() < 3) return;
  plcol0(colour);
  std::vector<PLFLT> xs(x.begin(), x.end()), ys(y.begin(), y.end());
  plfill(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
  plcol0(kBlack);
}

void text(double x, double y, const std::string& s, double just, int colour, double scale) {
  plcol0(colour);
  plschr(0, scale);
  plptex(x, y, 1, 0, just, s.c_str());
  plschr(0, 0.9);
  plcol0(kBlack);
}

void legend(int k, const std::string& s, int colour, int style) {
  PLFLT x0, x1, y0, y1, vx0, vx1, vy0, vy1;
  plgvpw(&x0, &x1, &y0, &y1);
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  constexpr double kGap = 0.075;  // room for a right-hand axis's ticks and label
  if (1.0 - vx1 >= kGap + 0.15) {
    // Outside the data: a key in the right margin, row k from the panel's top.
    plvpor(vx1 + kGap, 1.0, vy0, vy1);
    plwind(0, 1, 0, 1);
    plschr(0, 0.6);
    PLFLT def_mm, char_mm, sx0, sx1, sy0, sy1;
    plgchr(&def_mm, &char_mm);
    plgspa(&sx0, &sx1, &sy0, &sy1);                                  // the page in mm
    const double row = 1.9 * char_mm / ((vy1 - vy0) * (sy1 - sy0));  // one text line and a gap
    const double y = 1.0 - row * (0.7 + k);
    line({0.0, 0.1}, {y, y}, colour, 2.0, style);
    plcol0(kBlack);
    plptex(0.13, y - 0.25 * row, 1, 0, 0, s.c_str());
    plschr(0, 0.9);
    plvpor(vx0, vx1, vy0, vy1);
    plwind(x0, x1, y0, y1);
    return;
  }
  const double dx = x1 - x0, dy = y1 - y0;
  const double y = y1 - dy * (0.12 + 0.13 * k);
  const double xa = x0 + 0.015 * dx, xb = x0 + 0.06 * dx;
  line({xa, xb}, {y, y}, colour, 2.0, style);
  plschr(0, 0.75);
  plcol0(kBlack);
  plptex(xb + 0.01 * dx, y, 1, 0, 0, s.c_str());
  plschr(0, 0.9);
}

std::pair<double, double> range_of(const std::vector<double>& v) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  if (lo > hi)
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  return {lo, hi};
}

std::pair<double, double> padded(std::pair<double, double> r, double frac) {
  if (!std::isfinite(r.first)) return {0.0, 1.0};
  if (r.second - r.first <= 1e-12 * std::max(1.0, std::abs(r.first))) {
    const double d = r.first == 0.0 ? 0.5 : 0.05 * std::abs(r.first);
    return {r.first - d, r.second + d};
  }
  const double d = frac * (r.second - r.first);
  return {r.first - d, r.second + d};
}

// ---------------------------------------------------------------------------------------------
// Labels: the one table of human names and units for the input paths a design can vary.

namespace {

struct KnownLabel {
  const char* key;    ///< last key of the input path (or the column name)
  const char* label;  ///< with its unit, or "(category)"
};

const KnownLabel kLabels[] = {
    {"slope_deg", "bank slope [deg]"},
    {"water_level_m", "water level [m]"},
    {"bed_depth_m", "stream-bed depth [m]"},
    {"bank_height_m", "bank height above elevation 0 [m]"},
    {"top_length_m", "bank top length [m]"},
    {"approach_length_m", "approach length [m]"},
    {"crest_radius_m", "crest radius [m]"},
    {"soil", "soil (category)"},
    {"vehicle", "vehicle (category)"},
    {"bank", "bank (category)"},
    {"driver", "driver (category)"},
    {"logic", "shift logic (category)"},
    {"highest_gear", "highest gear [-]"},
    {"lowest_gear", "lowest gear [-]"},
    {"start_gear", "start gear [-]"},
    {"upshift_rpm", "upshift engine speed [rpm]"},
    {"downshift_rpm", "downshift engine speed [rpm]"},
    {"min_time_in_gear_s", "minimum time in gear [s]"},
    {"x_m", "start position x [m]"},
    {"speed_m_s", "start speed [m/s]"},
    {"mass_kg", "body mass [kg]"},
    {"n", "sinkage exponent n [-]"},
    {"kc_N_per_m_n1", "kc [N/m^(n+1)]"},
    {"kphi_N_per_m_n2", "kphi [N/m^(n+2)]"},
    {"cohesion_Pa", "cohesion [Pa]"},
    {"friction_angle_deg", "friction angle [deg]"},
    {"shear_modulus_K_m", "shear deformation modulus K [m]"},
    {"spring_rate_N_per_m", "spring rate [N/m]"},
    {"final_drive_ratio", "final drive ratio [-]"},
    {"egress_time_s", "egress time [s]"},
    {"time_limit_s", "time limit [s]"},
};

const std::pair<const char*, const char*> kUnitSuffixes[] = {
    {"_N_per_m", "N/m"},  {"_N_s_per_m", "N s/m"},
    {"_kg_m2", "kg m^2"}, {"_m_s2", "m/s^2"},
    {"_m_s", "m/s"},      {"_deg_s", "deg/s"},
    {"_N_m", "N m"},      {"_kg_m3", "kg/m^3"},
    {"_deg", "deg"},      {"_rpm", "rpm"},
    {"_kg", "kg"},        {"_Pa", "Pa"},
    {"_N", "N"},          {"_m", "m"},
    {"_s", "s"},
};

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

std::string human_label(const std::string& column) {
  // A design's own label: a factor named with its unit ("name": "Bank slope [deg]") is kept.
  const std::size_t open = column.find(" [");
  if ((open != std::string::npos && column.back() == ']') ||
      column.find("(category)") != std::string::npos) {
    return column;
  }
  std::string key = column;
  const std::size_t slash = key.find_last_of("/.");
  if (slash != std::string::npos) key = key.substr(slash + 1);
  for (const KnownLabel& k : kLabels) {
    if (key == k.key) return k.label;
  }
  for (const auto& [suffix, unit] : kUnitSuffixes) {
    if (ends_with(key, suffix) && key.size() > std::string(suffix).size()) {
      std::string words = key.substr(0, key.size() - std::string(suffix).size());
      std::replace(words.begin(), words.end(), '_', ' ');
      return words + " [" + unit + "]";
    }
  }
  std::replace(key.begin(), key.end(), '_', ' ');
  return key + " [-]";
}

bool all_numeric(const std::vector<std::string>& values) {
  for (const std::string& v : values) {
    char* end = nullptr;
    std::strtod(v.c_str(), &end);
    if (v.empty() || end == nullptr || *end != '\0') return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------

std::string escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string inline_svg(const std::string& svg_text) {
  const std::size_t p = svg_text.find("<svg");
  return p == std::string::npos ? std::string() : svg_text.substr(p);
}

std::string figure_html(const FigureFiles& f, const std::string& id) {
  // PLplot names its clip paths text-clipping0, 1, ... in every file: inlined side by side they
  // would clash (a later figure's text clipped by an earlier figure's path), so prefix them.
  std::string svg = inline_svg(f.svg);
  const std::string from = "text-clipping", to = id + "-text-clipping";
  for (std::size_t p = svg.find(from); p != std::string::npos; p = svg.find(from, p + to.size())) {
    svg.replace(p, from.size(), to);
  }
  return "<figure id=\"" + escape(id) + "\">\n" + svg + "<figcaption>" + escape(f.title) +
         " <span class=\"files\">(figures/" + escape(f.name) +
         ".svg, .png)</span></figcaption>\n</figure>\n";
}

std::string table_number(const std::string& cell) {
  // Only decimal fractions are shortened (integers, ids, counts, hashes and versions are not).
  if (cell.find('.') == std::string::npos || cell.size() > 40) return cell;
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (end == cell.c_str() || *end != '\0' || !std::isfinite(v)) return cell;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string kv_table(const std::vector<std::pair<std::string, std::string>>& rows) {
  std::string o = "<table class=\"kv\">\n";
  for (const auto& [k, v] : rows)
    o += "<tr><th>" + escape(k) + "</th><td>" + escape(table_number(v)) + "</td></tr>\n";
  return o + "</table>\n";
}

std::string table_html(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows) {
  std::string o = "<table>\n<thead><tr>";
  for (const std::string& h : header) o += "<th>" + escape(h) + "</th>";
  o += "</tr></thead>\n<tbody>\n";
  for (const auto& r : rows) {
    o += "<tr>";
    for (const std::string& c : r) o += "<td>" + escape(table_number(c)) + "</td>";
    o += "</tr>\n";
  }
  return o + "</tbody>\n</table>\n";
}

std::string page(const std::string& title, const std::string& subtitle,
                 const std::vector<std::string>& notes, const std::string& body) {
  std::string o =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
      escape(title) +
      "</title>\n<style>\n"
      "body{font-family:'DejaVu "
      "Sans',Arial,Helvetica,sans-serif;font-size:11pt;color:#111;margin:0 auto;"
      "max-width:1000px;padding:0 12px;background:#fff}\n"
      "header{height:96px;overflow:hidden;border-bottom:2px solid #0072B2;margin-bottom:12px}\n"
      "h1{font-size:18pt;margin:14px 0 4px}h2{font-size:14pt;margin:22px 0 6px;color:#0072B2}\n"
      ".sub{color:#444;margin:0}figure{margin:8px 0 18px}figure "
      "svg{width:100%;height:auto;display:block}\n"
      "figcaption{font-size:10pt;color:#333}.files{color:#777}\n"
      "table{border-collapse:collapse;font-size:9.5pt;margin:6px 0 "
      "14px;max-width:100%}th,td{border:1px solid #bbb;"
      "padding:2px "
      "6px;text-align:left;vertical-align:top;overflow-wrap:anywhere;word-break:break-word}"
      "th{background:#eef3f8}\n"
      ".notes{background:#fff4e0;border:1px solid #E69F00;padding:6px 12px}\n"
      "@media "
      "print{body{max-width:none}figure,table{page-break-inside:avoid}h2{page-break-after:avoid}}\n"
      "</style>\n</head>\n<body>\n<header><h1>" +
      escape(title) + "</h1><p class=\"sub\">" + escape(subtitle) + "</p></header>\n";
  if (!notes.empty()) {
    o += "<div class=\"notes\"><p><b>Incomplete folder.</b> This report shows what is "
         "there:</p><ul>\n";
    for (const std::string& n : notes) o += "<li>" + escape(n) + "</li>\n";
    o += "</ul></div>\n";
  }
  return o + body + "</body>\n</html>\n";
}

std::string folder_name(const fs::path& dir) {
  fs::path p = dir.lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace egress::report
