#pragma once
//! Fixed-size Eigen aliases shared by every family.

#include <Eigen/Core>

namespace robotune {

template <typename Scalar, int N>
using Vector = Eigen::Matrix<Scalar, N, 1>;
template <typename Scalar, int R, int C = R>
using Matrix = Eigen::Matrix<Scalar, R, C>;

}  // namespace robotune
