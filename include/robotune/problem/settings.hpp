#pragma once
//! Library settings built from a problem's sections.

#include "robotune/clik/clik.hpp"
#include "robotune/problem/problem.hpp"

namespace robotune {

//! CLIK settings of the problem's clik section.
ClikSettings<4> clik_settings(const ClikSection& section);

}  // namespace robotune
