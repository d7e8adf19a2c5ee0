// 09 — Second-order CLIK of a redundant arm on a 6-D pose path: the Panda (7 joints, DH file)
// follows three tool poses (a via-point path with anticipation, the orientation turning in the
// same timing), once with the null-space motion that keeps the joints away from their limits
// and once without; both track the pose to round-off, and the null-space motion raises the
// smallest joint-limit margin.
//   example_09_chain_clik [FILE.yaml]      (run from the source tree; default the Panda)
#include <iostream>
#include <vector>

#include "robotune/clik/chain_clik.hpp"
#include "robotune/error.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/robot/dh_loader.hpp"

int main(int argc, char** argv) {
  using namespace robotune;
  const std::string file = argc > 1 ? argv[1] : "robots/panda.yaml";
  try {
    const SerialChain<double, 7> chain(load_dh_file(file));
    using Q = Vector<double, 7>;
    // Waypoints: the tool poses of three configurations; joint 3 heads for its upper limit.
    const Q q_a = (Q() << 0.1, -0.3, 2.0, -2.0, 0.1, 1.8, 0.5).finished();
    const Q dq = (Q() << 0.2, 0.2, 0.35, 0.2, 0.3, -0.2, 0.3).finished();
    std::vector<Vector<double, 3>> positions;
    std::vector<Eigen::Matrix3d> rotations;
    for (int w = 0; w < 3; ++w) {
      const FramePose<double> pose = chain.tool_pose(Q(q_a + w * dq));
      positions.push_back(pose.position);
      rotations.push_back(pose.rotation);
    }
    ViaPointPath<3> position(positions, {0.0, 1.0, 2.0}, {0.3}, 1.5);
    OrientationPath orientation(rotations, position);
    const PosePath path(std::move(position), std::move(orientation));

    // Start on the path: the numerical IK of the first pose.
    IkTarget target;
    target.position = positions[0];
    target.rotation = rotations[0];
    const IkSolution<7> ik = solve_inverse_kinematics(chain, target, Q(q_a.array() + 0.05), IkSettings{}, &q_a);
    if (!ik.converged) {
      std::cerr << file << ": " << ik.message << "\n";
      return 1;
    }

    ChainClikSettings settings;  // pose task, second order, K_P 2500, K_D 100, 1 ms
    const double duration = path.arrival_time() + 0.5;
    const ChainClikResult<7> with = run_chain_clik(chain, path, settings, ik.q, duration, 0.01);
    settings.null_space = false;
    const ChainClikResult<7> without = run_chain_clik(chain, path, settings, ik.q, duration, 0.01);
    std::cout << "with null space:    " << with.brief_report() << "\n"
              << "without null space: " << without.brief_report() << "\n"
              << "smallest joint-limit margin: " << with.min_joint_limit_margin << " rad with, "
              << without.min_joint_limit_margin << " rad without the null-space motion\n";
    return with.finite && without.finite && !with.limits_violated ? 0 : 1;
  } catch (const Error& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
