#pragma once
//! The pose of a frame in the base frame.

#include <Eigen/Core>

namespace robotune {

//! x_base = rotation · x_frame + position.
template <typename T>
struct FramePose {
  Eigen::Matrix<T, 3, 3> rotation;  //!< frame axes in the base frame
  Eigen::Matrix<T, 3, 1> position;  //!< frame origin in the base frame [m]
};

}  // namespace robotune
