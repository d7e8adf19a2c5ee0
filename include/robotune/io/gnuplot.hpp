#pragma once
//! Figures through gnuplot: a script is written beside the data and run once per terminal
//! (pngcairo and svg), so every figure exists as `<name>.png` and `<name>.svg`.

#include <string>
#include <vector>

namespace robotune {

//! True when a gnuplot executable is on the PATH.
bool gnuplot_available();

//! Runs `body` (gnuplot commands without terminal/output lines) into dir/name.png and
//! dir/name.svg at width × height pixels; throws robotune::Error when gnuplot fails.
//! Returns the two file paths.
std::vector<std::string> render_figure(const std::string& dir, const std::string& name,
                                       const std::string& body, int width = 900,
                                       int height = 600);

//! Line style k of a palette of ten distinguishable colours, with a dash type that
//! changes after the tenth: " lc rgb '#...' dt N".
std::string gnuplot_line_style(int k);

//! A string quoted for gnuplot ('…' with ' doubled).
std::string gnuplot_quote(const std::string& s);

}  // namespace robotune
