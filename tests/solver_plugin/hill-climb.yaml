# Mountain Car (examples/mountaincar/mountaincar.yaml) learned by a solver from outside the tree:
# examples/plugins/hill_climb, stochastic hill climbing over the energy-pumping law's gain. The
# plugin writes no files; `mdp train` and `mdp compare` write its learning curve and timings from
# what it returns (learning_curve.csv, timing.csv, plots/learning_curve). Built with the tree
# (build/libmdp_hill_climb.so); against an installed libmdp:
#   cmake -S examples/plugins/hill_climb -B B -DCMAKE_PREFIX_PATH=<prefix>, then --set plugins=[B/libmdp_hill_climb.so]
#   build/mdp compare tests/solver_plugin/hill-climb.yaml --out DIR --quick --no-optimal --no-alpha
plugins: [../../build/libmdp_hill_climb.so]
name: mountain-car-hill-climb
description: Mountain Car, its pumping law's gain learned by an out-of-tree hill-climbing solver.
state:
  - {name: position, min: -1.2, max: 0.5}
  - {name: velocity, min: -0.07, max: 0.07}
actions:
  - {name: throttle, values: [-1, 0, 1]}
initial_action: {throttle: 0}
dt: 1
horizon: 5000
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
controllers:
  coast: {type: constant, action: {throttle: 0}}
  pump: {type: energy-pumping, gain: 0.05}   # the range's edge: the climber starts from it
solver:
  type: hill-climb
  controller: pump
  iterations: 120       # x 10 training scenarios = 1,200 episodes
  scenarios: 10
  step: 0.2
  eval_every: 200       # training episodes between learning-curve rows
objective: {figure: return, direction: max}
report:
  table:
    - {figure: return, label: return}
    - {figure: steps, label: steps to the goal (or the cap)}
  learning_curve:
    - {figure: return, label: return (test scenarios)}
