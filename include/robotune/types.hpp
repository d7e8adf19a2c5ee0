#pragma once
//! Fixed-size Eigen aliases shared by every family.

#include "robotune/types.hpp"
#include <Eigen/Core>

namespace robotune {

//! π to double precision (kPi is POSIX, not standard C++17).
inline constexpr double kPi = 3.14159265358979323846;

template <typename Scalar, int N>
using Vector = Eigen::Matrix<Scalar, N, 1>;
template <typename Scalar, int R, int C = R>
using Matrix = Eigen::Matrix<Scalar, R, C>;

}  // namespace robotune
