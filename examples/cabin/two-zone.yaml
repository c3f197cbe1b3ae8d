# A two-zone cabin: front and rear air zones, each with its own vent, one shared interior mass and
# the ambient; one recirculation flap shared by both vents (one intake). Declared entirely in YAML
# with the same plugins as paper.yaml. Constants are illustrative (a split of the paper's cabin).
name: cabin-two-zone
description: Front and rear air zones with separate vents, a shared interior mass and ambient.
state:
  - {name: T_f, min: 0, max: 50, unit: degC}    # front air
  - {name: T_r, min: 0, max: 50, unit: degC}    # rear air
  - {name: T_m, min: 0, max: 50, unit: degC}    # interior mass (mean radiant temperature of both zones)
  - {name: T_amb, min: 0, max: 40, unit: degC}  # ambient, constant over an episode
actions:
  - {name: v_f, values: [1, 50], unit: l/s}
  - {name: T_f_vent, values: [7, 33.5, 60], unit: degC}
  - {name: v_r, values: [1, 50], unit: l/s}
  - {name: T_r_vent, values: [7, 33.5, 60], unit: degC}
  - {name: A_r, values: [0, 1]}                  # shared flap: 2 x 3 x 2 x 3 x 2 = 72 actions
initial_action: {v_f: 1, T_f_vent: 33.5, v_r: 1, T_r_vent: 33.5, A_r: 1}
dt: 2
horizon: 500
discount: 0.99
out_of_bounds: {variables: [T_f, T_r, T_m], penalty: worst}
start:
  type: uniform
  ranges: {T_f: [0, 50], T_r: [0, 50], T_m: [0, 50], T_amb: [0, 40]}
  reject:
    - {abs_difference: [T_m, T_f], greater_than: 30}
    - {abs_difference: [T_m, T_r], greater_than: 30}
    - {abs_difference: [T_f, T_r], greater_than: 10}
scenarios:
  test: {count: 200, seed: 1101}
  train: {count: 200, seed: 2202}

transition:
  type: thermal-network
  integrator: exact
  air: {density: 1.2, specific_heat: 1005}
  nodes:
    - {name: front, air_volume: 1.5, capacity_factor: 8, state: T_f}
    - {name: rear, air_volume: 1.0, capacity_factor: 8, state: T_r}
    - {name: mass, capacity: 70650, state: T_m}
    - {name: ambient, boundary: true, from_state: T_amb}
  conductances:
    - {between: [front, ambient], conductance: 13.78}
    - {between: [rear, ambient], conductance: 9.19}
    - {between: [front, mass], conductance: 48.6}
    - {between: [rear, mass], conductance: 32.4}
    - {between: [front, rear], resistance: 0.025}     # air exchange between the zones, 40 W/K
  heat_sources:
    - {name: solar_front, node: front, power: 100}
    - {name: solar_rear, node: rear, power: 50}
    - {name: driver, node: front, power: 120}
  ports:
    - {name: front, node: front, return: front, fresh: ambient, flow: v_f, vent_temperature: T_f_vent,
       recirculation: A_r}
    - {name: rear, node: rear, return: rear, fresh: ambient, flow: v_r, vent_temperature: T_r_vent, recirculation: A_r}

reward:
  type: comfort-energy
  comfort_band: [23, 25]
  discomfort_penalty: 1
  energy_weight: 30000
  fan_power_per_lps: 2
  hvac_power: [Q_h_front, Q_h_rear]    # each vent has its own heat pump: E sums |Q_h| per port
  zones:
    - {name: front, air: T_f, radiant: T_m, flow: v_f}
    - {name: rear, air: T_r, radiant: T_m, flow: v_r}

sensors:
  air_front: {type: state, variable: T_f}
  air_rear: {type: state, variable: T_r}
  avg: {type: mean, variables: [T_f, T_r, T_m]}
  avg_front: {type: mean, variables: [T_f, T_m]}
  avg_rear: {type: mean, variables: [T_r, T_m]}
  et_front: {type: equivalent-temperature, air: T_f, radiant: T_m, flow: v_f}
  et_rear: {type: equivalent-temperature, air: T_r, radiant: T_m, flow: v_r}

