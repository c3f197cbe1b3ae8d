#pragma once
// Reads the equivalent-temperature model's parameters (all optional, the paper's by default).
#include "mdp/config.hpp"
#include "mdp/models/equivalent_temperature.hpp"

namespace mdp::cabin {

inline models::EquivalentTemperatureModel read_et_model(const ConfigNode& n) {
  models::EquivalentTemperatureModel m;
  m.clothing_clo = n.number("clothing_clo", 0.7, Range{0, 10});
  m.flow_to_air_speed = n.number("flow_to_air_speed", 0.1, Range{0, 100});
  m.threshold = n.number("still_air_threshold", 0.1, Range{0, 100});
  m.skin_temperature = n.number("skin_temperature", 36.5, Range{-50, 100});
  return m;
}

}  // namespace mdp::cabin
