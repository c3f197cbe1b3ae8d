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
  final_position: {type: final, signal: position}
controllers:
  coast: {type: constant, action: {throttle: 0}}
  full-throttle: {type: constant, action: {throttle: 1}}
  # Push the way the car moves, switched by a phase term: throttle +1 when v + gain (x + pi/6) >= 0.
  # The gain (default 0.01) is what compare tunes; gain 0 is pure pumping.
  pump: {type: energy-pumping, gain: 0.01}
# Sutton & Barto's settings (Example 10.1 / Figure 10.2): 8 tilings of 8 x 8 over position and
# velocity, asymmetric offsets, alpha 0.5/8 per weight, epsilon 0, Q = 0, gamma 1, lambda 0.9.
# Here the tiles span the throttle as well (3 values in 2 intervals: one tile per value in
# every tiling), which makes the coder equivalent to one 8 x 8 x 8 coder per action.
solver:
  type: sarsa-lambda
  episodes: 500
  alpha: 0.5
  alpha_per_tiling: true
  lambda: 0.9
  epsilon: 0
  traces: replacing
  eval_every: 50
  tiles:
    - name: pos-vel-throttle
      tilings: 8
      offsets: asymmetric
      variables:
        position: {min: -1.2, max: 0.5, intervals: 8}
        velocity: {min: -0.07, max: 0.07, intervals: 8}
        throttle: {min: -1, max: 1, intervals: 2}

# Every step costs -1, so the mean reward per step is -1 for every controller: the objective that
# tuning optimises and rows are ranked by is the return (minus the steps to the goal).
objective: {figure: return, direction: max}

# What `mdp compare` reports.
report:
  table:
    - {figure: return, label: return}
    - {figure: steps, label: steps to the goal (or the cap)}
    - {figure: final_position, label: final position}
  learning_curve:
    - {figure: return, label: return per episode}
    - {figure: steps, label: steps per episode}
  trajectories:
    - name: from-the-valley
      title: "From the valley floor: position {position}, velocity {velocity}"
      start: {position: -0.5, velocity: 0}
      signal: position
      label: position
      time: steps
      steps: 400              # the learned and optimal policies reach the goal in about 100

# What `mdp compare` runs (docs/experiment.md): the three controllers, the pump's gain tuned, the
# learner with 3 seeds, the dynamic-programming reference on both state variables, and the
# learning-rate study at this solver's scale (alpha is per tiling here: S&B's 0.5 sits mid-range).
experiment:
  controllers: {tune: [pump], evaluations: 120, quick_evaluations: 12}
  learners: {seeds: 3}
  references:
    - {type: dynamic-programming, hold: 10, grid: {position: 51, velocity: 51}, quick_grid: {position: 26, velocity: 26}}
  studies:
    - name: alpha
      key: solver.alpha
      values: [0.1, 0.2, 0.3, 0.5, 0.7, 1.0]
      episodes: 200
      quick_episodes: 100
      label: learning rate α (per tiling)
      title: Learning-rate sensitivity
      log_x: true