metrics:
  comfort_fraction: {type: mean, signal: comfort}
  mean_hvac_power_kw: {type: mean, signal: hvac_power, scale: 0.001, unit: kW}
  time_to_comfort_s: {type: first_time, signal: comfort, unit: s}
  never_comfortable: {type: never, signal: comfort}
  peak_hvac_power_kw: {type: max, signal: hvac_power, scale: 0.001, unit: kW}
  hvac_energy_kwh: {type: integral, signal: hvac_power, scale: 2.777777777777778e-07, unit: kWh}
  discomfort_Kh: {type: integral, signal: discomfort_K, scale: 0.000277777777777777777, unit: K h}
  mean_energy_w: {type: mean, signal: energy, unit: W}
  final_T_e_front: {type: final, signal: T_e_front, unit: degC}
  final_T_e_rear: {type: final, signal: T_e_rear, unit: degC}

# Hand-coded baselines: each of the paper's four laws with each of its three sensors, one law per
# zone (the zone's own sensor, flow, vent and air temperature; docs/controllers.md "Zoned"), so each
# drives both v_f and v_r. Both zones' flap rules choose A_r; the shared flap takes the smaller
# choice (fresh air when either zone's mixing balance asks for it). The parameters are the union
# of the zones' (front.target, rear.target, ...): compare tunes them together. `family:` groups
# each law's three rows in compare's tables.
controllers:
  bang-bang-air:
    type: zoned
    family: bang-bang
    zones:
      front:
        type: bang-bang
        sensor: air_front
        actions: &front_actions {flow: v_f, vent: T_f_vent, recirculation: A_r}
        state: &front_state {cabin: T_f}
      rear:
        type: bang-bang
        sensor: air_rear
        actions: &rear_actions {flow: v_r, vent: T_r_vent, recirculation: A_r}
        state: &rear_state {cabin: T_r}
    shared: {A_r: min}
  bang-bang-avg:
    type: zoned
    family: bang-bang
    zones:
      front: {type: bang-bang, sensor: avg_front, actions: *front_actions, state: *front_state}
      rear: {type: bang-bang, sensor: avg_rear, actions: *rear_actions, state: *rear_state}
    shared: {A_r: min}
  bang-bang-et:
    type: zoned
    family: bang-bang
    zones:
      front: {type: bang-bang, sensor: et_front, actions: *front_actions, state: *front_state}
      rear: {type: bang-bang, sensor: et_rear, actions: *rear_actions, state: *rear_state}
    shared: {A_r: min}
  proportional-air:
    type: zoned
    family: proportional
    zones:
      front: {type: proportional, sensor: air_front, actions: *front_actions, state: *front_state}
      rear: {type: proportional, sensor: air_rear, actions: *rear_actions, state: *rear_state}
    shared: {A_r: min}
  proportional-avg:
    type: zoned
    family: proportional
    zones:
      front: {type: proportional, sensor: avg_front, actions: *front_actions, state: *front_state}
      rear: {type: proportional, sensor: avg_rear, actions: *rear_actions, state: *rear_state}
    shared: {A_r: min}
  proportional-et:
    type: zoned
    family: proportional
    zones:
      front: {type: proportional, sensor: et_front, actions: *front_actions, state: *front_state}
      rear: {type: proportional, sensor: et_rear, actions: *rear_actions, state: *rear_state}
    shared: {A_r: min}
  commercial-air:
    type: zoned
    family: commercial
    zones:
      front: {type: commercial, sensor: air_front, actions: *front_actions, state: *front_state}
      rear: {type: commercial, sensor: air_rear, actions: *rear_actions, state: *rear_state}
    shared: {A_r: min}
  commercial-avg:
    type: zoned
    family: commercial
    zones:
      front: {type: commercial, sensor: avg_front, actions: *front_actions, state: *front_state}
      rear: {type: commercial, sensor: avg_rear, actions: *rear_actions, state: *rear_state}
    shared: {A_r: min}
  commercial-et:
    type: zoned
    family: commercial
    zones:
      front: {type: commercial, sensor: et_front, actions: *front_actions, state: *front_state}
      rear: {type: commercial, sensor: et_rear, actions: *rear_actions, state: *rear_state}
    shared: {A_r: min}
  fuzzy-air:
    type: zoned
    family: fuzzy
    zones:
      front: {type: fuzzy, sensor: air_front, actions: *front_actions, state: *front_state, rules: fuzzy.fll}
      rear: {type: fuzzy, sensor: air_rear, actions: *rear_actions, state: *rear_state, rules: fuzzy.fll}
    shared: {A_r: min}
  fuzzy-avg:
    type: zoned
    family: fuzzy
    zones:
      front: {type: fuzzy, sensor: avg_front, actions: *front_actions, state: *front_state, rules: fuzzy.fll}
      rear: {type: fuzzy, sensor: avg_rear, actions: *rear_actions, state: *rear_state, rules: fuzzy.fll}
    shared: {A_r: min}
  fuzzy-et:
    type: zoned
    family: fuzzy
    zones:
      front: {type: fuzzy, sensor: et_front, actions: *front_actions, state: *front_state, rules: fuzzy.fll}
      rear: {type: fuzzy, sensor: et_rear, actions: *rear_actions, state: *rear_state, rules: fuzzy.fll}
    shared: {A_r: min}

