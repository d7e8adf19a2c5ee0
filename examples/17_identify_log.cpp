// 17 — Identification from a recorded log (issue 14): record 12 s of the UR5 problem's plant
// at 1 kHz as a robot controller would write it (columns time, pos_i, eff_i; t in ms, q in
// degrees; encoder and torque noise), then identify it as `robotune identify --data LOG.csv
// --columns … --units t=ms,q=deg --consistent` does: read through the column map and units,
// the last quarter held out, the physically consistent fit.
//   example_17_identify_log [PROBLEM.yaml] [LOG.csv]   (defaults: the UR5 problem, ./ur5_log.csv)
#include <fstream>
#include <iostream>
#include <memory>

#include "robotune/identification/chain_identification.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"

int main(int argc, char** argv) {
  try {
    robotune::Problem problem = robotune::load_problem(argc > 1 ? argv[1] : "problems/ur5_pick_place.yaml");
    const std::string path = argc > 2 ? argv[2] : "ur5_log.csv";
    {  // the "robot": the problem's plant, followed under the default excitation
      const robotune::SerialChain<double, 6> arm(problem.robot.file->chain);
      const auto& c = problem.chain;
      const auto plant = arm.with_payload(problem.plant_payload, c.plant_payload_com, c.plant_payload_inertia);
      const auto nominal = arm.with_payload(problem.controller_model_payload, c.model_payload_com, c.model_payload_inertia);
      robotune::ChainIdentificationSettings s;
      s.noise_q = Eigen::VectorXd::Constant(6, 1e-5);  // [rad] encoders
      const auto excitation = robotune::design_chain_excitation(nominal, s.period, s.harmonics, s.seed);
      const auto raw = robotune::simulate_chain_raw_log(plant, nominal, excitation, 12.0, s, 1u);
      std::ofstream out(path);
      out.precision(12);
      out << "time,pos_0,pos_1,pos_2,pos_3,pos_4,pos_5,eff_0,eff_1,eff_2,eff_3,eff_4,eff_5\n";
      for (std::size_t k = 0; k < raw.size(); ++k) {
        out << raw.t[k] * 1e3;
        for (int i = 0; i < 6; ++i) out << "," << raw.q[k](i) * 180.0 / robotune::kPi;
        for (int i = 0; i < 6; ++i) out << "," << raw.tau[k](i);
        out << "\n";
      }
    }
    robotune::JointLogFormat format;
    format.columns = robotune::parse_log_columns(
        "t=time,q1=pos_0,q2=pos_1,q3=pos_2,q4=pos_3,q5=pos_4,q6=pos_5,"
        "tau1=eff_0,tau2=eff_1,tau3=eff_2,tau4=eff_3,tau5=eff_4,tau6=eff_5",
        6);
    robotune::parse_log_units("t=ms,q=deg", format);
    problem.identification.consistent = true;
    robotune::ChainPipelineIo io;
    io.identification_log = std::make_shared<const robotune::JointLog>(robotune::load_problem_log(problem, path, format));
    io.last_stage = robotune::ChainStage::kIdentify;
    io.all_stages = false;
    io.identification_closed_loop = false;
    const robotune::ChainPipelineSummary s = robotune::run_chain_pipeline(problem, io);
    std::cout << s.brief_report() << "held-out torque RMS [N m]:";
    for (double v : s.id_validation_rms_torque) std::cout << " " << v;
    std::cout << "\nthe nominal model's (the controller's, before identification) on the same samples:";
    for (double v : s.id_nominal_validation_rms_torque) std::cout << " " << v;
    std::cout << "\nphysically consistent: " << (s.id_physically_consistent ? "yes" : "no") << ", filter cutoff "
              << s.id_log_cutoff << " Hz (from the log's spectrum)\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "example 17: " << e.what() << "\n";
    return 1;
  }
}
