// Checks on the SVG figures of a report, shared by the report tests: the font sizes against the
// one table of src/report/common.hpp, the text of the <tspan> elements.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../../src/report/common.hpp"
#include "egress/io/errors.hpp"
#include "egress/report/report.hpp"
#include "test_support.hpp"

namespace egress::test {

/// make_report's outcome as egress-report's exit code (0, 2 for an io::InputError, 3 for an
/// io::OutputError), the error's message appended to `log` as main() prints it.
inline int report_exit_code(const std::filesystem::path& dir, const std::filesystem::path& out,
                            std::ostream& log) {
  try {
    egress::report::make_report(dir, out, log);
    return egress::io::kExitOk;
  } catch (const egress::io::InputError& e) {
    log << "egress-report: " << e.what() << "\n";
    return egress::io::kExitInvalidInput;
  } catch (const egress::io::OutputError& e) {
    log << egress::io::cannot_write_message("egress-report", e.path(), e.reason()) << "\n";
    return egress::io::kExitCannotWrite;
  }
}

/// SVG text with PLplot's character references (&#xNN;) decoded (ASCII only).
inline std::string decoded(const std::string& svg) {
  std::string o;
  for (std::size_t i = 0; i < svg.size(); ++i) {
    if (svg.compare(i, 3, "&#x") == 0) {
      const std::size_t e = svg.find(';', i);
      const long c = std::strtol(svg.substr(i + 3, e - i - 3).c_str(), nullptr, 16);
      if (c > 0 && c < 128) {
        o += static_cast<char>(c);
        i = e;
        continue;
      }
    }
    o += svg[i];
  }
  return o;
}

/// The text of each <tspan> of an SVG, in order, decoded.
inline std::vector<std::string> svg_spans(const std::string& svg) {
  std::vector<std::string> out;
  for (std::size_t p = svg.find("<tspan"); p != std::string::npos; p = svg.find("<tspan", p + 1)) {
    const std::size_t s0 = svg.find('>', p) + 1, s1 = svg.find("</tspan>", s0);
    out.push_back(decoded(svg.substr(s0, s1 - s0)));
  }
  return out;
}

/// Rule: every text of every figure in `figures` is at a size of the font table
/// (report::font_size of a report::Font); returns the number of texts checked.
inline std::size_t expect_table_font_sizes(const std::filesystem::path& figures) {
  namespace rep = egress::report;
  std::set<int> table;
  for (rep::Font f : {rep::Font::title, rep::Font::axis_label, rep::Font::tick_label,
                      rep::Font::legend, rep::Font::annotation, rep::Font::marker}) {
    table.insert(rep::font_size(f));
  }
  std::size_t texts = 0;
  for (const auto& e : std::filesystem::directory_iterator(figures)) {
    if (e.path().extension() != ".svg") continue;
    const std::string svg = read_text(e.path());
    const std::string key = "font-size=\"";
    for (std::size_t p = svg.find(key); p != std::string::npos; p = svg.find(key, p + 1)) {
      const std::string v =
          svg.substr(p + key.size(), svg.find('"', p + key.size()) - p - key.size());
      char* end = nullptr;
      const double size = std::strtod(v.c_str(), &end);
      EXPECT_TRUE(*end == '\0' && table.count(static_cast<int>(size)) == 1 &&
                  size == static_cast<int>(size))
          << e.path().filename() << ": font-size " << v << " is not in the font table";
      ++texts;
    }
  }
  return texts;
}

/// A text of a figure as a browser lays it out: its box on the page [points, from the
/// bottom-left corner as report::Scene] and its content.
struct TextBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  std::string text;
};

