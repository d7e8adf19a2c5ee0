#pragma once
// Eigen values in and out of the CLI's JSON (matrices as arrays of rows) and as the
// comma-separated lists of its options, for tests that compare the CLI with an oracle.

#include <sstream>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace robotune {
namespace testing_json {

inline Eigen::MatrixXd json_matrix(const nlohmann::json& j) {
  Eigen::MatrixXd m(static_cast<int>(j.size()), static_cast<int>(j[0].size()));
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) m(r, c) = j[r][c].get<double>();
  return m;
}

inline Eigen::VectorXd json_vector(const nlohmann::json& j) {
  Eigen::VectorXd v(static_cast<int>(j.size()));
  for (int i = 0; i < v.size(); ++i) v(i) = j[i].get<double>();
  return v;
}

//! "v1,v2,…" with 17 significant digits (a double survives the round trip).
template <class Derived>
std::string csv(const Eigen::MatrixBase<Derived>& v) {
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < v.size(); ++i) s << (i ? "," : "") << v(i);
  return s.str();
}

}  // namespace testing_json
}  // namespace robotune
