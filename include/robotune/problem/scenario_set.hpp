#pragma once
//! Generated tuning scenario sets (issue 13 item 6): a grid, or seeded random samples, over
//! ranges of the plant's payload mass, its centre of mass, the mass scale of the links, and
//! the measurement-noise seed, so that nobody writes 256 scenarios by hand. A problem file
//! writes one as `tuning.scenario_set` (see the README); the loader expands it into
//! `TuningSection::scenarios`, the same list a hand-written `tuning.scenarios` gives.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "robotune/problem/problem.hpp"

namespace robotune {

//! A closed interval; lower == upper holds the quantity fixed.
struct ScenarioRange {
  double lower = 0.0;
  double upper = 0.0;
  bool fixed() const { return lower == upper; }
};

//! How the ranges are sampled.
enum class ScenarioSampling {
  kGrid,    //!< every combination of `points` evenly spaced values per ranged quantity (ends included)
  kRandom,  //!< `samples` independent uniform draws inside the ranges
};

//! What a generated scenario set varies.
struct ScenarioSetSpec {
  ScenarioSampling sampling = ScenarioSampling::kGrid;
  ScenarioRange payload{5.0, 5.0};     //!< plant payload [kg] (the loader's default: plant.payload)
  ScenarioRange mass_scale{1.0, 1.0};  //!< scale of the links' masses and inertias
  //! The payload's centre of mass per tool-frame axis [m]; unset: the plant's.
  std::optional<std::array<ScenarioRange, 3>> payload_com;
  int points = 3;       //!< grid: values per ranged quantity (>= 2)
  //! Noise seeds: grid: every combination once with each of the seeds 1..noise_seeds;
  //! random: sample i gets seed 1 + i mod noise_seeds (0: every sample its own, 1 + i).
  int noise_seeds = 0;
  int samples = 0;             //!< random: how many scenarios
  std::uint64_t seed = 1;      //!< random: the sampler's seed (std::mt19937_64; a problem file: 0 to 1e9)
};

//! The largest scenario set a problem may generate (each scenario is a whole simulation
//! per cost evaluation).
inline constexpr std::size_t kMaxScenarios = 4096;

//! How many scenarios `spec` generates (without generating them).
std::size_t scenario_count(const ScenarioSetSpec& spec);

//! The scenarios of `spec`, in a documented order: the grid varies noise seed fastest, then
//! the centre of mass z, y, x, then the mass scale, then the payload (slowest); random
//! draws, per sample, the payload, the mass scale, then the centre of mass x, y, z, each as
//! lower + (upper − lower)·u with u = (the next 64-bit output >> 11)·2⁻⁵³ of a
//! std::mt19937_64 seeded with `seed` (the same numbers on every platform), a fixed
//! quantity drawing nothing. Throws an Error when the count is above kMaxScenarios or a
//! setting is out of range (the loader names the key before that).
std::vector<Scenario> generate_scenarios(const ScenarioSetSpec& spec);

}  // namespace robotune
