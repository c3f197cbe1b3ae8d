# The single-zone cabin of "cabin-comfort-rl" (sections "Cabin Thermal Environmental Model",
# "State representation", "Action representation", "Reward function"); every constant is the
# paper's (table "Model constants"). See docs/cabin.md for the model and our readings of it.
name: cabin-paper
description: Lumped cabin (air, interior mass, ambient) with a heat pump, vent flow and recirculation flap.
state:
  - {name: T_c, min: 0, max: 50, unit: degC}    # cabin air
  - {name: T_m, min: 0, max: 50, unit: degC}    # interior mass (also the mean radiant temperature)
  - {name: T_amb, min: 0, max: 40, unit: degC}  # ambient: constant over an episode
actions:
  - {name: v_i, values: [1, 34, 67, 100], unit: l/s}   # vent air flow
  - {name: T_i, linspace: [7, 60, 5], unit: degC}      # vent temperature: 7, 20.25, 33.5, 46.75, 60
  - {name: A_r, values: [0, 0.5, 1]}                   # recirculation flap; fresh-air fraction 1 - A_r
# The flow blowing before the first action (what the `et` sensor sees at step 0): 1 l/s, full
# recirculation, the vent temperature closest to a neutral cabin.
initial_action: {v_i: 1, T_i: 20.25, A_r: 1}
dt: 2            # s per control step
horizon: 500     # steps per episode
discount: 0.99
out_of_bounds: {variables: [T_c, T_m], penalty: worst}   # illegal states absorb with the worst reward
start:
  type: uniform
  ranges: {T_m: [0, 50], T_amb: [0, 40], T_c: [0, 50]}
  reject: [{abs_difference: [T_m, T_c], greater_than: 30}]
scenarios:
  test: {count: 200, seed: 1001}
  train: {count: 200, seed: 2002}

transition:
  type: thermal-network
  integrator: exact          # exact (ZOH matrix exponential) | rk4 (cross-check)
  rk4_substeps: 10
  air: {density: 1.2, specific_heat: 1005}        # kg/m^3, J/(kg K)
  nodes:
    - {name: cabin, air_volume: 2.5, capacity_factor: 8, state: T_c}   # C_c k = V_c rho c_p k
    - {name: mass, capacity: 70650, state: T_m}                        # C_m = 450 x 0.02 x 7850 J/K
    - {name: ambient, boundary: true, from_state: T_amb}
  conductances:
    - {between: [cabin, ambient], conductance: 22.966507176}   # 1/R_c = 5.741626794 x 4.0 W/K
    - {between: [cabin, mass], conductance: 81}                # 1/R_m = 75 x 1.08 W/K
  heat_sources:
    - {name: solar, node: cabin, power: 150}      # Q_sol, W
    - {name: occupants, node: cabin, power: 120}  # Q_occ, W
  ports:
    - {name: vent, node: cabin, return: cabin, fresh: ambient, flow: v_i, vent_temperature: T_i, recirculation: A_r}

# Plants that differ from the model (`mdp compare --mismatch 0.1,0.2,0.3`, docs/mismatch.md): each
# test scenario runs on a cabin whose capacities, conductances and heat gains are the values above
# times a factor within ±level (uniform; the gains normal with level = 2 standard deviations),
# drawn from the scenario's seed. Controllers keep this nominal model.
plant_variation:
  nodes.0.capacity_factor: uniform      # cabin air and furnishings' capacity
  nodes.1.capacity: uniform             # interior mass
  conductances.0.conductance: uniform   # cabin-ambient (the shell)
  conductances.1.conductance: uniform   # cabin-mass
  heat_sources.0.power: normal          # solar gain
  heat_sources.1.power: normal          # occupants

reward:
  type: comfort-energy
  comfort_band: [23, 25]      # degC of equivalent temperature
  discomfort_penalty: 1
  energy_weight: 30000        # w
  fan_power_per_lps: 2        # W per l/s: E = |Q_h| + 2 v_i
  hvac_power: [Q_h]
  air: T_c
  radiant: T_m
  flow: v_i
  equivalent_temperature: {clothing_clo: 0.7, flow_to_air_speed: 0.1, still_air_threshold: 0.1, skin_temperature: 36.5}

sensors:
  air: {type: state, variable: T_c}
  avg: {type: mean, variables: [T_c, T_m]}
  et: {type: equivalent-temperature, air: T_c, radiant: T_m, flow: v_i}

