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

# controllers: (hand-coded controllers: added by the controllers engineer)
# solver: (the learning solver: added by the RL engineer)

# What `mdp compare` reports (it needs a `solver:` section too): the paper's columns, the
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
