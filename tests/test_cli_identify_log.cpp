// Issue 14: `robotune identify --data LOG.csv` on a robot file's problem. The log is the UR5
// problem's plant (payload, drives, encoder noise 1e-5 rad, torque noise 0.05 N m) recorded
// at 1 kHz by the library's simulator; the CLI sees only the file. Checks: the JSON keys the
// issue names, held-out validation at the torque noise, the consistent fit physical, a log
// with other column names, ms, degrees and a 5 ms gap giving the same base parameters as the
// clean log within 1 %, and bad logs as usage errors naming the file, row and column.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "robotune/identification/chain_identification.hpp"
#include "robotune/identification/excitation_design.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/problem/load_problem.hpp"
#include "support/run_command.hpp"
#include "support/run_json.hpp"

namespace robotune {
namespace {

using testing::cli;
using testing::run_command;

const std::string kUr5 = std::string(ROBOTUNE_SOURCE_DIR) + "/problems/ur5_pick_place.yaml";

std::string temp(const std::string& name) { return ::testing::TempDir() + "identify_log_" + name; }

// 12 s of the problem's default excitation on its plant, written as a user's file:
// `user` renames the columns (time, pos_i, eff_i), writes t in ms and q in degrees, and cuts
// 4 rows out at t = 5 s (a 5 ms step).
void write_log(const std::string& path, bool user) {
  const Problem p = load_problem(kUr5);
  const SerialChain<double, 6> k(p.robot.file->chain);
  const auto plant = k.with_payload(p.plant_payload, p.chain.plant_payload_com, p.chain.plant_payload_inertia);
  const auto nominal = k.with_payload(p.controller_model_payload, p.chain.model_payload_com, p.chain.model_payload_inertia);
  ChainIdentificationSettings s;
  s.noise_q = Eigen::VectorXd::Constant(6, 1e-5);
  const auto ex = design_chain_excitation(nominal, s.period, s.harmonics, s.seed);
  const auto raw = simulate_chain_raw_log(plant, nominal, ex, 12.0, s, 5u);
  std::ofstream out(path);
  out.precision(17);
  out << (user ? "time" : "t");
  for (int i = 0; i < 6; ++i) out << "," << (user ? "pos_" + std::to_string(i) : "q" + std::to_string(i + 1));
  for (int i = 0; i < 6; ++i) out << "," << (user ? "eff_" + std::to_string(i) : "tau" + std::to_string(i + 1));
  out << "\n";
  for (std::size_t r = 0; r < raw.size(); ++r) {
    if (user && r >= 5000 && r < 5004) continue;
    out << raw.t[r] * (user ? 1e3 : 1.0);
    for (int i = 0; i < 6; ++i) out << "," << raw.q[r](i) * (user ? 180.0 / kPi : 1.0);
    for (int i = 0; i < 6; ++i) out << "," << raw.tau[r](i);
    out << "\n";
  }
}

std::string user_columns() {
  std::string map = "t=time";
  for (int i = 0; i < 6; ++i) map += ",q" + std::to_string(i + 1) + "=pos_" + std::to_string(i);
  for (int i = 0; i < 6; ++i) map += ",tau" + std::to_string(i + 1) + "=eff_" + std::to_string(i);
  return map;
}

TEST(IdentifyLog, AUserLogWithColumnsUnitsAndAGapIdentifiesTheCleanLogsModel) {
  const std::string clean_log = temp("clean.csv"), user_log = temp("user.csv");
  write_log(clean_log, false);
  write_log(user_log, true);
  const nlohmann::json clean = testing::run_cli_json("identify --no-closed-loop --consistent --problem " + kUr5 +
                                                     " --data " + clean_log + " --out " + temp("out_clean"));
  ASSERT_FALSE(clean.is_null());
  const nlohmann::json user =
      testing::run_cli_json("identify --no-closed-loop --consistent --problem " + kUr5 + " --data " + user_log +
                            " --columns " + user_columns() + " --units t=ms,q=deg --out " + temp("out_user"));
  ASSERT_FALSE(user.is_null());
  for (const nlohmann::json* j : {&clean, &user}) {
    EXPECT_EQ((*j)["excitation"], "log");
    EXPECT_TRUE((*j)["physically_consistent"].get<bool>());
    EXPECT_GT((*j)["condition_number"].get<double>(), 1.0);
    ASSERT_EQ((*j)["validation_rms_torque"].size(), 6u);
    for (const auto& v : (*j)["validation_rms_torque"]) {  // held out: the last quarter
      EXPECT_GT(v.get<double>(), 0.9 * 0.05);
      EXPECT_LT(v.get<double>(), 1.2 * 0.05);
    }
    EXPECT_EQ((*j)["log"]["validation"], "held_out_block");
    EXPECT_FALSE((*j)["parameters"][0].contains("truth"));  // a log has no truth
    EXPECT_FALSE((*j)["parameters"][0].contains("relative_error"));
    EXPECT_TRUE((*j)["parameters"][0].contains("relative_std_dev"));
  }
  EXPECT_EQ(clean["log"]["gaps"], 0);
  EXPECT_EQ(user["log"]["gaps"], 1);
  // The spectrum bridges the 5 ms gap: the same cutoff as the clean log's (7.5 Hz).
  EXPECT_TRUE(user["log"]["cutoff_from_spectrum"].get<bool>());
  EXPECT_DOUBLE_EQ(user["log"]["filter_cutoff"].get<double>(), clean["log"]["filter_cutoff"].get<double>());
  EXPECT_EQ(user["log"]["file"], user_log);
  int checked = 0;
  for (std::size_t k = 0; k < clean["parameters"].size(); ++k) {
    const auto& a = clean["parameters"][k];
    if (a["relative_std_dev"].get<double>() > 0.02) continue;
    ++checked;
    const double e = a["estimate"].get<double>(), u = user["parameters"][k]["estimate"].get<double>();
    EXPECT_NEAR(u, e, 0.01 * std::abs(e)) << a["name"];
  }
  EXPECT_GE(checked, 15);
  // The identified model file exists; the parameters file has no truth column.
  std::ifstream csv(temp("out_user") + "/identified_base_parameters.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "index,estimate,std_dev,relative_std_dev,consistent_estimate");
  EXPECT_TRUE(std::filesystem::exists(temp("out_user") + "/identified.yaml"));
}

// The workflow on the command line: `identify` on generated data writes the log it fitted as
// the sensors gave it (identification_log.csv: t, q, tau; here with a torque offset per joint
// and encoders of σ = 1e-5 rad); `identify --data` on that log with the Coulomb friction and
// offsets and the consistent fit: physical, the offsets recovered, and the held-out block's
// torque RMS within [0.9, 1.2] σ on every joint.
TEST(IdentifyLog, TheGeneratedLogIdentifiesWithOffsetsOnAHeldOutBlock) {
  const std::string problem = temp("offsets.yaml");
  std::ofstream(problem) << "extends: " << kUr5
                         << "\nidentification:\n  duration: 16\n  noise_q: 1e-5\n"
                            "  torque_offset: [0.8, -0.5, 0.3, 0.2, -0.1, 0.05]\n";
  const nlohmann::json gen = testing::run_cli_json("identify --no-closed-loop --problem " + problem + " --out " + temp("gen"));
  ASSERT_FALSE(gen.is_null());
  // The generated data's own fit, with σ = 1e-5 rad encoders: the filter's cutoff chosen from
  // the excitation and the noise (9.1 Hz) keeps its second trajectory's RMS within 1.2 σ
  // (observed 1.07 σ at most); the former fixed 20 Hz gave 1.85 σ, 2.28 σ and 1.33 σ on
  // joints 1 to 3.
  const double cutoff = gen["filter_cutoff"].get<double>();
  EXPECT_GT(cutoff, 7.5);
  EXPECT_LT(cutoff, 20.0);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_GT(gen["validation_rms_torque"][k].get<double>(), 0.9 * 0.05) << k;
    EXPECT_LT(gen["validation_rms_torque"][k].get<double>(), 1.2 * 0.05) << k;
  }
  const std::string log = temp("gen") + "/identification_log.csv";
  ASSERT_TRUE(std::filesystem::exists(log));
  const nlohmann::json j = testing::run_cli_json("identify --no-closed-loop --consistent --friction coulomb --problem " +
                                                 problem + " --data " + log + " --out " + temp("fit"));
  ASSERT_FALSE(j.is_null());
  EXPECT_TRUE(j["physically_consistent"].get<bool>());
  EXPECT_EQ(j["friction"], "coulomb");
  const std::vector<double> truth{0.8, -0.5, 0.3, 0.2, -0.1, 0.05};
  ASSERT_EQ(j["offsets"].size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(j["offsets"][k].get<double>(), truth[k], 0.05) << k;
    EXPECT_GT(j["validation_rms_torque"][k].get<double>(), 0.9 * 0.05) << k;
    EXPECT_LT(j["validation_rms_torque"][k].get<double>(), 1.2 * 0.05) << k;
  }
  // validation_torque.csv: measured, identified and nominal torque; its columns give the
  // JSON's two RMS. The nominal model knows no offset (0.8 to 0.2 N m on joints 1 to 4).
  {
    std::ifstream csv(temp("fit") + "/validation_torque.csv");
    std::string line;
    std::getline(csv, line);
    std::string expected = "t";
    for (const char* prefix : {"tau", "tau_hat", "tau_nominal"})
      for (int i = 1; i <= 6; ++i) expected += std::string(",") + prefix + std::to_string(i);
    EXPECT_EQ(line, expected);
    std::vector<double> fit(6, 0.0), nominal(6, 0.0);
    int rows = 0;
    while (std::getline(csv, line)) {
      std::vector<double> v;
      std::stringstream cells(line);
      for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::stod(cell));
      ASSERT_EQ(v.size(), 19u);
      for (std::size_t k = 0; k < 6; ++k) {
        fit[k] += (v[1 + k] - v[7 + k]) * (v[1 + k] - v[7 + k]);
        nominal[k] += (v[1 + k] - v[13 + k]) * (v[1 + k] - v[13 + k]);
      }
      ++rows;
    }
    ASSERT_EQ(rows, j["log"]["validation_samples"].get<int>());
    ASSERT_EQ(j["nominal_validation_rms_torque"].size(), 6u);
    for (std::size_t k = 0; k < 6; ++k) {
      const double a = j["validation_rms_torque"][k].get<double>(), b = j["nominal_validation_rms_torque"][k].get<double>();
      EXPECT_NEAR(std::sqrt(fit[k] / rows), a, 1e-9 * a) << k;  // written at full precision
      EXPECT_NEAR(std::sqrt(nominal[k] / rows), b, 1e-9 * b) << k;
      if (k < 4) EXPECT_GT(b, std::abs(truth[k])) << k;
    }
    // Joint 6, where the payload adds little (0.059 N m without the offsets), shows that the
    // nominal prediction has no offset (0.077 N m with its 0.05 N m).
    EXPECT_GT(j["nominal_validation_rms_torque"][5].get<double>(), 0.068);
  }