/// The rendered box of every <text> of each SVG, measured by headless Chromium (CI installs
/// Debian's chromium): the figures inlined in one page at 1 CSS pixel per SVG unit, each
/// text's getBoundingClientRect() (the box of its glyphs' font ascent and descent, in the font
/// the browser picks for the figure's "sans-serif"), written into the page by a script and
/// read back with --dump-dom. One vector per SVG, in order; ADD_FAILURE if Chromium fails.
inline std::vector<std::vector<TextBox>> browser_text_boxes(
    const std::vector<std::filesystem::path>& svgs, const std::filesystem::path& work) {
  std::string page = "<!DOCTYPE html><html><body style=\"margin:0\">\n";
  for (const auto& f : svgs) {
    const std::string svg = read_text(f);
    page += svg.substr(svg.find("<svg"));
  }
  page += R"(<pre id="out"></pre><script>
let o = '';
document.querySelectorAll('svg').forEach((svg, k) => {
  const vb = svg.viewBox.baseVal;
  svg.style.width = vb.width + 'px';
  svg.style.height = vb.height + 'px';
  svg.style.display = 'block';
  const r0 = svg.getBoundingClientRect();
  for (const t of svg.querySelectorAll('text')) {
    const r = t.getBoundingClientRect();
    o += [k, r.left - r0.left, r0.bottom - r.bottom, r.right - r0.left, r0.bottom - r.top,
          encodeURIComponent(t.textContent)].join(' ') + '\n';
  }
});
document.getElementById('out').textContent = o;
</script></body></html>
)";
  std::filesystem::create_directories(work);
  write_text(work / "measure.html", page);
  const std::string cmd =
      "chromium --headless --no-sandbox --disable-gpu --no-first-run --disable-extensions "
      "--disable-background-networking --disable-sync --disable-dev-shm-usage --user-data-dir=" +
      quote((work / "chrome").string()) + " --dump-dom " +
      quote("file://" + (work / "measure.html").string()) + " >" +
      quote((work / "dom.html").string()) + " 2>" + quote((work / "chrome.log").string());
  const int status = std::system(cmd.c_str());
  std::vector<std::vector<TextBox>> out(svgs.size());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    ADD_FAILURE() << "chromium failed: " << read_text(work / "chrome.log");
    return out;
  }
  const std::string dom = read_text(work / "dom.html");
  const std::size_t p0 = dom.find("<pre id=\"out\">");
  if (p0 == std::string::npos) {
    ADD_FAILURE() << "no measurements in the page Chromium dumped";
    return out;
  }
  const std::size_t s0 = p0 + 14;
  std::istringstream in(dom.substr(s0, dom.find("</pre>", s0) - s0));
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::size_t k = 0;
    TextBox b;
    std::string enc;
    if (!(ls >> k >> b.x0 >> b.y0 >> b.x1 >> b.y1 >> enc) || k >= out.size()) continue;
    for (std::size_t i = 0; i < enc.size(); ++i) {  // encodeURIComponent, ASCII
      if (enc[i] == '%' && i + 2 < enc.size()) {
        b.text += static_cast<char>(std::strtol(enc.substr(i + 1, 2).c_str(), nullptr, 16));
        i += 2;
      } else {
        b.text += enc[i];
      }
    }
    out[k].push_back(b);
  }
  return out;
}

inline bool boxes_overlap(const TextBox& a, const TextBox& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

/// Rule: in every SVG figure of `figures`, as a browser renders it, no two texts overlap and
/// every text lies on the page. Marker symbols (PLplot draws plotted points as text glyphs,
/// non-ASCII) are data, not labels, and are left out. Returns the number of texts checked.
inline std::size_t expect_no_text_overlap(const std::filesystem::path& figures,
                                          const std::filesystem::path& work) {
  std::vector<std::filesystem::path> svgs;
  for (const auto& e : std::filesystem::directory_iterator(figures)) {
    if (e.path().extension() == ".svg") svgs.push_back(e.path());
  }
  std::sort(svgs.begin(), svgs.end());
  const auto boxes = browser_text_boxes(svgs, work);
  std::size_t n = 0;
  for (std::size_t k = 0; k < svgs.size(); ++k) {
    const std::string svg = read_text(svgs[k]);
    const std::size_t vb = svg.find("viewBox=\"0 0 ");
    double w = 0, h = 0;
    std::istringstream(svg.substr(vb + 13)) >> w >> h;
    std::vector<TextBox> labels;
    for (const TextBox& b : boxes[k]) {
      const bool ascii = std::all_of(b.text.begin(), b.text.end(),
                                     [](char c) { return static_cast<unsigned char>(c) < 128; });
      if (ascii) labels.push_back(b);
    }
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const TextBox& a = labels[i];
      // Bounds: the page; 0.5 px of slack for the browser's sub-pixel layout.
      EXPECT_TRUE(a.x0 >= -0.5 && a.y0 >= -0.5 && a.x1 <= w + 0.5 && a.y1 <= h + 0.5)
          << svgs[k].filename() << ": \"" << a.text << "\" leaves the page";
      for (std::size_t j = 0; j < i; ++j) {
        EXPECT_FALSE(boxes_overlap(a, labels[j]))
            << svgs[k].filename() << ": \"" << a.text << "\" overlaps \"" << labels[j].text << "\"";
      }
      ++n;
    }
  }
  return n;
}

}  // namespace egress::test
