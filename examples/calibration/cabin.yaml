# The calibration example (docs/calibration.md): the paper's cabin model (examples/cabin/paper.yaml)
# with a `fit:` section, calibrated to the logs beside it (every CSV in this folder: a warm-up from a
# cold soak and a cool-down from a hot soak, one hour each at 1 s, cabin air measured with 0.2 K
# noise), which generate.py simulated from a "true" cabin whose constants differ from these by
# 20-30 % (truth.json).
#
#   build/mdp fit examples/calibration/cabin.yaml --logs examples/calibration/warmup.csv,examples/calibration/cooldown.csv \
#       --out fitted/cabin.yaml
name: cabin-calibration
description: The paper's lumped cabin, to be calibrated to logged warm-up and cool-down runs.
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
  test: {count: 50, seed: 1001}
  train: {count: 50, seed: 2002}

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


# What `mdp fit` estimates (docs/calibration.md): five constants of the model, each searched within
# its range on a log scale, from the cabin air measured with 0.2 K noise; the interior mass is not
# measured, so each log's starting mass temperature is estimated too. The occupants' gain stays
# fixed: it adds to the solar gain in the one node both heat, so only their sum can be fitted.
fit:
  parameters:
    transition.nodes.0.capacity_factor: {range: [2, 40], scale: log}
    transition.nodes.1.capacity: {range: [10000, 400000], scale: log}
    transition.conductances.0.conductance: {range: [5, 150], scale: log}
    transition.conductances.1.conductance: {range: [10, 500], scale: log}
    transition.heat_sources.0.power: [0, 600]
  outputs:
    T_c: {sigma: 0.2}
  initial:
    T_m: [0, 50]

# Plants that differ from the model (`mdp compare --mismatch`, docs/mismatch.md).
plant_variation:
  nodes.0.capacity_factor: uniform
  nodes.1.capacity: uniform
  conductances.0.conductance: uniform
  conductances.1.conductance: uniform
  heat_sources.0.power: normal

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


# The paper's learner (examples/cabin/paper.yaml), so that `mdp compare` on the fitted file
# benchmarks it beside the controllers (docs/calibration.md, "Into the benchmark").
solver:
  type: sarsa-lambda
  episodes: 200000
  alpha: 0.01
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

controllers:
  bang-bang-avg: {type: bang-bang, sensor: avg}
  proportional-avg: {type: proportional, sensor: avg}
  commercial-air: {type: commercial, sensor: air}
  fuzzy-et: {type: fuzzy, sensor: et, rules: ../cabin/fuzzy.fll}