  // The same log with 4 rows cut out at 5 s (a 5 ms gap): its spectrum bridges the gap, so the
  // cutoff is the whole log's (7.5 Hz; the 5 s before the gap alone gave 10.0 Hz).
  const std::string gapped = temp("gapped.csv");
  {
    std::ifstream in(log);
    std::ofstream out(gapped);
    std::string line;
    for (int row = 0; std::getline(in, line); ++row)
      if (row < 5001 || row > 5004) out << line << "\n";
  }
  const nlohmann::json whole = testing::run_cli_json("identify --no-closed-loop --problem " + problem + " --data " + log +
                                                     " --out " + temp("whole"));
  const nlohmann::json cut = testing::run_cli_json("identify --no-closed-loop --problem " + problem + " --data " + gapped +
                                                   " --out " + temp("cut"));
  ASSERT_FALSE(whole.is_null());
  ASSERT_FALSE(cut.is_null());
  EXPECT_EQ(cut["log"]["gaps"], 1);
  EXPECT_DOUBLE_EQ(cut["log"]["filter_cutoff"].get<double>(), whole["log"]["filter_cutoff"].get<double>());
}

TEST(IdentifyLog, BadLogsAreUsageErrorsNamingFileRowAndColumn) {
  const std::string log = temp("bad.csv");
  {
    std::ofstream out(log);
    out << "t,q1,q2,q3,q4,q5,q6,tau1,tau2,tau3,tau4,tau5,tau6\n0,0,0,0,0,0,0,0,0,0,0,0,0\n"
           "0.001,0,0,x,0,0,0,0,0,0,0,0,0\n";
  }
  const std::string out = temp("bad_out");
  std::filesystem::remove_all(out);
  const auto cell = run_command(cli() + " identify --problem " + kUr5 + " --data " + log + " --out " + out);
  EXPECT_EQ(cell.status, 2) << cell.err;
  EXPECT_NE(cell.err.find(log + ":3: column 'q3' = 'x'"), std::string::npos) << cell.err;
  const auto column = run_command(cli() + " identify --problem " + kUr5 + " --data " + log + " --columns t=time --out " + out);
  EXPECT_EQ(column.status, 2);
  EXPECT_NE(column.err.find("no column 'time' for t"), std::string::npos) << column.err;
  const auto missing = run_command(cli() + " identify --problem " + kUr5 + " --data " + temp("none.csv") + " --out " + out);
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("none.csv"), std::string::npos) << missing.err;
  const auto units = run_command(cli() + " identify --problem " + kUr5 + " --data " + log + " --units q=grad --out " + out);
  EXPECT_EQ(units.status, 2);
  EXPECT_NE(units.err.find("--units q=grad"), std::string::npos) << units.err;
  const auto alone = run_command(cli() + " identify --problem " + kUr5 + " --units q=deg --out " + out);
  EXPECT_EQ(alone.status, 2);
  EXPECT_NE(alone.err.find("give the log with --data"), std::string::npos) << alone.err;
  EXPECT_FALSE(std::filesystem::exists(out));  // refused before the output folder
}

