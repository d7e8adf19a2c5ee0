// robotune report: every figure exists as a valid, non-empty PNG and SVG, and index.html
// shows each of them.

#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_command.hpp"

namespace robotune {
namespace {

using testing::cli;
using testing::read_text;
using testing::run_command;

// Width and height from a PNG's IHDR chunk (0 when the signature is wrong).
std::pair<unsigned, unsigned> png_size(const std::string& bytes) {
  static const std::string signature("\x89PNG\r\n\x1a\n", 8);
  if (bytes.size() < 24 || bytes.compare(0, 8, signature) != 0 || bytes.compare(12, 4, "IHDR") != 0)
    return {0, 0};
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(bytes[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 3]));
  };
  return {be32(16), be32(20)};
}

TEST(CliReport, EveryFigureIsAValidImageShownByTheIndex) {
  const std::string out = ::testing::TempDir() + "robotune_report";
  const auto r = run_command(cli() + " report --json --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const std::string index = read_text(out + "/index.html");
  // Observed 12 figures; 10 is a floor, not a count (an exact count would tie the test to
  // the figure list), so it catches a report that lost a section's figures.
  ASSERT_GE(j["figures"].size(), 10u);
  for (const auto& f : j["figures"]) {
    const std::string name = f["name"];
    const std::string png = read_text(out + "/" + name + ".png");
    const auto [w, h] = png_size(png);
    // Smoke bounds, not measurements of quality: the smallest figure is observed at
    // 1000×650 px and 23.7 kB. A blank 1000×650 pngcairo canvas is 3.4 kB, so 5 kB catches
    // a blank or truncated image; it does not catch empty axes (measured 8.6 kB at
    // 1000×650 and 13.8 kB at 1400×990, titles and labels only).
    EXPECT_GT(w, 100u) << name;
    EXPECT_GT(h, 100u) << name;
    EXPECT_GT(png.size(), 5000u) << name << ": an image with something drawn";
    const std::string svg = read_text(out + "/" + name + ".svg");
    EXPECT_NE(svg.find("<svg"), std::string::npos) << name;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << name;
    EXPECT_NE(index.find("src='" + name + ".png'"), std::string::npos) << name;
  }
  for (const char* section : {"Trajectory and CLIK", "Control", "Identification", "Tuning"})
    EXPECT_NE(index.find(section), std::string::npos) << section;
}

}  // namespace
}  // namespace robotune
