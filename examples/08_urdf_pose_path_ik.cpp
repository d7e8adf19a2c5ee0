// 08 — A 6-D pose path for any arm, solved by numerical inverse kinematics: four tool poses
// (positions on a trapezoidal via-point path with anticipation, orientations turning about
// the axes of the relative rotations, spec orientation-path.md), each sample solved from the
// previous solution so that one branch is followed. The chain has dynamic-size storage, so
// one instantiation serves any joint count (model/chain_dispatch.hpp's visit_chain picks a
// fixed-size one for speed, at the cost of compiling the work once per joint count).
//   example_08_urdf_pose_path_ik [FILE.urdf]      (run from the source tree; default UR5)
#include <algorithm>
#include <iostream>
#include <vector>

#include "robotune/clik/numerical_ik.hpp"
#include "robotune/error.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/robot/urdf_loader.hpp"
#include "robotune/trajectory/orientation_path.hpp"

int main(int argc, char** argv) {
  using namespace robotune;
  const std::string file = argc > 1 ? argv[1] : "robots/ur5.urdf";
  try {
    using Chain = SerialChain<double, Eigen::Dynamic>;
    using Q = Eigen::VectorXd;
    const Chain chain(load_urdf(file));
    {
      const int n = chain.dof();
      // Waypoints: the tool poses of four configurations around the middle of the limits.
      std::vector<Vector<double, 3>> positions;
      std::vector<Eigen::Matrix3d> rotations;
      Q q = Q::Zero(n);
      for (int i = 0; i < n; ++i)
        q(i) = 0.5 * (std::max(chain.joint_limits().lower[i], -2.0) + std::min(chain.joint_limits().upper[i], 2.0)) + 0.3;
      const Q start = q;
      for (int w = 0; w < 4; ++w) {
        Q qw = start;
        for (int i = 0; i < n; ++i) qw(i) += 0.25 * w * (i % 2 ? -1.0 : 1.0);
        const FramePose<double> pose = chain.tool_pose(qw);
        positions.push_back(pose.position);
        rotations.push_back(pose.rotation);
      }
      const ViaPointPath<3> path(positions, {0.0, 1.0, 2.0, 3.0}, {0.2}, 1.5);
      const OrientationPath orientation(rotations, path);

      double worst_p = 0.0, worst_o = 0.0;
      int iterations = 0, samples = 0;
      for (double t = 0.0; t <= 3.0 + 1e-9; t += 0.01, ++samples) {
        IkTarget target;
        target.position = path.evaluate(t).position;
        target.rotation = orientation.evaluate(t).rotation;
        const IkSolution<Chain::kDof> s = solve_inverse_kinematics(chain, target, q, IkSettings{}, &q);
        if (!s.converged) {
          std::cerr << file << ": t = " << t << " s: " << s.message << "\n";
          return 1;
        }
        worst_p = std::max(worst_p, s.position_error);
        worst_o = std::max(worst_o, s.orientation_error);
        iterations += s.iterations;
        q = s.q;
      }
      std::cout << file << ": " << n << " joints, " << samples << " poses solved along the path, "
                << static_cast<double>(iterations) / samples << " iterations each on average\n"
                << "largest error left: position " << worst_p << " m, orientation " << worst_o << " rad\n"
                << "final q = " << q.transpose() << "\n";
      return 0;
    }
  } catch (const Error& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