// `robotune excite` on the Panda problem: the keys the issue names, at least 5 times below the
// median of the random draws, the trajectory file at rest at its ends; `identify` following
// the excitation file (identification.excitation_file, relative to the problem that writes
// it) fits better conditioned data than with the default excitation.
TEST(Excite, ThePandasOptimizedExcitationBeatsRandomDrawsAndIdentifyFollowsIt) {
  const std::string panda = std::string(ROBOTUNE_SOURCE_DIR) + "/problems/panda_redundant.yaml";
  const std::string out = temp("excite");
  const nlohmann::json j = testing::run_cli_json("excite --problem " + panda + " --out " + out);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["criterion"], "cond");
  ASSERT_EQ(j["random_condition_numbers"].size(), 10u);
  std::vector<double> random = j["random_condition_numbers"].get<std::vector<double>>();
  std::sort(random.begin(), random.end());
  const double median = 0.5 * (random[4] + random[5]);
  // Observed 5.58 (22.96 against 128.1) with pagmo2's CMA-ES (the default when built in) and
  // the problem's 20000 evaluations; 4.94 before the free centres and the smoothed runs.
  EXPECT_GE(median / j["condition_number"].get<double>(), j["optimizer"] == "pagmo_cmaes" ? 5.0 : 3.0) << j.dump();
  EXPECT_EQ(j["starts"].get<int>(), 4);
  EXPECT_EQ(j["excitation_file"], out + "/excitation.yaml");
  std::ifstream csv(out + "/excitation.csv");
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_EQ(header.substr(0, 9), "t,q1,q2,q");
  std::vector<double> row;
  std::stringstream ss(first);
  for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
  ASSERT_EQ(row.size(), 22u);  // t, 7 q, 7 qd, 7 qdd
  for (int i = 8; i < 22; ++i) EXPECT_NEAR(row[static_cast<std::size_t>(i)], 0.0, 1e-9) << i;  // at rest

  const std::string problem = temp("excite_problem.yaml");
  std::ofstream(problem) << "extends: " << panda << "\nidentification:\n  excitation_file: " << out
                         << "/excitation.yaml\n";
  const nlohmann::json followed = testing::run_cli_json("identify --no-closed-loop --problem " + problem + " --out " + temp("excite_id"));
  const nlohmann::json plain = testing::run_cli_json("identify --no-closed-loop --problem " + panda + " --out " + temp("plain_id"));
  ASSERT_FALSE(followed.is_null());
  ASSERT_FALSE(plain.is_null());
  EXPECT_LT(followed["condition_number"].get<double>(), plain["condition_number"].get<double>());  // observed 35.9, 130
  // Stiffer tracking (identification.excitation_kp, excitation_kd) follows the design more
  // closely: the logged q against the design's q(t), RMS over joints and samples (observed
  // 0.064 rad with the defaults, 0.011 with 2500 and 100); the keys are checked (> 0) and are
  // a robot file's. (The fit's condition number, 35.9 and 36.4, is not the lag's: with the
  // design before the free centres it was 54 and 34.)
  const std::string stiff = temp("excite_stiff.yaml");
  std::ofstream(stiff) << "extends: " << problem << "\nidentification:\n  excitation_kp: 2500\n  excitation_kd: 100\n";
  const std::string stiff_out = temp("stiff_id");
  const nlohmann::json tight = testing::run_cli_json("identify --no-closed-loop --problem " + stiff + " --out " + stiff_out);
  ASSERT_FALSE(tight.is_null());
  const SerialChain<double> robot(load_problem(panda).robot.file->chain);
  const FourierExcitationCoefficients design = load_excitation_file(out + "/excitation.yaml", robot.joint_names());
  auto tracking_rms = [&](const std::string& folder) {
    std::ifstream log(folder + "/identification_log.csv");
    std::string line;
    std::getline(log, line);  // t, q1..q7, tau1..tau7
    double sum = 0.0;
    int count = 0;
    Eigen::VectorXd q, qd, qdd;
    while (std::getline(log, line)) {
      std::stringstream cells(line);
      std::vector<double> row;
      for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
      design.evaluate(row[0], q, qd, qdd);
      for (int i = 0; i < 7; ++i, ++count) sum += std::pow(row[static_cast<std::size_t>(1 + i)] - q(i), 2);
    }
    return count > 0 ? std::sqrt(sum / count) : INFINITY;
  };
  const double loose_rms = tracking_rms(temp("excite_id")), tight_rms = tracking_rms(stiff_out);
  EXPECT_LT(tight_rms, 0.3 * loose_rms) << "defaults " << loose_rms << " rad, stiff " << tight_rms << " rad";
  EXPECT_GT(tight_rms, 0.0);
  // The design with its amplitudes 20 times larger (an edited file, or one for another
  // robot): identify refuses it before any simulation, naming the file, joint and limit.
  FourierExcitationCoefficients loud = design;
  loud.sine *= 20.0;
  loud.cosine *= 20.0;
  const std::string loud_file = temp("excite_loud.yaml");
  write_excitation_file(loud_file, loud, robot.joint_names(), "amplified by 20");
  const std::string loud_problem = temp("excite_loud_problem.yaml");
  std::ofstream(loud_problem) << "extends: " << panda << "\nidentification:\n  excitation_file: " << loud_file << "\n";
  std::filesystem::remove_all(temp("loud_id"));  // a folder left by an earlier run of the test
  const auto refused = run_command(cli() + " identify --problem " + loud_problem + " --out " + temp("loud_id"));
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_NE(refused.err.find(loud_file + " (identification.excitation_file of " + loud_problem + "): joint 'joint"),
            std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find(", beyond its "), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(temp("loud_id")));
  const std::string zero = temp("excite_zero.yaml");
  std::ofstream(zero) << "extends: " << panda << "\nidentification:\n  excitation_kd: 0\n";
  const auto bad_kd = run_command(cli() + " identify --problem " + zero + " --out " + temp("zero_id"));
  EXPECT_EQ(bad_kd.status, 2);
  EXPECT_NE(bad_kd.err.find("identification.excitation_kd"), std::string::npos) << bad_kd.err;
  const std::string scara_kp = temp("scara_kp.yaml");
  std::ofstream(scara_kp) << "extends: " << ROBOTUNE_SOURCE_DIR << "/problems/scara_seed.yaml\nidentification:\n  excitation_kp: 900\n";
  const auto on_scara = run_command(cli() + " identify --problem " + scara_kp + " --out " + temp("scara_kp_id"));
  EXPECT_EQ(on_scara.status, 2);
  EXPECT_NE(on_scara.err.find("is for robot files"), std::string::npos) << on_scara.err;

  const auto scara = run_command(cli() + " excite --out " + temp("excite_scara"));
  EXPECT_EQ(scara.status, 2);
  EXPECT_NE(scara.err.find("robot file"), std::string::npos) << scara.err;
  const auto criterion = run_command(cli() + " excite --problem " + panda + " --criterion det --out " + temp("x"));
  EXPECT_EQ(criterion.status, 2);
}

