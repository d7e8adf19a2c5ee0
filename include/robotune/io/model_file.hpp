#pragma once
//! Model files: a controller model given by its base parameters π (see model/scara.hpp),
//! as identification writes it, so that a controller can run on an identified model
//! without any physical parameters.
//!
//!   robot: scara
//!   kinematics: {d0: 1.0, a1: 0.5, a2: 0.5}
//!   g0: 9.81
//!   base_parameters: {b11_const: …, h0: …, …, F44: …}
//!   standard_deviations: {…}          # optional, same keys

#include <map>
#include <string>

#include "robotune/model/scara.hpp"

namespace robotune {

//! Parses model-file text; `path` names it in errors.
ScaraModel<double> parse_model(const std::string& text, const std::string& path,
                               const JointLimits<4>& limits);

//! Loads a model file; errors name the file, line and key.
ScaraModel<double> load_model_file(const std::string& path, const JointLimits<4>& limits);

//! Writes a model file atomically; `std_dev` may be empty.
void write_model_file(const std::string& path, const ScaraModel<double>& model,
                      const Vector<double, 13>* std_dev, const std::string& comment);

}  // namespace robotune
