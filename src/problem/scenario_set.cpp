#include "robotune/problem/scenario_set.hpp"

#include <random>
#include <string>

#include "robotune/error.hpp"

namespace robotune {
namespace {

// The k-th of `points` evenly spaced values of r, ends exact.
double grid_value(const ScenarioRange& r, int k, int points) {
  if (r.fixed()) return r.lower;
  if (k == points - 1) return r.upper;
  return r.lower + (r.upper - r.lower) * static_cast<double>(k) / static_cast<double>(points - 1);
}

int grid_points(const ScenarioRange& r, int points) { return r.fixed() ? 1 : points; }

// A uniform draw in [0, 1) from the top 53 bits, the same on every standard library
// (std::uniform_real_distribution is not specified bit for bit).
double unit_draw(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

double draw(const ScenarioRange& r, std::mt19937_64& g) {
  if (r.fixed()) return r.lower;
  return r.lower + (r.upper - r.lower) * unit_draw(g);
}

void check(const ScenarioSetSpec& s) {
  if (s.sampling == ScenarioSampling::kGrid && s.points < 2)
    throw Error("scenario set: points = " + std::to_string(s.points) + ": a grid needs at least 2 values per range");
  if (s.sampling == ScenarioSampling::kRandom && s.samples < 1)
    throw Error("scenario set: samples = " + std::to_string(s.samples) + ": random sampling needs at least 1 sample");
  if (s.noise_seeds < 0) throw Error("scenario set: noise_seeds must be >= 0");
  std::vector<ScenarioRange> ranges{s.payload, s.mass_scale};
  if (s.payload_com) ranges.insert(ranges.end(), s.payload_com->begin(), s.payload_com->end());
  for (const ScenarioRange& r : ranges)
    if (!(r.lower <= r.upper)) throw Error("scenario set: a range's lower end is above its upper end");
}

}  // namespace

std::size_t scenario_count(const ScenarioSetSpec& s) {
  if (s.sampling == ScenarioSampling::kRandom) return s.samples > 0 ? static_cast<std::size_t>(s.samples) : 0;
  // Multiplied in double: a grid of 6 ranges at many points must not overflow before the check.
  double n = grid_points(s.payload, s.points) * static_cast<double>(grid_points(s.mass_scale, s.points));
  if (s.payload_com)
    for (const ScenarioRange& r : *s.payload_com) n *= grid_points(r, s.points);
  n *= s.noise_seeds > 0 ? s.noise_seeds : 1;
  return n > 1e18 ? static_cast<std::size_t>(1e18) : static_cast<std::size_t>(n);
}

std::vector<Scenario> generate_scenarios(const ScenarioSetSpec& s) {
  check(s);
  const std::size_t count = scenario_count(s);
  if (count > kMaxScenarios)
    throw Error("scenario set: " + std::to_string(count) + " scenarios, above the limit of " +
                std::to_string(kMaxScenarios) + " (each is a whole simulation per cost evaluation)");
  std::vector<Scenario> out;
  out.reserve(count);
  if (s.sampling == ScenarioSampling::kRandom) {
    std::mt19937_64 g(s.seed);
    for (int i = 0; i < s.samples; ++i) {
      Scenario sc;
      sc.payload = draw(s.payload, g);
      sc.mass_scale = draw(s.mass_scale, g);
      if (s.payload_com) {
        Vec3 c;
        for (int a = 0; a < 3; ++a) c(a) = draw((*s.payload_com)[static_cast<std::size_t>(a)], g);
        sc.payload_com = c;
      }
      sc.noise_seed = static_cast<unsigned>(1 + (s.noise_seeds > 0 ? i % s.noise_seeds : i));
      out.push_back(sc);
    }
    return out;
  }
  const std::array<ScenarioRange, 3> com =
      s.payload_com ? *s.payload_com : std::array<ScenarioRange, 3>{};
  const int seeds = s.noise_seeds > 0 ? s.noise_seeds : 1;
  const int np = grid_points(s.payload, s.points), nm = grid_points(s.mass_scale, s.points);
  const int nx = s.payload_com ? grid_points(com[0], s.points) : 1;
  const int ny = s.payload_com ? grid_points(com[1], s.points) : 1;
  const int nz = s.payload_com ? grid_points(com[2], s.points) : 1;
  for (int ip = 0; ip < np; ++ip)
    for (int im = 0; im < nm; ++im)
      for (int ix = 0; ix < nx; ++ix)
        for (int iy = 0; iy < ny; ++iy)
          for (int iz = 0; iz < nz; ++iz)
            for (int k = 0; k < seeds; ++k) {
              Scenario sc;
              sc.payload = grid_value(s.payload, ip, s.points);
              sc.mass_scale = grid_value(s.mass_scale, im, s.points);
              if (s.payload_com)
                sc.payload_com = Vec3(grid_value(com[0], ix, s.points), grid_value(com[1], iy, s.points),
                                      grid_value(com[2], iz, s.points));
              sc.noise_seed = static_cast<unsigned>(1 + k);
              out.push_back(sc);
            }
  return out;
}

}  // namespace robotune
