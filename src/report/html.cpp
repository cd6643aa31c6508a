// HTML helpers of egress-report: escaping, inlined figures, tables (numbers to 4 significant
// figures), the page, number formatting.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string_view>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;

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

namespace {

/// Whether a cell holds one number (or a number range "[a, b]" or "a-b"), kept on one line.
bool numeric_cell(const std::string& c) {
  if (c.empty()) return false;
  bool digit = false;
  for (char ch : c) {
    if (std::isdigit(static_cast<unsigned char>(ch))) {
      digit = true;
    } else if (std::string_view("+-.eE[], %/=").find(ch) == std::string_view::npos) {
      return false;
    }
  }
  return digit;
}

std::string td(const std::string& text) {
  const std::string shown = table_number(text);
  return (numeric_cell(shown) ? "<td class=\"num\">" : "<td>") + escape(shown) + "</td>";
}

}  // namespace

std::string kv_table(const std::vector<std::pair<std::string, std::string>>& rows) {
  std::string o = "<div class=\"tbl\"><table class=\"kv\">\n";
  for (const auto& [k, v] : rows) o += "<tr><th>" + escape(k) + "</th>" + td(v) + "</tr>\n";
  return o + "</table></div>\n";
}

std::string table_html(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows) {
  std::string o = "<div class=\"tbl\"><table>\n<thead><tr>";
  for (const std::string& h : header) o += "<th>" + escape(h) + "</th>";
  o += "</tr></thead>\n<tbody>\n";
  for (const auto& r : rows) {
    o += "<tr>";
    for (const std::string& c : r) o += td(c);
    o += "</tr>\n";
  }
  return o + "</tbody>\n</table></div>\n";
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
      "6px;text-align:left;vertical-align:top;overflow-wrap:normal;word-break:normal}"
      "th{background:#eef3f8}td.num,th{white-space:nowrap}.tbl{max-width:100%;overflow-x:auto}\n"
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

namespace {

/// A manifest value as rows a reader takes in: scalars as they are, an array of scalars joined
/// by ", ", an object or an array of objects one row per member ("key.member", "key[i]"), an
/// innermost object as "member: value; ...".
void provenance_rows(const std::string& key, const nlohmann::ordered_json& v, int depth,
                     std::vector<std::pair<std::string, std::string>>& rows) {
  if (!v.is_structured()) {
    rows.emplace_back(key, value_text(v));
    return;
  }
  bool flat = true;
  for (const auto& e : v) flat = flat && !e.is_structured();
  if (v.is_array() && flat) {
    std::string s;
    for (const auto& e : v) s += (s.empty() ? "" : ", ") + value_text(e);
    rows.emplace_back(key, s);
    return;
  }
  if (depth >= 1 || (v.is_object() && flat && v.size() <= 4)) {
    std::string s;
    for (const auto& [k, e] : v.items())
      s += (s.empty() ? "" : "; ") + (v.is_object() ? k + ": " : std::string()) +
           (e.is_structured() ? e.dump() : value_text(e));
    rows.emplace_back(key, s);
    return;
  }
  if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i)
      provenance_rows(key + "[" + std::to_string(i + 1) + "]", v[i], depth + 1, rows);
  } else {
    for (const auto& [k, e] : v.items()) provenance_rows(key + "." + k, e, depth + 1, rows);
  }
}

}  // namespace

std::string provenance_section(const nlohmann::ordered_json& manifest) {
  std::vector<std::pair<std::string, std::string>> rows;
  for (const auto& [k, v] : manifest.items()) provenance_rows(k, v, 0, rows);
  return "<h2 id=\"provenance\">Provenance (manifest.json)</h2>\n" + kv_table(rows);
}

}  // namespace egress::report
