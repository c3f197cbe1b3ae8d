# Malformed on purpose: a metric reduction that does not exist.
# Derived from examples/mountaincar/mountaincar.yaml by tests/config/make_cases.py; `mdp validate` must reject it with:
# expect: 28:26: metrics.final_position.type: 'average' is not one of: mean, sum, integral, first_time, never, final, max, min
# Mountain Car (Sutton & Barto, 2nd ed., Example 10.1): drive an underpowered car up a hill.
name: mountain-car
description: Sutton & Barto Example 10.1, for validating solvers.
state:
  - {name: position, min: -1.2, max: 0.5}
  - {name: velocity, min: -0.07, max: 0.07}
actions:
  - {name: throttle, values: [-1, 0, 1]}
initial_action: {throttle: 0}
dt: 1
horizon: 5000          # step cap per episode (S&B run episodes to the goal)
discount: 1.0
start:
  type: uniform
  ranges: {position: [-0.6, -0.4]}
  fixed: {velocity: 0}
scenarios:
  test: {count: 50, seed: 11}
  train: {count: 50, seed: 22}
transition: {type: mountain-car}
reward: {type: step-cost, per_step: -1}
sensors:
  position: {type: state, variable: position}
metrics:
  final_position: {type: average, signal: position}
controllers:
  coast: {type: constant, action: {throttle: 0}}
  full-throttle: {type: constant, action: {throttle: 1}}