// The criterion's columns follow the friction the identification fits: identification.friction
// in the problem, or --friction (the Panda's 69 base parameters with the chain's own friction;
// 55 without the 14 Coulomb ones; 55 + 7 symmetric Coulomb + 7 offsets with coulomb; 69 + 7
// offsets with offset).
TEST(Excite, TheFrictionTheIdentificationFitsChoosesTheColumns) {
  const std::string panda = std::string(ROBOTUNE_SOURCE_DIR) + "/problems/panda_redundant.yaml";
  const std::string quick = " --max-evals 400 --starts 1";
  const nlohmann::json model = testing::run_cli_json("excite --problem " + panda + quick + " --out " + temp("fx_model"));
  ASSERT_FALSE(model.is_null());
  EXPECT_EQ(model["friction"], "model");
  EXPECT_EQ(model["parameters"].get<int>(), 69);
  const nlohmann::json viscous =
      testing::run_cli_json("excite --problem " + panda + quick + " --friction viscous --out " + temp("fx_viscous"));
  ASSERT_FALSE(viscous.is_null());
  EXPECT_EQ(viscous["friction"], "viscous");
  EXPECT_EQ(viscous["parameters"].get<int>(), 55);
  const std::string problem = temp("fx_coulomb.yaml");
  std::ofstream(problem) << "extends: " << panda << "\nidentification:\n  friction: coulomb\n";
  const nlohmann::json coulomb = testing::run_cli_json("excite --problem " + problem + quick + " --out " + temp("fx_coulomb"));
  ASSERT_FALSE(coulomb.is_null());
  EXPECT_EQ(coulomb["friction"], "coulomb");
  EXPECT_EQ(coulomb["parameters"].get<int>(), 69);
  EXPECT_NE(coulomb["condition_number"].get<double>(), model["condition_number"].get<double>());
  // offset: the chain's own friction and an offset per joint (69 + 7), on the Panda with the
  // published friction's widths; with the sharp default sign, as identify, a usage error (the
  // criterion's grid holds the design's rest point, where the two part exactly: without the
  // check the design reports a condition number that identify then refuses).
  const nlohmann::json offset = testing::run_cli_json("excite --problem " + std::string(ROBOTUNE_SOURCE_DIR) +
                                                      "/problems/identification/panda_identification.yaml" + quick +
                                                      " --friction offset --out " + temp("fx_offset"));
  ASSERT_FALSE(offset.is_null());
  EXPECT_EQ(offset["friction"], "offset");
  EXPECT_EQ(offset["parameters"].get<int>(), 76);
  std::filesystem::remove_all(temp("fx_offset_sharp"));
  const auto sharp = run_command(cli() + " excite --problem " + panda + quick + " --friction offset --out " + temp("fx_offset_sharp"));
  EXPECT_EQ(sharp.status, 2) << sharp.err;
  EXPECT_NE(sharp.err.find("coulomb_width"), std::string::npos) << sharp.err;
  EXPECT_FALSE(std::filesystem::exists(temp("fx_offset_sharp")));
  // A width of 5 mrad/s on joint 5: the design passes within it near its rest points only
  // (q̇ grows as t² there), where identify's data, trimmed and lagging, do not: refused too.
  const std::string narrow = temp("fx_narrow.yaml");
  {
    const Problem p = load_problem(std::string(ROBOTUNE_SOURCE_DIR) + "/problems/identification/panda_identification.yaml");
    std::ostringstream text;
    text << "extends: " << ROBOTUNE_SOURCE_DIR << "/problems/panda_redundant.yaml\nrobot:\n  file: " << p.robot.file->path
         << "\n  drives:\n";
    for (const JointDescription& j : p.robot.file->chain.joints)
      text << "    " << j.name << ": {coulomb: [" << j.friction.coulomb << ", " << j.friction.coulomb_negative
           << "], coulomb_width: " << (j.name == "joint5" ? 0.005 : j.friction.coulomb_width) << "}\n";
    std::ofstream(narrow) << text.str();
  }
  std::filesystem::remove_all(temp("fx_narrow"));
  const auto thin = run_command(cli() + " excite --problem " + narrow + quick + " --friction offset --out " + temp("fx_narrow"));
  EXPECT_EQ(thin.status, 2) << thin.err;
  EXPECT_NE(thin.err.find("joint 'joint5'"), std::string::npos) << thin.err;
  const auto bad = run_command(cli() + " excite --problem " + panda + " --friction sigmoid --out " + temp("fx_bad"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--friction"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(temp("fx_bad")));
}

// excitation.csv samples one period at simulation.step, from t = 0 to the period: a step that
// does not divide it ends on the period (at rest, with a note), and a step too coarse for the
// highest harmonic (a step of 2 s once gave a 3-row file) is refused before the design.
TEST(Excite, TheTrajectoryCsvEndsAtThePeriodAndNeedsAFineEnoughStep) {
  const std::string panda = std::string(ROBOTUNE_SOURCE_DIR) + "/problems/panda_redundant.yaml";
  const std::string odd = temp("csv_odd_step.yaml");
  std::ofstream(odd) << "extends: " << panda << "\nsimulation:\n  step: 0.003\n  duration: 3.0\n";  // a multiple of the step
  std::filesystem::remove_all(temp("csv_odd"));
  const auto run = run_command(cli() + " excite --problem " + odd + " --max-evals 400 --starts 1 --out " + temp("csv_odd"));
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("does not divide identification.period = 4 s: the last row of excitation.csv, at the period, "
                         "follows a step of 0.004 s"),
            std::string::npos)
      << run.err;
  std::ifstream in(temp("csv_odd") + "/excitation.csv");
  std::string line, last, before;
  int rows = 0;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    before = last;
    last = line;
    ++rows;
  }
  EXPECT_EQ(rows, 1334);  // t = 0, 0.003, ..., 3.996 (1333 rows) and t = 4: the 1 ms leftover joins the last step
  auto cells = [](const std::string& l) {
    std::vector<double> v;
    std::stringstream s(l);
    std::string c;
    while (std::getline(s, c, ',')) v.push_back(std::stod(c));
    return v;
  };
  const std::vector<double> end = cells(last), penultimate = cells(before);
  ASSERT_EQ(end.size(), 22u);  // t, 7 q, 7 qd, 7 qdd
  EXPECT_DOUBLE_EQ(end[0], 4.0);
  EXPECT_NEAR(penultimate[0], 3.996, 1e-12);
  for (int i = 8; i < 22; ++i) EXPECT_NEAR(end[static_cast<std::size_t>(i)], 0.0, 1e-9) << "column " << i;  // at rest

  const std::string coarse = temp("csv_coarse_step.yaml");
  std::ofstream(coarse) << "extends: " << panda << "\nsimulation:\n  step: 0.1\n";
  std::filesystem::remove_all(temp("csv_coarse"));
  const auto refused = run_command(cli() + " excite --problem " + coarse + " --max-evals 400 --starts 1 --out " + temp("csv_coarse"));
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_NE(refused.err.find("simulation.step = 0.1 s"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("at most 0.0666667 s (20 points a cycle)"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(temp("csv_coarse")));
  // A period of 5000 s at 1 ms is more rows than a log may have: refused before the design.
  const std::string longer = temp("csv_long_period.yaml");
  std::ofstream(longer) << "extends: " << panda << "\nidentification:\n  period: 5000\n";
  std::filesystem::remove_all(temp("csv_long"));
  const auto huge = run_command(cli() + " excite --problem " + longer + " --max-evals 400 --starts 1 --out " + temp("csv_long"));
  EXPECT_EQ(huge.status, 2) << huge.err;
  EXPECT_NE(huge.err.find("identification.period and simulation.step, excitation.csv: a period of 5000 s at a step of 0.001 s "
                          "is 5e+06 rows, more than the 4000000 of a log"),
            std::string::npos)
      << huge.err;
  EXPECT_FALSE(std::filesystem::exists(temp("csv_long")));
}

// excitation.csv's rows (excitation_csv_layout): the leftover of a step that does not divide
// the period joins the last step when under half a step, else it is one shorter step.
TEST(Excite, TheTrajectoryCsvLayout) {
  const ExcitationCsvLayout even = excitation_csv_layout(4.0, 0.001);
  EXPECT_EQ(even.rows, 4001);
  EXPECT_EQ(even.regular, 4000);
  EXPECT_TRUE(even.uniform);
  EXPECT_NEAR(even.last_step, 0.001, 1e-15);
  const ExcitationCsvLayout small = excitation_csv_layout(4.0, 0.003);  // leftover 1 ms
  EXPECT_EQ(small.rows, 1334);
  EXPECT_FALSE(small.uniform);
  EXPECT_NEAR(small.last_step, 0.004, 1e-12);
  const ExcitationCsvLayout more = excitation_csv_layout(1.0, 0.3);  // leftover 0.1 s: < 0.15
  EXPECT_EQ(more.rows, 4);                                          // 0, 0.3, 0.6, then 1.0
  EXPECT_NEAR(more.last_step, 0.4, 1e-12);
  const ExcitationCsvLayout shorter = excitation_csv_layout(1.0, 0.35);  // leftover 0.3 s: >= 0.175
  EXPECT_EQ(shorter.rows, 4);                                           // 0, 0.35, 0.7, then 1.0
  EXPECT_NEAR(shorter.last_step, 0.3, 1e-12);
  for (const auto& [period, step] : std::vector<std::pair<double, double>>{{0.0, 1e-3}, {4.0, 0.0}, {4.0, -1.0}, {1e9, 1e-3}}) {
    bool refused = false;
    try {
      excitation_csv_layout(period, step);
    } catch (const Error&) {
      refused = true;
    }
    EXPECT_TRUE(refused) << period << " " << step;
  }
}

// A log whose motion does not excite every base parameter, though each column is nonzero
// (the first 0.7 s of a generated UR5 log, rank 55 of 58: joints 2, 4 and 5 turn one way only,
// so with friction coulomb their F_c and offset columns are one), is an input error naming the
// log and those joints, with the log's remedy: it was a NumericalFailure with generated data's
// hint ("a longer period, more harmonics"), exit 1.
TEST(IdentifyLog, ALogThatDoesNotExciteEveryParameterIsAnInputError) {
  const std::string problem = temp("rank.yaml");
  std::ofstream(problem) << "extends: " << ROBOTUNE_SOURCE_DIR
                         << "/problems/identification/ur5_identification.yaml\nidentification:\n  duration: 16\n"
                            "  noise_q: 1e-5\n  torque_offset: [0.8, -0.5, 0.3, 0.2, -0.1, 0.05]\n";
  ASSERT_FALSE(testing::run_cli_json("identify --no-closed-loop --problem " + problem + " --out " + temp("rank_gen")).is_null());
  const std::string log = temp("rank_gen") + "/identification_log.csv", start = temp("rank_start.csv");
  {
    std::ifstream in(log);
    std::ofstream out(start);
    std::string line;
    for (int k = 0; k < 700 && std::getline(in, line); ++k) out << line << "\n";  // the header and 699 rows
  }
  std::filesystem::remove_all(temp("rank_fit"));
  const auto r = run_command(cli() + " identify --no-closed-loop --problem " + problem + " --data " + start +
                             " --validation-data " + log + " --out " + temp("rank_fit"));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(start + ": the log's motion does not excite every base parameter (rank "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" of 58 in the fitted part"), std::string::npos) << r.err;
  // friction: coulomb; joints 2, 4 and 5 turn one way only in these 0.7 s.
  EXPECT_NE(r.err.find("turn one way only in it, so their Coulomb friction and torque offset cannot be told apart"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("robotune excite designs one"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(temp("rank_fit")));
}

// A joint whose range is a nanoradian still moves a little in the design (its limits do not
// meet), and the design's condition number is then tens of millions: written (the limits
// allow it), with a note on stderr that names the likely cause; the UR5's own design gets none.
TEST(Excite, APoorlyConditionedDesignGetsANote) {
  const std::string dir = temp("tiny_range");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string robot;
  {
    std::ifstream in(std::string(ROBOTUNE_SOURCE_DIR) + "/robots/ur5.yaml");
    std::stringstream text;
    text << in.rdbuf();
    robot = text.str();
  }
  const std::string wide = "limits: {lower: -2*pi, upper: 2*pi, velocity: pi, effort: 28}";
  const std::size_t last = robot.rfind(wide);  // joint 6
  ASSERT_NE(last, std::string::npos);
  robot.replace(last, wide.size(), "limits: {lower: 0, upper: 1e-9, velocity: pi, effort: 28}");
  std::ofstream(dir + "/ur5_tiny.yaml") << robot;
  std::ofstream(dir + "/tiny.yaml") << "extends: " << ROBOTUNE_SOURCE_DIR
                                    << "/problems/identification/ur5_identification.yaml\nrobot:\n  file: ur5_tiny.yaml\n";
  const std::string quick = " --max-evals 400 --starts 1 --json";
  const auto tiny = run_command(cli() + " excite --problem " + dir + "/tiny.yaml" + quick + " --out " + dir + "/out");
  ASSERT_EQ(tiny.status, 0) << tiny.err;
  EXPECT_GT(nlohmann::json::parse(tiny.out)["condition_number"].get<double>(), 1e6);
  EXPECT_NE(tiny.err.find("is above 1000: the fit will magnify the torque noise"), std::string::npos) << tiny.err;
  const auto ur5 = run_command(cli() + " excite --problem " + ROBOTUNE_SOURCE_DIR +
                               "/problems/identification/ur5_identification.yaml" + quick + " --out " + dir + "/ur5");
  ASSERT_EQ(ur5.status, 0) << ur5.err;
  EXPECT_EQ(ur5.err.find("is above 1000"), std::string::npos) << ur5.err;
}

// problems/identification/panda_identification.yaml carries Gaz et al.'s published friction as
// drives: asymmetric Coulomb pairs with per-joint widths w = 2/φ2 (0.12–0.39 rad/s). Its
// generated data (1e-5 rad encoders, σ = 0.05 N m) validate at the torque noise with the
// chain's own friction; the same log fitted by a problem with the sharp default sign does not
// (1.2–2.3 σ measured). With a torque offset added to the log, `--friction offset` (the
// chain's friction and an offset per joint) validates at the noise and finds the offsets;
// `coulomb` (one symmetric F_c and an offset) leaves the sigmoid's asymmetry near rest
// (1.47 σ on joint 2 measured).
TEST(IdentifyLog, ThePublishedPandaFrictionNeedsItsWidthsAndOffsetsTheirOwnFit) {
  const std::string dir = std::string(ROBOTUNE_SOURCE_DIR) + "/problems/identification/";
  const std::string problem = dir + "panda_identification.yaml";
  auto in_band = [](const nlohmann::json& j, double hi) {
    bool all = true;
    for (const auto& v : j["validation_rms_torque"]) all = all && v.get<double>() > 0.9 * 0.05 && v.get<double>() < hi * 0.05;
    return all;
  };
  auto worst = [](const nlohmann::json& j) {
    double w = 0;
    for (const auto& v : j["validation_rms_torque"]) w = std::max(w, v.get<double>() / 0.05);
    return w;
  };
  const nlohmann::json gen = testing::run_cli_json("identify --no-closed-loop --problem " + problem + " --out " + temp("gaz"));
  ASSERT_FALSE(gen.is_null());
  EXPECT_EQ(gen["friction"], "model");
  EXPECT_TRUE(in_band(gen, 1.2)) << gen["validation_rms_torque"];
  // The same log, the model's signs sharp (the widths dropped from the drives).
  const Problem p = load_problem(problem);
  std::string text = "extends: " + dir + "../panda_redundant.yaml\nrobot:\n  file: " + p.robot.file->path + "\n  drives:\n";
  for (const JointDescription& j : p.robot.file->chain.joints)
    text += "    " + j.name + ": {coulomb: [" + std::to_string(j.friction.coulomb) + ", " +
            std::to_string(j.friction.coulomb_negative) + "]}\n";
  std::ofstream(temp("gaz_sharp.yaml")) << text;
  const std::string log = temp("gaz") + "/identification_log.csv";
  const nlohmann::json own = testing::run_cli_json("identify --no-closed-loop --problem " + problem + " --data " + log + " --out " + temp("gaz_own"));
  const nlohmann::json sharp =
      testing::run_cli_json("identify --no-closed-loop --problem " + temp("gaz_sharp.yaml") + " --data " + log + " --out " + temp("gaz_sharp"));
  ASSERT_FALSE(own.is_null());
  ASSERT_FALSE(sharp.is_null());
  EXPECT_TRUE(in_band(own, 1.2)) << own["validation_rms_torque"];
  EXPECT_GT(worst(sharp), 1.5) << sharp["validation_rms_torque"];
  // A torque offset in the log: `offset` fits it beside F_c+ and F_c-; `coulomb` cannot.
  const std::vector<double> offset{0.3, -0.2, 0.15, 0.1, -0.1, 0.05, -0.05};
  std::ofstream(temp("gaz_offset.yaml")) << "extends: " << problem
                                         << "\nidentification:\n  torque_offset: [0.3, -0.2, 0.15, 0.1, -0.1, 0.05, -0.05]\n";
  const nlohmann::json off = testing::run_cli_json("identify --no-closed-loop --consistent --friction offset --problem " +
                                                   temp("gaz_offset.yaml") + " --out " + temp("gaz_offset"));
  const nlohmann::json sym = testing::run_cli_json("identify --no-closed-loop --consistent --friction coulomb --problem " +
                                                   temp("gaz_offset.yaml") + " --out " + temp("gaz_offset_c"));
  ASSERT_FALSE(off.is_null());
  ASSERT_FALSE(sym.is_null());
  EXPECT_EQ(off["friction"], "offset");
  EXPECT_TRUE(off["physically_consistent"].get<bool>());
  EXPECT_TRUE(in_band(off, 1.2)) << off["validation_rms_torque"];
  ASSERT_EQ(off["offsets"].size(), 7u);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(off["offsets"][j].get<double>(), offset[static_cast<std::size_t>(j)], 0.03) << "joint " << j + 1;
  EXPECT_GT(worst(sym), 1.3) << sym["validation_rms_torque"];
  // With the sharp default sign the offset and F_c+ - F_c- are one column: a usage error.
  std::filesystem::remove_all(temp("gaz_sharp_offset"));
  const auto one = run_command(cli() + " identify --no-closed-loop --friction offset --problem " + temp("gaz_sharp.yaml") +
                               " --data " + log + " --out " + temp("gaz_sharp_offset"));
  EXPECT_EQ(one.status, 2) << one.err;
  EXPECT_NE(one.err.find("joint '"), std::string::npos) << one.err;
  EXPECT_NE(one.err.find("coulomb_width"), std::string::npos) << one.err;
  EXPECT_FALSE(std::filesystem::exists(temp("gaz_sharp_offset")));
}

// A fit to data that excite little of the robot learns their noise in what they do not
// excite, and predicts new motion worse than the nominal model: the summary says so, on
// which joints, and what helps. The Panda whose nominal model is its plant (no payload),
// excited by a two-harmonic motion of 0.1 to 0.25 rad on every joint (at rest at t = 0:
// a1 = -2 a2, b1 = -4 b2), validated on the usual random design; the default excitation
// gets no such line.
TEST(IdentifyLog, ThePoorlyExcitedFitSaysTheNominalModelPredictsBetter) {
  const std::string panda = std::string(ROBOTUNE_SOURCE_DIR) + "/problems/identification/panda_identification.yaml";
  std::ofstream(temp("small_excitation.yaml"))
      << "period: 4\njoints: [joint1, joint2, joint3, joint4, joint5, joint6, joint7]\n"
         "centre: [0, 0, 0, -1.5708, 0, 1.8675, 0]\n"
         "sine:\n  - [-0.1, -0.1, -0.1, -0.1, -0.1, -0.1, -0.1]\n  - [0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05]\n"
         "cosine:\n  - [-0.08, -0.08, -0.08, -0.08, -0.08, -0.08, -0.08]\n  - [0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02]\n";
  std::ofstream(temp("exact_nominal.yaml")) << "extends: " << panda << "\nplant:\n  payload: 0.0\n";
  std::ofstream(temp("small.yaml")) << "extends: " << temp("exact_nominal.yaml")
                                    << "\nidentification:\n  excitation_file: " << temp("small_excitation.yaml") << "\n";
  const std::string line = "identify  the nominal model predicts the validation torque better on joints 1 2 ";
  const auto small = run_command(cli() + " identify --no-closed-loop --problem " + temp("small.yaml") + " --out " +
                                 temp("small"));
  ASSERT_EQ(small.status, 0) << small.err;
  EXPECT_NE(small.out.find(line), std::string::npos) << small.out;
  EXPECT_NE(small.out.find("base parameters are poorly excited; the consistent fit (identify --consistent, "
                           "identification.consistent: true) keeps the nominal"),
            std::string::npos)
      << small.out;
  const auto consistent = run_command(cli() + " identify --no-closed-loop --consistent --problem " + temp("small.yaml") +
                                      " --out " + temp("small_c"));
  ASSERT_EQ(consistent.status, 0) << consistent.err;
  EXPECT_NE(consistent.out.find(line), std::string::npos) << consistent.out;  // better, not as good
  EXPECT_EQ(consistent.out.find("--consistent"), std::string::npos) << consistent.out;
  const auto rich = run_command(cli() + " identify --no-closed-loop --problem " + temp("exact_nominal.yaml") + " --out " +
                                temp("rich"));
  ASSERT_EQ(rich.status, 0) << rich.err;
  EXPECT_NE(rich.out.find("validation torque RMS"), std::string::npos) << rich.out;
  EXPECT_EQ(rich.out.find("the nominal model predicts"), std::string::npos) << rich.out;
}

// The UR5 identification problem's consistent fit ends at Ceres' iteration cap (1000) while
// the cost still creeps along a wrist link's poorly seen directions (7377 iterations
// converge, with the same validation RMS to 6 digits): consistent_report says so and how flat
// the cost had become, not a bare NO_CONVERGENCE.
TEST(IdentifyLog, AConsistentFitEndedAtTheIterationCapSaysHowFlatTheCostWas) {
  const nlohmann::json j = testing::run_cli_json("identify --no-closed-loop --consistent --problem " +
                                                 std::string(ROBOTUNE_SOURCE_DIR) +
                                                 "/problems/identification/ur5_identification.yaml --out " + temp("out_cap"));
  ASSERT_FALSE(j.is_null());
  const std::string report = j["consistent_report"].get<std::string>();
  const std::string cap = "Termination: NO_CONVERGENCE (the iteration cap 1000; over its last 100 iterations the cost fell by ";
  const std::size_t at = report.find(cap);
  ASSERT_NE(at, std::string::npos) << report;
  const double fell = std::stod(report.substr(at + cap.size()));
  EXPECT_GT(fell, 0.0) << report;
  EXPECT_LT(fell, 1e-4) << report;  // observed 8.2e-6
  EXPECT_TRUE(j["physically_consistent"].get<bool>());
}

}  // namespace
}  // namespace robotune
