#include "robotune/problem/settings.hpp"

namespace robotune {

ClikSettings<4> clik_settings(const ClikSection& c) {
  ClikSettings<4> s;
  s.order = c.order;
  s.method = c.method;
  s.gain = c.gain;
  s.kp = c.kp;
  s.kd = c.kd;
  s.step = c.step;
  s.singularity_threshold = c.singularity_threshold;
  s.damping = c.damping;
  return s;
}

}  // namespace robotune
