#pragma once
//! --free lists for a chain of any joint count (the SCARA's parse_free_list in gain_space.hpp
//! is the same for 4 joints).

#include <string>
#include <vector>

#include "robotune/problem/problem.hpp"

namespace robotune {

//! Parses a --free list such as "kp_shared,kd6,rho" for `joints` joints (kp1..kpN, kd1..kdN),
//! with the bounds of `known` where it names the same gain and the defaults otherwise; an
//! Error naming the option for an unknown gain, an overlap (kp with kp1) or a robust-only
//! gain of another controller.
std::vector<FreeGain> parse_free_list(const std::string& list, const std::vector<FreeGain>& known,
                                      ControllerType controller, int joints);

}  // namespace robotune