metrics:
  comfort_fraction: {type: mean, signal: comfort}
  mean_hvac_power_kw: {type: mean, signal: hvac_power, scale: 0.001, unit: kW}
  time_to_comfort_s: {type: first_time, signal: comfort, unit: s}
  never_comfortable: {type: never, signal: comfort}
  peak_hvac_power_kw: {type: max, signal: hvac_power, scale: 0.001, unit: kW}
  hvac_energy_kwh: {type: integral, signal: hvac_power, scale: 2.777777777777778e-07, unit: kWh}
  discomfort_Kh: {type: integral, signal: discomfort_K, scale: 0.000277777777777777777, unit: K h}
  mean_energy_w: {type: mean, signal: energy, unit: W}

# controllers: (hand-coded controllers: added by the controllers engineer)
# solver: (the learning solver: added by the RL engineer)

# Hand-coded baselines (paper, "Evaluation"): each law with each sensor. Laws, defaults and the
# recirculation rule are in docs/controllers.md; tune with `mdp tune ... --controller NAME`.
controllers:
  bang-bang-air: {type: bang-bang, sensor: air}
  bang-bang-avg: {type: bang-bang, sensor: avg}
  bang-bang-et: {type: bang-bang, sensor: et}
  proportional-air: {type: proportional, sensor: air}
  proportional-avg: {type: proportional, sensor: avg}
  proportional-et: {type: proportional, sensor: et}
  commercial-air: {type: commercial, sensor: air}
  commercial-avg: {type: commercial, sensor: avg}
  commercial-et: {type: commercial, sensor: et}
  fuzzy-air: {type: fuzzy, sensor: air, rules: fuzzy.fll}
  fuzzy-avg: {type: fuzzy, sensor: avg, rules: fuzzy.fll}
  fuzzy-et: {type: fuzzy, sensor: et, rules: fuzzy.fll}
  # Model-predictive control on this (nominal) model, docs/mpc.md: not one of the paper's baselines, so
  # `mdp compare` makes it a row (and tunes its horizon and blocking) only with --mpc or --mismatch.
  # An exact search over two 15-step held actions, each plan's last action held 100 steps more as its
  # tail; branch and bound with the reward's bound (every step's reward is at most 0 here).
  mpc: {type: mpc, horizon: 30, block: 15, terminal: {hold: 100}, step_reward_bound: 0, reachable_bound: true}

# The paper's learner (sections "Tile coding" and "Meta parameters"): Sarsa(lambda), replacing
# traces, gamma 0.99, lambda 0.98, alpha 0.01 applied to every weight (alpha_per_tiling: false,
# see docs/rl.md for why this reading), epsilon 0.16 for the first 95 % of 200,000 episodes of
# 500 steps, then 0; weights start at 0. 30 tilings over the combined state and action: 10 over
# (T_c, T_m, T_amb, T_i, v_i, A_r) and 20 over (T_c, T_i, v_i, A_r), the paper's intervals.
solver:
  type: sarsa-lambda
  episodes: 200000
  alpha: 0.01
  alpha_per_tiling: false
  gamma: 0.99
  lambda: 0.98
  epsilon: 0.16
  epsilon_until: 0.95
  epsilon_after: 0
  traces: replacing
  eval_every: 4000
  # The search space of `mdp tune --solver sarsa-lambda` (docs/tuning.md); the paper's
  # values above stay the file's own setting, so the reproduction does not change.
  tune:
    alpha: {range: [0.002, 0.05], scale: log}
    lambda: [0.6, 0.99]
    gamma: [0.95, 0.999]
    epsilon: {range: [0.01, 0.25], scale: log}
    epsilon_until: [0.5, 0.95]
    initial_weight: [-2, 0]
    tiles.0.tilings: {choices: [5, 10, 20]}
    tiles.1.tilings: {choices: [10, 20, 40]}
    tiles.0.variables.T_c.intervals: {range: [13, 52], integer: true}
    # What the second group tiles: the paper's cabin air temperature, or the equivalent temperature
    # the comfort band is defined on (the et sensor's output, declared below as a feature);
    # docs/rl-study.md measures the difference.
    tiles.1.variables:
      choices:
        - "{T_c: {min: 0, max: 50, intervals: 26}, T_i: {min: 0, max: 60, intervals: 3}, v_i: {min: 1, max: 100, intervals: 3}, A_r: {min: 0, max: 1, intervals: 3}}"
        - "{et: {min: 0, max: 50, intervals: 26}, T_i: {min: 0, max: 60, intervals: 3}, v_i: {min: 1, max: 100, intervals: 3}, A_r: {min: 0, max: 1, intervals: 3}}"
  # The et sensor's output as a quantity a tiling may name (the paper's tiles do not: its training is
  # unchanged; the search space above may choose it).
  features:
    et: {sensor: et}
  tiles:
    - name: all
      tilings: 10
      offsets: asymmetric
      variables:
        T_c: {min: 0, max: 50, intervals: 26}
        T_m: {min: 10, max: 40, intervals: 7}
        T_amb: {min: 0, max: 40, intervals: 7}
        T_i: {min: 0, max: 60, intervals: 3}
        v_i: {min: 1, max: 100, intervals: 3}
        A_r: {min: 0, max: 1, intervals: 3}
    - name: cabin-and-vent
      tilings: 20
      offsets: asymmetric
      variables:
        T_c: {min: 0, max: 50, intervals: 26}
        T_i: {min: 0, max: 60, intervals: 3}
        v_i: {min: 1, max: 100, intervals: 3}
        A_r: {min: 0, max: 1, intervals: 3}

