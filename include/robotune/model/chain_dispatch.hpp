#pragma once
//! Fixed-size storage chosen at load time: a chain read from a file has its joint count
//! only at run time, while the allocation-free algorithms need it at compile time.
//! `visit_chain` builds the SerialChain<double, N> with N = that count for 1 to
//! kMaxFixedJoints joints (no heap allocation in a time step) and SerialChain<double,
//! Eigen::Dynamic> above, and calls the visitor with it:
//!
//!   visit_chain(load_urdf("ur5.urdf"), [&](const auto& chain) { simulate(chain, ...); });
//!
//! Every branch instantiates the visitor for one N: call it from few translation units
//! (each costs the compile time of the visitor × 8).

#include <string>
#include <utility>

#include <Eigen/Core>

#include "robotune/error.hpp"
#include "robotune/model/chain_description.hpp"
#include "robotune/model/serial_chain.hpp"

namespace robotune {

//! The largest joint count with fixed-size storage.
inline constexpr int kMaxFixedJoints = 7;

//! Calls `visitor(const SerialChain<double, N>&)` for the chain of `description` and returns
//! what it returns (the same type for every N). An empty chain is an Error naming the source.
template <class Visitor>
decltype(auto) visit_chain(const ChainDescription& description, Visitor&& visitor) {
  switch (static_cast<int>(description.joints.size())) {
    case 0:
      throw Error(description.source.empty() ? std::string("the chain has no moving joint")
                                             : description.source + ": the chain has no moving joint");
    case 1: return std::forward<Visitor>(visitor)(SerialChain<double, 1>(description));
    case 2: return std::forward<Visitor>(visitor)(SerialChain<double, 2>(description));
    case 3: return std::forward<Visitor>(visitor)(SerialChain<double, 3>(description));
    case 4: return std::forward<Visitor>(visitor)(SerialChain<double, 4>(description));
    case 5: return std::forward<Visitor>(visitor)(SerialChain<double, 5>(description));
    case 6: return std::forward<Visitor>(visitor)(SerialChain<double, 6>(description));
    case 7: return std::forward<Visitor>(visitor)(SerialChain<double, 7>(description));
    default: return std::forward<Visitor>(visitor)(SerialChain<double, Eigen::Dynamic>(description));
  }
}

}  // namespace robotune
