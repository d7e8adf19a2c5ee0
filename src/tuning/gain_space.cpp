#include "robotune/tuning/gain_space.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "robotune/error.hpp"
#include "io/yaml_reader.hpp"

namespace robotune {
namespace {

// Default bounds of each kind of gain.
FreeGain default_bounds(const std::string& name) {
  const std::string kind = name.substr(0, 2);
  if (kind == "kp") return {name, 10.0, 5000.0, true};
  if (kind == "kd") return {name, 1.0, 500.0, true};
  if (name == "rho") return {name, 1.0, 1000.0, true};
  if (name == "eps") return {name, 1e-3, 1.0, true};
  if (name == "p_scale") return {name, 1e-2, 1e2, true};
  throw Error("unknown gain '" + name + "'");
}

const std::vector<std::string> kNames{"kp", "kd", "kp_shared", "kd_shared", "kp1", "kp2",
                                      "kp3", "kp4", "kd1", "kd2", "kd3", "kd4", "rho", "eps",
                                      "p_scale"};

}  // namespace

std::vector<FreeGain> default_free_gains(const std::string& controller) {
  std::vector<FreeGain> out{default_bounds("kp"), default_bounds("kd")};
  if (controller == "robust") {
    out.push_back(default_bounds("rho"));
    out.push_back(default_bounds("eps"));
  }
  return out;
}

std::vector<FreeGain> parse_free_list(const std::string& list, const std::vector<FreeGain>& known,
                                      const std::string& controller) {
  std::vector<FreeGain> out;
  std::stringstream ss(list);
  std::string name;
  while (std::getline(ss, name, ',')) {
    if (std::find(kNames.begin(), kNames.end(), name) == kNames.end()) {
      std::string msg = "--free: unknown gain '" + name + "'";
      const std::string hint = closest_match(name, kNames);
      if (!hint.empty()) msg += " (did you mean '" + hint + "'?)";
      msg += "; expected a comma-separated list of kp, kd, kp_shared, kd_shared, kp1..kp4, "
             "kd1..kd4, rho, eps, p_scale";
      throw Error(msg);
    }
    if ((name == "rho" || name == "eps" || name == "p_scale") && controller != "robust")
      throw Error("--free: " + name + " is a gain of the robust controller, not of " + controller);
    const auto it = std::find_if(known.begin(), known.end(),
                                 [&](const FreeGain& g) { return g.name == name; });
    out.push_back(it != known.end() ? *it : default_bounds(name));
  }
  if (out.empty()) throw Error("--free: no gain named");
  try {  // overlaps (kp with kp1), named as the option's
    GainSpace(out, ControllerGains<double, 4>{});
  } catch (const Error& e) {
    std::string m = e.what();
    if (m.rfind("tuning.free", 0) == 0) m = "--free " + list + m.substr(11);
    throw Error(m);
  }
  return out;
}

GainSpace::GainSpace(const std::vector<FreeGain>& free, const ControllerGains<double, 4>& baseline)
    : baseline_(baseline) {
  const std::vector<FreeGain> list = free.empty() ? default_free_gains("robust") : free;
  std::vector<int> used(kGainSlots, 0);
  auto add = [&](const std::string& name, std::vector<int> slots, const FreeGain& g) {
    for (int s : slots)
      if (used[s]++)
        throw Error("tuning.free: gain '" + name + "' is listed twice (or with a shared form)");
    params_.push_back({name, std::move(slots), g.lower, g.upper, g.log_scale});
  };
  for (const FreeGain& g : list) {
    if (!(g.lower < g.upper)) throw Error("tuning.free." + g.name + ": lower must be below upper");
    if (g.log_scale && g.lower <= 0.0)
      throw Error("tuning.free." + g.name + ": lower must be > 0 on a log scale");
    const std::string& n = g.name;
    if (n == "kp" || n == "kd") {
      const int base = n == "kp" ? 0 : 4;
      for (int i = 0; i < 4; ++i) add(n + std::to_string(i + 1), {base + i}, g);
    } else if (n == "kp_shared") {
      add(n, {0, 1, 2, 3}, g);
    } else if (n == "kd_shared") {
      add(n, {4, 5, 6, 7}, g);
    } else if (n.size() == 3 && (n[0] == 'k') && (n[1] == 'p' || n[1] == 'd') && n[2] >= '1' &&
               n[2] <= '4') {
      add(n, {(n[1] == 'p' ? 0 : 4) + (n[2] - '1')}, g);
    } else if (n == "rho") {
      add(n, {8}, g);
    } else if (n == "eps") {
      add(n, {9}, g);
    } else if (n == "p_scale") {
      add(n, {10}, g);
    } else {
      throw Error("tuning.free: unknown gain '" + n + "'");
    }
  }
}

Eigen::VectorXd GainSpace::to_x(const ControllerGains<double, 4>& gains) const {
  const double slot[kGainSlots] = {gains.kp(0), gains.kp(1), gains.kp(2), gains.kp(3),
                                   gains.kd(0), gains.kd(1), gains.kd(2), gains.kd(3),
                                   gains.rho,   gains.eps,   gains.p_scale};
  Eigen::VectorXd x(size());
  for (int j = 0; j < size(); ++j) {
    const FreeParameter& p = params_[j];
    double v = 0.0;  // shared parameters start at the mean of their slots
    for (int s : p.slots) v += slot[s];
    v = std::min(p.upper, std::max(p.lower, v / static_cast<double>(p.slots.size())));
    x(j) = p.log_scale ? std::log10(v) : v;
  }
  return x;
}

Eigen::VectorXd GainSpace::lower() const {
  Eigen::VectorXd x(size());
  for (int j = 0; j < size(); ++j)
    x(j) = params_[j].log_scale ? std::log10(params_[j].lower) : params_[j].lower;
  return x;
}

Eigen::VectorXd GainSpace::upper() const {
  Eigen::VectorXd x(size());
  for (int j = 0; j < size(); ++j)
    x(j) = params_[j].log_scale ? std::log10(params_[j].upper) : params_[j].upper;
  return x;
}

}  // namespace robotune
