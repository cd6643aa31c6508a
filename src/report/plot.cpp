// The PLplot figure wrapper of egress-report: palette, render (SVG and PNG of one figure, PLplot's
// errors caught), the font table, panels, lines, fills, text and legends.
//
// Why PLplot: a plotting library from Debian's packages with axes, ticks, labels, text, fills and
// contours (the 50 % edge of a map), a plain SVG driver that writes real <text> elements
// (selectable, legible in print, no embedded fonts) and the same bytes for the same calls, and a
// cairo PNG driver for the bitmaps; its C API has no global state that outlives plend().
#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>

#include "common.hpp"
#include "io/atomic_file.hpp"

namespace egress::report {

namespace fs = std::filesystem;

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

// ---- Fonts: the one table of character heights.

int font_size(Font f) {
  switch (f) {
    case Font::title:
      return 16;
    case Font::axis_label:
      return 15;
    case Font::tick_label:
    case Font::legend:
    case Font::annotation:
      return 13;
    case Font::marker:
      return 12;
  }
  return 13;
}

void use_font(Font f) {
  // PLplot's SVG driver writes font-size = trunc(height [mm] x 96 / 25.4) (its text is sized
  // at 96 per inch on a page of 72-per-inch points); a quarter unit above the size keeps the
  // truncation on it.
  const double mm = (font_size(f) + 0.25) * 25.4 / 96.0;
  if (f == Font::marker) {
    plssym(mm, 1.0);
  } else {
    plschr(mm, 1.0);
  }
}

double text_width_bound(Font f, std::size_t chars) {
  return 0.62 * font_size(f) * static_cast<double>(chars);
}

double char_height_pt(Font f) { return (font_size(f) + 0.25) * 0.75; }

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
    use_font(Font::marker);
    use_font(Font::axis_label);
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
    io::rename_into_place(tmp, file);  // OutputError (exit 3) if it cannot
    if (svg) {
      std::ifstream in(file, std::ios::binary);
      out.svg.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
  }
  return out;
}

void panel(const Viewport& viewport, const Window& window, const std::string& xlabel,
           const std::string& ylabel, const std::string& title, bool x_numbers) {
  plvpor(viewport.x0, viewport.x1, viewport.y0, viewport.y1);
  plwind(window.x0, window.x1, window.y0, window.y1);
  plcol0(kLightGrey);
  plwidth(0.5);
  plbox("g", 0, 0, "g", 0, 0);
  plcol0(kBlack);
  plwidth(1.0);
  use_font(Font::tick_label);
  plbox(x_numbers ? "bcnst" : "bcst", 0, 0, "bcnstv", 0, 0);
  use_font(Font::axis_label);
  if (!xlabel.empty()) plmtex("b", 3.1, 0.5, 0.5, xlabel.c_str());  // clear of the tick labels
  if (!ylabel.empty())
    plmtex("l", 5.2, 0.5, 0.5, ylabel.c_str());  // clear of 4-digit tick labels (rpm)
  if (!title.empty()) {
    use_font(Font::title);
    plmtex("t", 0.8, 0.0, 0.0, title.c_str());
    use_font(Font::axis_label);
  }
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

int fill_fraction_cell(double x, double y, double f) {
  int r = 221, g = 221, b = 221;
  if (std::isfinite(f)) fraction_rgb(f, r, g, b);
  plscol0(kYellow, r, g, b);  // a scratch entry for the cell colour
  fill_area({x - 0.5, x + 0.5, x + 0.5, x - 0.5}, {y - 0.5, y - 0.5, y + 0.5, y + 0.5}, kYellow);
  return std::isfinite(f) && f < 0.55 ? kWhite : kBlack;
}

void text(double x, double y, const std::string& s, double just, int colour, Font font) {
  plcol0(colour);
  use_font(font);
  plptex(x, y, 1, 0, just, s.c_str());
  use_font(Font::axis_label);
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
    use_font(Font::legend);
    PLFLT def_mm, char_mm, sx0, sx1, sy0, sy1;
    plgchr(&def_mm, &char_mm);
    plgspa(&sx0, &sx1, &sy0, &sy1);                                  // the page in mm
    const double row = 1.9 * char_mm / ((vy1 - vy0) * (sy1 - sy0));  // one text line and a gap
    const double y = 1.0 - row * (0.7 + k);
    line({0.0, 0.1}, {y, y}, colour, 2.0, style);
    plcol0(kBlack);
    plptex(0.13, y - 0.25 * row, 1, 0, 0, s.c_str());
    use_font(Font::axis_label);
    plvpor(vx0, vx1, vy0, vy1);
    plwind(x0, x1, y0, y1);
    return;
  }
  const double dx = x1 - x0, dy = y1 - y0;
  const double y = y1 - dy * (0.12 + 0.13 * k);
  const double xa = x0 + 0.015 * dx, xb = x0 + 0.06 * dx;
  line({xa, xb}, {y, y}, colour, 2.0, style);
  use_font(Font::legend);
  plcol0(kBlack);
  plptex(xb + 0.01 * dx, y, 1, 0, 0, s.c_str());
  use_font(Font::axis_label);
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

void error_bar(double x, double y0, double y1, double cap, int colour) {
  line({x, x}, {y0, y1}, colour, 1.5);
  line({x - cap, x + cap}, {y0, y0}, colour, 1.5);
  line({x - cap, x + cap}, {y1, y1}, colour, 1.5);
}

}  // namespace egress::report
