#include "robotune/io/gnuplot.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "robotune/error.hpp"
#include "robotune/io/atomic_file.hpp"

namespace robotune {

bool gnuplot_available() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

std::string gnuplot_line_style(int k) {
  static const char* kColours[10] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                     "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
  return std::string(" lc rgb '") + kColours[k % 10] + "' dt " + std::to_string(1 + (k / 10) % 5);
}

std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::vector<std::string> render_figure(const std::string& dir, const std::string& name,
                                       const std::string& body, int width, int height) {
  if (!gnuplot_available())
    throw Error("gnuplot is not installed (scripts/setup.sh installs gnuplot-nox)");
  const std::string script = join_path(dir, name + ".gp");
  std::vector<std::string> outputs;
  std::string text;
  for (const char* term : {"png", "svg"}) {
    const std::string out = join_path(dir, name + "." + term);
    const std::string tmp = out + ".tmp";
    text += std::string(term[0] == 'p' ? "set terminal pngcairo enhanced font 'Sans,10' size "
                                       : "set terminal svg enhanced font 'Sans,10' size ") +
            std::to_string(width) + "," + std::to_string(height) + "\n" +
            "set output " + gnuplot_quote(tmp) + "\n" + body + "\nunset output\n";
    outputs.push_back(out);
  }
  write_file_atomically(script, [&](std::ostream& o) { o << text; });
  std::string quoted = "'";  // for the shell: ' becomes '\''
  for (char c : script) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted += "'";
  const std::string cmd = "gnuplot " + quoted + " > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    for (const auto& out : outputs) std::remove((out + ".tmp").c_str());
    throw Error(script + ": gnuplot failed");
  }
  for (const auto& out : outputs) {
    std::error_code ec;
    std::filesystem::rename(out + ".tmp", out, ec);
    if (ec) throw Error(out + ": cannot write the figure: " + ec.message());
  }
  return outputs;
}

}  // namespace robotune
