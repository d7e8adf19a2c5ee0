#include "robotune/tuning/gain_space.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "robotune/error.hpp"
#include "robotune/tuning/free_gain_list.hpp"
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

}  // namespace

std::vector<FreeGain> default_free_gains(ControllerType controller) {
  std::vector<FreeGain> out{default_bounds("kp"), default_bounds("kd")};
  if (controller == ControllerType::kRobust) {
    out.push_back(default_bounds("rho"));
    out.push_back(default_bounds("eps"));
  }
  return out;
}

namespace {

// The gains of `list` (kp, kd, kp_shared, kd_shared, kp1..kpN, kd1..kdN, rho, eps, p_scale for
// N joints), with the bounds of `known` where it names the same gain and the defaults otherwise.
std::vector<FreeGain> free_gains_of(const std::string& list, const std::vector<FreeGain>& known,
                                    ControllerType controller, int joints) {
  std::vector<std::string> names{"kp", "kd", "kp_shared", "kd_shared"};
  for (const char* k : {"kp", "kd"})
    for (int i = 1; i <= joints; ++i) names.push_back(k + std::to_string(i));
  for (const char* k : {"rho", "eps", "p_scale"}) names.emplace_back(k);
  std::vector<FreeGain> out;
  std::stringstream ss(list);
  std::string name;
  while (std::getline(ss, name, ',')) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string msg = "--free: unknown gain '" + name + "'";
      const std::string hint = closest_match(name, names);
      if (!hint.empty()) msg += " (did you mean '" + hint + "'?)";
      const std::string n = std::to_string(joints);
      msg += "; expected a comma-separated list of kp, kd, kp_shared, kd_shared, kp1..kp" + n + ", kd1..kd" + n +
             ", rho, eps, p_scale";
      throw Error(msg);
    }
    if ((name == "rho" || name == "eps" || name == "p_scale") && controller != ControllerType::kRobust)
      throw Error("--free: " + name + " is a gain of the robust controller, not of " + choice_name(controller));
    const auto it = std::find_if(known.begin(), known.end(),
                                 [&](const FreeGain& g) { return g.name == name; });
    out.push_back(it != known.end() ? *it : default_bounds(name));
  }
  if (out.empty()) throw Error("--free: no gain named");
  return out;
}

// An Error of the gain space ("tuning.free…") named as the option's.
[[noreturn]] void rethrow_as_option(const std::string& list, const Error& e) {
  std::string m = e.what();
  if (m.rfind("tuning.free", 0) == 0) m = "--free " + list + m.substr(11);
  throw Error(m);
}

}  // namespace

std::vector<FreeGain> parse_free_list(const std::string& list, const std::vector<FreeGain>& known,
                                      ControllerType controller) {
  std::vector<FreeGain> out = free_gains_of(list, known, controller, 4);
  try {  // overlaps (kp with kp1), named as the option's
    GainSpace(out, ControllerGains<double, 4>{});
  } catch (const Error& e) {
    rethrow_as_option(list, e);
  }
  return out;
}

std::vector<FreeGain> parse_free_list(const std::string& list, const std::vector<FreeGain>& known,
                                      ControllerType controller, int joints) {
  std::vector<FreeGain> out = free_gains_of(list, known, controller, joints);
  try {  // overlaps (kp with kp1), named as the option's
    expand_free_gains(out, joints);
  } catch (const Error& e) {
    rethrow_as_option(list, e);
  }
  return out;
}

std::vector<FreeParameter> expand_free_gains(const std::vector<FreeGain>& list, int joints) {
  const int n = joints;
  std::vector<FreeParameter> params;
  std::vector<int> used(static_cast<std::size_t>(gain_slot_count(n)), 0);
  auto add = [&](const std::string& name, std::vector<int> slots, const FreeGain& g) {
    for (int s : slots)
      if (used[static_cast<std::size_t>(s)]++)
        throw Error("tuning.free: gain '" + name + "' is listed twice (or with a shared form)");
    params.push_back({name, std::move(slots), g.lower, g.upper, g.log_scale});
  };
  auto joint_index = [&](const std::string& name) {  // kp3 -> 2; -1 when not kpI / kdI, I in 1..n
    if (name.size() < 3 || name[0] != 'k' || (name[1] != 'p' && name[1] != 'd')) return -1;
    const std::string digits = name.substr(2);
    if (digits.empty() || digits.size() > 3 || digits[0] == '0' ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      return -1;
    const int i = std::stoi(digits);
    return i >= 1 && i <= n ? i - 1 : -1;
  };
  for (const FreeGain& g : list) {
    if (!(g.lower < g.upper)) throw Error("tuning.free." + g.name + ": lower must be below upper");
    if (g.log_scale && g.lower <= 0.0)
      throw Error("tuning.free." + g.name + ": lower must be > 0 on a log scale");
    const std::string& name = g.name;
    std::vector<int> all(static_cast<std::size_t>(n));
    if (name == "kp" || name == "kd") {
      const int base = name == "kp" ? 0 : n;
      for (int i = 0; i < n; ++i) add(name + std::to_string(i + 1), {base + i}, g);
    } else if (name == "kp_shared" || name == "kd_shared") {
      for (int i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = (name == "kp_shared" ? 0 : n) + i;
      add(name, all, g);
    } else if (joint_index(name) >= 0) {
      add(name, {(name[1] == 'p' ? 0 : n) + joint_index(name)}, g);
    } else if (name == "rho") {
      add(name, {2 * n}, g);
    } else if (name == "eps") {
      add(name, {2 * n + 1}, g);
    } else if (name == "p_scale") {
      add(name, {2 * n + 2}, g);
    } else {
      throw Error("tuning.free: unknown gain '" + name + "'");
    }
  }
  return params;
}

Eigen::VectorXd gains_to_x(const std::vector<FreeParameter>& params, const double* slot) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(params.size()));
  for (std::size_t j = 0; j < params.size(); ++j) {
    const FreeParameter& p = params[j];
    double v = 0.0;  // shared parameters start at the mean of their slots
    for (int s : p.slots) v += slot[s];
    v = std::min(p.upper, std::max(p.lower, v / static_cast<double>(p.slots.size())));
    x(static_cast<Eigen::Index>(j)) = p.log_scale ? std::log10(v) : v;
  }
  return x;
}

Eigen::VectorXd free_gain_bounds(const std::vector<FreeParameter>& params, bool upper) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(params.size()));
  for (std::size_t j = 0; j < params.size(); ++j) {
    const double b = upper ? params[j].upper : params[j].lower;
    x(static_cast<Eigen::Index>(j)) = params[j].log_scale ? std::log10(b) : b;
  }
  return x;
}

GainSpace::GainSpace(const std::vector<FreeGain>& free, const ControllerGains<double, 4>& baseline)
    : params_(expand_free_gains(free.empty() ? default_free_gains(ControllerType::kRobust) : free, 4)),
      baseline_(baseline) {}

Eigen::VectorXd GainSpace::to_x(const ControllerGains<double, 4>& gains) const {
  const double slot[kGainSlots] = {gains.kp(0), gains.kp(1), gains.kp(2), gains.kp(3),
                                   gains.kd(0), gains.kd(1), gains.kd(2), gains.kd(3),
                                   gains.rho,   gains.eps,   gains.p_scale};
  return gains_to_x(params_, slot);
}

Eigen::VectorXd GainSpace::lower() const { return free_gain_bounds(params_, false); }

Eigen::VectorXd GainSpace::upper() const { return free_gain_bounds(params_, true); }

}  // namespace robotune
