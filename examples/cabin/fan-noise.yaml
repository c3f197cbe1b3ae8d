# The paper's cabin (examples/cabin/paper.yaml) with the reward of the out-of-tree plugin in
# examples/plugins/fan_noise: the single-zone cabin of "cabin-comfort-rl" (sections "Cabin Thermal Environmental Model",
# "State representation", "Action representation", "Reward function"); every constant is the
# paper's (table "Model constants"). See docs/cabin.md for the model and our readings of it.
name: cabin-fan-noise
description: The paper's cabin with the comfort/energy reward plus a fan-noise penalty from an out-of-tree plugin.
# Built with the tree (`make build` puts it beside build/mdp); against an installed libmdp instead:
#   cmake -S examples/plugins/fan_noise -B B -DCMAKE_PREFIX_PATH=<prefix>, then --set plugins=[B/libmdp_fan_noise.so]
plugins: [../../build/libmdp_fan_noise.so]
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

reward:
  type: fan-noise             # from the plugin library named above
  weight: 0.1                # penalty at the reference flow, per step
  reference_flow: 100        # l/s
  exponent: 2                # penalty = weight (v_i / reference_flow)^exponent
  flow: v_i
  base:
    type: comfort-energy
    comfort_band: [23, 25]      # degC of equivalent temperature
    discomfort_penalty: 1
    energy_weight: 30000        # w
    fan_power_per_lps: 2        # W per l/s: E = |Q_h| + 2 v_i
    hvac_power: [Q_h]
    air: T_c
    radiant: T_m
    flow: v_i
    equivalent_temperature:
      {clothing_clo: 0.7, flow_to_air_speed: 0.1, still_air_threshold: 0.1, skin_temperature: 36.5}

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

# The one figure tuning, the learner's search, rankings and statistics optimise (docs/configuration.md).
objective: {figure: mean_reward, direction: max}

# What `mdp compare` runs (docs/experiment.md): the paper cabin's experiment (every controller
# tuned, the learner with 3 seeds, the dynamic-programming reference, the learning-rate study).
experiment:
  references:
    - type: dynamic-programming
      hold: 10
      grid: {T_c: 51, T_m: 51}
      quick_grid: {T_c: 26, T_m: 26}
      constant: [T_amb]
  studies:
    - {name: alpha, key: solver.alpha, values: [0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1], episodes: 2000,
       quick_episodes: 400, label: learning rate α, title: Learning-rate sensitivity, log_x: true}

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
      band_from: reward.base.comfort_band
    - name: warmup
      title: "Warm-up: cabin {T_c} °C, interior {T_m} °C, ambient {T_amb} °C (comfort band shaded)"
      start: {T_c: 5, T_m: 5, T_amb: 5}
      signal: T_e
      label: equivalent temperature T_e (°C)
      time: minutes
      band_from: reward.base.comfort_band
  front:
    key: reward.base.energy_weight
    logspace: [3, 4.5, 16]     # w = 10^3, 10^3.1, ..., 10^4.5
    x: {figure: mean_hvac_power_kw, label: mean HVAC power (kW)}
    y: {figure: comfort_fraction, label: time in comfort (%), scale: 100}
    title: Energy–comfort trade-off on the test scenarios
    points: "RL, log_{10} w = 3 … 4.5"

# The paper's hand-coded controllers and learner (examples/cabin/paper.yaml), so that train,
# tune, sweep and compare run on this problem as on the paper's.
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
