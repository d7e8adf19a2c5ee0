// robotune report: every figure exists as a valid, non-empty PNG and SVG, and index.html
// shows each of them.

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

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

// The same checks on a robot file (the UR5, 6 joints), whose figures are drawn from the
// main job's files; the captions state this run's numbers, compared here with `robotune run
// --json` on the same problem (the pipeline is deterministic).
TEST(CliReport, ChainFiguresForNJointsWithCaptionsFromTheRun) {
  const std::string problem = std::string(ROBOTUNE_SOURCE_DIR) + "/problems/ur5_pick_place.yaml";
  const std::string out = ::testing::TempDir() + "robotune_chain_report";
  const auto r = run_command(cli() + " report --json --problem " + problem + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto run = run_command(cli() + " run --json --problem " + problem + " --out " + out + "_run");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto s = nlohmann::json::parse(run.out);
  const std::string index = read_text(out + "/index.html");
  std::map<std::string, std::string> captions;
  for (const auto& f : j["figures"]) {
    const std::string name = f["name"];
    captions[name] = f["caption"];
    const auto [w, h] = png_size(read_text(out + "/" + name + ".png"));
    EXPECT_GT(w, 100u) << name;
    EXPECT_GT(h, 100u) << name;
    const std::string svg = read_text(out + "/" + name + ".svg");
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << name;
    EXPECT_NE(index.find("src='" + name + ".png'"), std::string::npos) << name;
  }
  for (const char* name : {"path_3d", "path_pose", "clik_joints", "clik_errors", "control_position_errors",
                           "control_torques", "identification_parameters", "tuning_convergence"})
    EXPECT_EQ(captions.count(name), 1u) << name;
  // One curve per joint: the legends name all six joints of the DH table.
  const std::string torques = read_text(out + "/control_torques.svg");
  for (int i = 1; i <= 6; ++i)
    EXPECT_NE(torques.find("joint " + std::to_string(i)), std::string::npos) << i;
  // The joint that errs most in the nominal inverse-dynamics case, from the run's numbers.
  const auto& e = s["simulate"]["inverse_dynamics_nominal"]["max_abs_joint_error"];
  int worst = 0;
  for (int i = 1; i < static_cast<int>(e.size()); ++i)
    if (e[i].get<double>() > e[worst].get<double>()) worst = i;
  const std::string c = captions["control_position_errors"];
  const std::string expected = "inverse_dynamics_nominal ";
  const std::size_t at = c.find(expected);
  ASSERT_NE(at, std::string::npos) << c;
  const std::string segment = c.substr(at, c.find(';', at) - at);  // this case's part of the caption
  EXPECT_NE(segment.find("(joint " + std::to_string(worst + 1) + ")"), std::string::npos) << c;
  // The tuning caption's ratio is the run's tuned / baseline cost.
  std::ostringstream ratio;
  ratio.precision(3);
  ratio << s["tune"]["tuned_cost"].get<double>() / s["tune"]["baseline_cost"].get<double>() << "x)";
  EXPECT_NE(captions["tuning_convergence"].find(ratio.str()), std::string::npos) << captions["tuning_convergence"];
  for (const char* section : {"Trajectory and CLIK", "Control", "Identification", "Tuning"})
    EXPECT_NE(index.find(section), std::string::npos) << section;
  // `clik --plot` draws the figures of the stages it ran: the path's and the CLIK's.
  const auto clik = run_command(cli() + " clik --plot --json --problem " + problem + " --out " + out + "_clik");
  ASSERT_EQ(clik.status, 0) << clik.err;
  std::vector<std::string> files = nlohmann::json::parse(clik.out)["figures"];
  ASSERT_EQ(files.size(), 8u);  // 4 figures, PNG and SVG
  for (const std::string& f : files) EXPECT_TRUE(std::filesystem::exists(f)) << f;
  EXPECT_EQ(files[4], out + "_clik/clik_joints.png");
}

}  // namespace
}  // namespace robotune
