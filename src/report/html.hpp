#pragma once
// HTML pieces shared by the reports (report.cpp for the SCARA, chain_report.cpp for a
// robot file): escaping, numbers, table rows, the page's head and its figure list.

#include <sstream>
#include <string>
#include <vector>

#include "robotune/report/figure.hpp"

namespace robotune::report_html {

inline std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '\'') out += "&#39;";
    else out += c;
  }
  return out;
}

inline std::string num(double v, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

inline std::string row(const std::vector<std::string>& cells, bool header = false) {
  std::string r = "<tr>";
  for (const auto& c : cells) r += (header ? "<th>" : "<td>") + c + (header ? "</th>" : "</td>");
  return r + "</tr>\n";
}

inline std::string file_name(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

//! The page up to the end of its first paragraph.
inline std::string head(const std::string& name, const std::string& source) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>\n"
    << "<title>robotune report: " << escape(name) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;max-width:1200px;margin:2em auto;color:#222}\n"
    << "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 8px;"
       "text-align:right}th{background:#f3f3f3}figure{margin:2em 0}img{max-width:100%;"
       "border:1px solid #eee}figcaption{color:#555}\n</style></head><body>\n"
    << "<h1>robotune report: " << escape(name) << "</h1>\n<p>Problem: " << escape(source)
    << ". Every figure also exists as SVG beside its PNG.</p>\n";
  return h.str();
}

//! The figures with their captions, and the end of the page.
inline std::string figures_and_tail(const std::vector<Figure>& figures) {
  std::ostringstream h;
  h << "<h2>Figures</h2>\n";
  for (const Figure& f : figures)
    h << "<figure id='" << f.name << "'><h3>" << escape(f.title) << "</h3><img src='"
      << file_name(f.files.front()) << "' alt='" << escape(f.title) << "'>"
      << "<figcaption>" << escape(f.caption) << " (<a href='" << file_name(f.files.back())
      << "'>SVG</a>)</figcaption></figure>\n";
  h << "</body></html>\n";
  return h.str();
}

}  // namespace robotune::report_html
