#pragma once
//! A figure of a report: its files (PNG and SVG) and the caption index.html shows.

#include <string>
#include <vector>

namespace robotune {

struct Figure {
  std::string name;     //!< file stem
  std::string title;
  std::string caption;  //!< what it shows, for index.html
  std::vector<std::string> files;  //!< the PNG and SVG written
};

//! Every file of `figures`, in order (for JSON summaries).
std::vector<std::string> figure_files(const std::vector<Figure>& figures);

//! Renders gnuplot commands `body` (after the reports' common preamble: no enhanced text,
//! a grid) into `dir`/`name`.png and .svg at w × h pixels.
Figure render_report_figure(const std::string& dir, const std::string& name, const std::string& title,
                            const std::string& caption, const std::string& body, int w = 1000, int h = 650);

//! `dir`/data/`name`.dat, the folder created: where a figure's own data go.
std::string report_data_file(const std::string& dir, const std::string& name);

}  // namespace robotune
