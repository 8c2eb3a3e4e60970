#pragma once
// A sampled controller's discrete state (integral, filter, delay line, mode, the sensors' noise
// generators): declared by the controller, created and held by the run (Drake's Context holding
// a LeafSystem's discrete state; CMSIS-DSP's caller-owned instance).

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace hydroservo {

/// One discrete state, as StateInfo declares a continuous one.
struct DiscreteStateInfo {
  std::string name;  ///< a signals.csv column name, its unit as the suffix
  std::string unit;
};

/// Everything a sampled controller carries from one sample to the next. A copy is a checkpoint:
/// assigning it back resumes the run bit for bit; the controller's InitialState() resets it.
struct DiscreteState {
  std::vector<double> values;          ///< one per declared state, in declaration order
  std::vector<std::mt19937_64> noise;  ///< the sensors' noise generators, seeded

  /// Bit for bit, so that a state holding NaN (no reading yet) equals its copy.
  friend bool operator==(const DiscreteState& a, const DiscreteState& b) {
    return a.noise == b.noise &&
           std::equal(a.values.begin(), a.values.end(), b.values.begin(), b.values.end(),
                      [](double x, double y) {
                        return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
                      });
  }
};

/// The states a sampled controller declares, part by part: each part (integral, filter, delay
/// line) declares its slots at construction and keeps their indices.
class DiscreteStateLayout {
 public:
  /// Declares a state starting at `initial`; returns its index in DiscreteState::values.
  std::size_t Declare(std::string name, std::string unit, double initial) {
    states_.push_back({std::move(name), std::move(unit)});
    initial_.values.push_back(initial);
    return initial_.values.size() - 1;
  }
  /// Declares a noise generator in its seeded state; returns its index in DiscreteState::noise.
  std::size_t DeclareNoise(const std::mt19937_64& seeded) {
    initial_.noise.push_back(seeded);
    return initial_.noise.size() - 1;
  }

  const std::vector<DiscreteStateInfo>& states() const { return states_; }
  const DiscreteState& initial() const { return initial_; }

 private:
  std::vector<DiscreteStateInfo> states_;
  DiscreteState initial_;
};

}  // namespace hydroservo
