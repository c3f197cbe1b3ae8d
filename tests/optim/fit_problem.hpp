#pragma once
// A small cabin for the calibration tests: the paper's two-node network, 200 s runs.
#include <string>

namespace mdp::test {

/// The paper's cabin network; `fit` is the text of its fit: section (indented by two spaces).
inline std::string fit_problem(const std::string& fit) {
  return R"(name: fit-test
state:
  - {name: T_c, min: 0, max: 50}
  - {name: T_m, min: 0, max: 50}
  - {name: T_amb, min: 0, max: 40}
actions:
  - {name: v_i, values: [1, 34, 67, 100]}
  - {name: T_i, linspace: [7, 60, 5]}
  - {name: A_r, values: [0, 0.5, 1]}
initial_action: {v_i: 1, T_i: 20.25, A_r: 1}
dt: 2
horizon: 10
start: {type: uniform, ranges: {T_m: [0, 50], T_amb: [0, 40], T_c: [0, 50]}}
scenarios: {test: {count: 1}, train: {count: 1}}
transition:
  type: thermal-network
  nodes:
    - {name: cabin, air_volume: 2.5, capacity_factor: 8, state: T_c}
    - {name: mass, capacity: 70650, state: T_m}
    - {name: ambient, boundary: true, from_state: T_amb}
  conductances:
    - {between: [cabin, ambient], conductance: 22.966507176}
    - {between: [cabin, mass], conductance: 81}
  heat_sources:
    - {name: solar, node: cabin, power: 150}
    - {name: occupants, node: cabin, power: 120}
  ports:
    - {name: vent, node: cabin, return: cabin, fresh: ambient, flow: v_i, vent_temperature: T_i, recirculation: A_r}
reward:
  type: comfort-energy
  comfort_band: [23, 25]
  energy_weight: 30000
  hvac_power: [Q_h]
  air: T_c
  radiant: T_m
  flow: v_i
sensors:
  avg: {type: mean, variables: [T_c, T_m]}
fit:
)" + fit;
}

}  // namespace mdp::test