# The one figure tuning, the learner's search, rankings and statistics optimise (docs/configuration.md).
objective: {figure: mean_reward, direction: max}

# What `mdp compare` runs for this problem (docs/experiment.md); flags override (--seeds, --no-tune, ...) and
# --quick runs the quick_ budgets.
experiment:
  controllers:
    # rows: every named controller that is not model-predictive (mpc joins with --mpc)
    tune: all                   # NAME@tuned for every row with parameters
    evaluations: 120            # NLopt evaluations per tuning
    quick_evaluations: 12
    grids:                      # mpc@tuned: a grid over (horizon, block), one or two decisions per look-ahead
      mpc:
        points: [{horizon: 20, block: 10}, {horizon: 30, block: 15}, {horizon: 40, block: 20},
                 {horizon: 60, block: 30}, {horizon: 30, block: 30}]
        quick_points: [{horizon: 20, block: 20}, {horizon: 30, block: 30}, {horizon: 40, block: 40}]
        train_scenarios: 20
  learners:
    seeds: 3
    tuning: {rungs: 4, first_rung: 27, quick_rungs: 3, quick_first_rung: 9}   # rl@tuned (solver.tune)
  parity: {rows: 3, budget: steps}
  references:
    - type: dynamic-programming  # the `optimal` row
      hold: 10
      grid: {T_c: 51, T_m: 51}
      quick_grid: {T_c: 26, T_m: 26}
      constant: [T_amb]          # held constant over an episode
      limit: {point_actions: 2.0e6, quick_point_actions: 2.0e5}
  studies:
    - name: alpha
      key: solver.alpha
      values: [0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1]
      episodes: 2000
      quick_episodes: 400
      label: learning rate α
      title: Learning-rate sensitivity
      log_x: true

# What `mdp compare` reports for this problem (docs: REPRODUCTION.md, "What compare writes"): the
# paper's table columns, the learning-curve panels, the cool-down and warm-up trajectories of the
# equivalent temperature with the comfort band shaded, and the energy-comfort front (--front).
report:
  note: |-
    Average reward is the mean per-step reward; the paper's column is on another scale (below −1), so compare
    with the paper through comfort, power and the ordering of the controllers.
  table:
    - {figure: mean_reward, label: average reward}
    - {figure: comfort_fraction, label: "% time in comfort", scale: 100}
    - {figure: mean_hvac_power_kw, label: average HVAC power (kW)}
    - {figure: peak_hvac_power_kw, label: peak HVAC power (kW)}
    - {figure: hvac_energy_kwh, label: HVAC energy per episode (kWh)}
    - {figure: time_to_comfort_s, label: time to comfort (s)}
    - {figure: never_comfortable, label: scenarios never in comfort, total: true}
  learning_curve:
    - {figure: mean_reward, label: mean reward per step}
    - {figure: comfort_fraction, label: time in comfort (fraction)}
    - {figure: mean_hvac_power_kw, label: mean HVAC power (kW)}
  trajectories:
    - name: cooldown
      title: "Cool-down: cabin {T_c} °C, interior {T_m} °C, ambient {T_amb} °C (comfort band shaded)"
      start: {T_c: 45, T_m: 45, T_amb: 20}
      signal: T_e
      label: equivalent temperature T_e (°C)
      time: minutes
      band_from: reward.comfort_band
    - name: warmup
      title: "Warm-up: cabin {T_c} °C, interior {T_m} °C, ambient {T_amb} °C (comfort band shaded)"
      start: {T_c: 5, T_m: 5, T_amb: 5}
      signal: T_e
      label: equivalent temperature T_e (°C)
      time: minutes
      band_from: reward.comfort_band
  front:
    key: reward.energy_weight
    logspace: [3, 4.5, 16]     # w = 10^3, 10^3.1, ..., 10^4.5
    x: {figure: mean_hvac_power_kw, label: mean HVAC power (kW)}
    y: {figure: comfort_fraction, label: time in comfort (%), scale: 100}
    title: Energy–comfort trade-off on the test scenarios
    points: "RL, log_{10} w = 3 … 4.5"