# The learner: the paper's Sarsa(lambda) settings with tiles for two zones: one group per zone over
# its air, the mass, the ambient and the actions it feels (its flow and vent, the flap), and a
# coarse joint group over both zones' air and every action. 20,000 episodes (not tuned to this
# cabin; `mdp compare --quick` caps them at 3000). The search space of the learner's tuning
# (rows rl@tuned, docs/tuning.md) is below.
solver:
  type: sarsa-lambda
  episodes: 20000
  alpha: 0.01
  alpha_per_tiling: false
  gamma: 0.99
  lambda: 0.98
  epsilon: 0.16
  epsilon_until: 0.95
  epsilon_after: 0
  traces: replacing
  eval_every: 1000
  tune:
    alpha: {range: [0.002, 0.05], scale: log}
    lambda: [0.6, 0.99]
    epsilon: {range: [0.01, 0.25], scale: log}
    epsilon_until: [0.5, 0.95]
  tiles:
    - name: front
      tilings: 10
      offsets: asymmetric
      variables:
        T_f: {min: 0, max: 50, intervals: 26}
        T_m: {min: 10, max: 40, intervals: 7}
        T_amb: {min: 0, max: 40, intervals: 7}
        v_f: {min: 1, max: 50, intervals: 1}
        T_f_vent: {min: 7, max: 60, intervals: 2}
        A_r: {min: 0, max: 1, intervals: 1}
    - name: rear
      tilings: 10
      offsets: asymmetric
      variables:
        T_r: {min: 0, max: 50, intervals: 26}
        T_m: {min: 10, max: 40, intervals: 7}
        T_amb: {min: 0, max: 40, intervals: 7}
        v_r: {min: 1, max: 50, intervals: 1}
        T_r_vent: {min: 7, max: 60, intervals: 2}
        A_r: {min: 0, max: 1, intervals: 1}
    - name: joint
      tilings: 10
      offsets: asymmetric
      variables:
        T_f: {min: 0, max: 50, intervals: 13}
        T_r: {min: 0, max: 50, intervals: 13}
        v_f: {min: 1, max: 50, intervals: 1}
        T_f_vent: {min: 7, max: 60, intervals: 2}
        v_r: {min: 1, max: 50, intervals: 1}
        T_r_vent: {min: 7, max: 60, intervals: 2}
        A_r: {min: 0, max: 1, intervals: 1}

# What `mdp compare` reports: the paper's columns, the
# learning-curve panels and the front zone's equivalent temperature in a cool-down.
report:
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
      title: "Cool-down: front {T_f} °C, rear {T_r} °C, interior {T_m} °C, ambient {T_amb} °C (comfort band shaded)"
      start: {T_f: 45, T_r: 45, T_m: 45, T_amb: 20}
      signal: T_e_front
      label: front equivalent temperature (°C)
      time: minutes
      band_from: reward.comfort_band
