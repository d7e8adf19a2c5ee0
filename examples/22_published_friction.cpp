// 22 — A published friction model in the chain (issue 14): the Panda problem whose drives
// carry Gaz et al. 2019's sigmoid friction as asymmetric Coulomb pairs with per-joint widths
// (robot.drives.<joint>.coulomb: [F_c+, F_c-], coulomb_width: 2/phi2). Prints the chain's
// friction against the published sigmoid, then identifies the problem's generated data
// (1e-5 rad encoders, 0.05 N m torque noise, a torque offset per joint) with
// identification.friction = offset, as `robotune identify --friction offset` does.
//   example_22_published_friction [PROBLEM.yaml]
//   (default: problems/identification/panda_identification.yaml)
#include <algorithm>
#include <cmath>
#include <iostream>

#include "robotune/model/serial_chain.hpp"
#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"

namespace {

// Gaz et al. 2019, Table I: phi1 [N m], phi2 [s/rad], phi3 [rad/s] per joint.
constexpr double kPhi[7][3] = {{0.54615, 5.1181, 0.039533},  {0.87224, 9.0657, 0.025882}, {0.64068, 10.136, -0.04607},
                               {1.2794, 5.5903, 0.036194},   {0.83904, 8.3469, 0.026226}, {0.30301, 17.133, -0.021047},
                               {0.56489, 10.336, 0.0035526}};

double sigmoid(int j, double qd) {
  const double* p = kPhi[j];
  return p[0] / (1.0 + std::exp(-p[1] * (qd + p[2]))) - p[0] / (1.0 + std::exp(-p[1] * p[2]));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    robotune::Problem problem =
        robotune::load_problem(argc > 1 ? argv[1] : "problems/identification/panda_identification.yaml");
    const robotune::SerialChain<double, 7> arm(problem.robot.file->chain);
    std::cout << "joint  width [rad/s]  max |chain - published| over |qd| <= 2 rad/s [N m]\n";
    for (int j = 0; j < 7; ++j) {
      double worst = 0.0;
      for (int k = -400; k <= 400; ++k) {
        Eigen::Matrix<double, 7, 1> qd = Eigen::Matrix<double, 7, 1>::Zero();
        qd(j) = 0.005 * k;
        worst = std::max(worst, std::abs(arm.friction_torque<double>(qd)(j) - sigmoid(j, qd(j))));
      }
      std::cout << "  " << j + 1 << "    " << arm.joint(j).coulomb_width << "        " << worst << "\n";
    }
    problem.identification.friction = robotune::FrictionFit::kOffset;
    problem.chain.id_torque_offset = (Eigen::VectorXd(7) << 0.3, -0.2, 0.15, 0.1, -0.1, 0.05, -0.05).finished();  // [N m]
    problem.identification.consistent = true;
    robotune::ChainPipelineIo io;
    io.last_stage = robotune::ChainStage::kIdentify;
    io.all_stages = false;
    io.identification_closed_loop = false;
    const robotune::ChainPipelineSummary s = robotune::run_chain_pipeline(problem, io);
    std::cout << s.brief_report() << "held-out torque RMS [N m]:";
    for (double v : s.id_validation_rms_torque) std::cout << " " << v;
    std::cout << "\nfitted offsets [N m]:";
    for (double v : s.id_offsets) std::cout << " " << v;
    std::cout << "\nphysically consistent: " << (s.id_physically_consistent ? "yes" : "no") << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "example 22: " << e.what() << "\n";
    return 1;
  }
}
