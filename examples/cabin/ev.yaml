# The EV cabin of issue 26 (docs/cabin-ev.md): the paper's cabin plus a windscreen glass node cooled
# by the vehicle's speed, humidity with a dehumidifying coil, fresh-air leakage, a thermostatted
# windscreen heater and the heat pump's electric power, driven through a standard drive cycle.
# Every constant is the issue's; docs/cabin-ev.md gives their sources.
name: cabin-ev
description: EV cabin with windscreen fogging, humidity, drive cycles and heat-pump energy.
state:
  - {name: T_c, min: -30, max: 90, unit: degC}     # cabin air
  - {name: T_m, min: -30, max: 90, unit: degC}     # interior mass (mean radiant temperature)
  - {name: T_g, min: -30, max: 90, unit: degC}     # windscreen glass
  - {name: W_c, min: 0, max: 60, unit: g/kg}       # cabin humidity ratio (g of water per kg of dry air)
  - {name: T_amb, min: -20, max: 40, unit: degC}   # per-scenario constants from here on
  - {name: RH_amb, min: 0, max: 1}
  - {name: I_sol, min: 0, max: 1000, unit: W/m^2}
  - {name: n_occ, min: 1, max: 4}
actions:
  - {name: v_i, values: [1, 34, 67, 100], unit: l/s}   # vent flow
  - {name: T_i, linspace: [7, 60, 5], unit: degC}      # supply temperature: 7, 20.25, 33.5, 46.75, 60
  - {name: A_r, values: [0, 0.5, 1]}                   # recirculation; fresh fraction 1 - A_r
  - {name: u_def, values: [0, 1]}                      # windscreen heater
  - {name: dehum, values: [0, 1]}                      # A/C dehumidification (coil at 5 degC)
initial_action: {v_i: 1, T_i: 20.25, A_r: 1, u_def: 0, dehum: 0}
dt: 5            # s
horizon: 360     # 30 min
discount: 0.99

# The exogenous vehicle speed: a drive cycle drawn per scenario, started at an offset drawn uniformly
# over its period, linear between the 1 s samples and periodic (data/drive-cycles/README.md).
signals:
  v_car:
    files: [../../data/drive-cycles/wltc_3b.csv, ../../data/drive-cycles/udds.csv,
            ../../data/drive-cycles/hwfet.csv, ../../data/drive-cycles/us06.csv]
    time: cycSecs
    column: cycMps
    unit: m/s
    min: 0
    max: 40
    periodic: true
    offset: period

start:
  type: ev-soak
  T_amb: [-20, 40]
  RH_amb_cold: [0.5, 0.95]   # below cold_below
  RH_amb_warm: [0.2, 0.7]
  cold_below: 15
  I_sol: [0, 800]
  n_occ: [1, 4]
  soak_gain: 0.02            # T_c = T_m = T_amb + 0.02 I_sol; T_g = T_amb; W_c = W_amb
scenarios:
  test: {count: 200, seed: 1001}
  train: {count: 200, seed: 2002}

transition:
  type: cabin-ev
  integrator: exact           # exact (phi1 series to rounding, exponential moisture) | rk4 (cross-check)
  rk4_substeps: 20
  speed: v_car                # the signal (or a constant speed in m/s)
  density: 1.2                # kg/m^3
  specific_heat: 1005         # J/(kg K)
  pressure: 101325            # Pa
  air_volume: 2.5             # m^3; cabin air node V_c rho c_p k = 24,120 J/K
  capacity_factor: 8
  mass_capacity: 70650        # J/K (the paper's)
  glass_capacity: 10000       # J/K: 1.0 m^2 x 5 mm x 2500 kg/m^3 x 800 J/(kg K)
  cabin_ambient_conductance: 22.966507176   # W/K (the paper's)
  cabin_mass_conductance: 81                # W/K (the paper's)
  cabin_glass_conductance: 8                # W/K: 8 W/(m^2 K) x 1 m^2
  glass_area: 1.0                           # m^2
  glass_film_scale: 1.163                   # h = 1.163 (4 + 10 sqrt(v_car)) W/(m^2 K)
  glass_film_a: 4
  glass_film_b: 10
  leakage: 5                  # l/s of fresh air (heat and moisture)
  solar_cabin_area: 0.6       # m^2: 0.6 I_sol W onto the cabin air
  solar_glass_absorptance: 0.1   # 0.1 x 1.0 m^2 x I_sol onto the glass
  occupant_heat: 120          # W per occupant
  occupant_moisture: 50       # g/h per occupant
  heater_power: 2470          # W at u_def = 1
  heater_cutoff: 40           # degC: on only while T_g at the step's start is below it
  dehum_coil_temperature: 5   # degC
  latent_heat: 2.45e6         # J/kg
  carnot_effectiveness: 0.3   # eta (Modelica Buildings' Carnot_TCon)
  cop_max: 6
  cop_min_lift: 5             # K
  ptc_below: -10              # degC: COP_h = 1 below it
  fan_power_per_lps: 2        # W per l/s

reward:
  type: comfort-energy-fog
  comfort_band: [23, 25]      # degC of equivalent temperature
  discomfort_penalty: 1
  energy_weight: 10000        # r_energy = -E / 10,000
  fog_band: [2, 5]            # K: r_fog = -clip((5 - M) / 3, 0, 1)
  fog_penalty: 1
  vehicle_consumption: 0.15   # kWh/km: range lost = kWh / 0.15
  pressure: 101325
  equivalent_temperature: {clothing_clo: 0.7, flow_to_air_speed: 0.1, still_air_threshold: 0.1, skin_temperature: 36.5}

sensors:
  air: {type: state, variable: T_c}
  avg: {type: mean, variables: [T_c, T_m]}
  et: {type: equivalent-temperature, air: T_c, radiant: T_m, flow: v_i}
  fog_margin: {type: psychrometric, quantity: fog_margin}
  rh: {type: psychrometric, quantity: relative_humidity}
  dew_point: {type: psychrometric, quantity: dew_point}
  v_car: {type: signal, signal: v_car}

metrics:
  comfort_fraction: {type: mean, signal: comfort}
  fog_time: {type: mean, signal: fogged}              # fraction of steps with M < 0
  fog_risk_time: {type: mean, signal: fog_risk}       # fraction with M < 2 K
  min_fog_margin_K: {type: min, signal: fog_margin, unit: K}
  mean_hvac_power_kw: {type: mean, signal: P_hvac, scale: 0.001, unit: kW}
  energy_kwh: {type: integral, signal: E, scale: 2.777777777777778e-07, unit: kWh}
  range_lost_km: {type: integral, signal: range_rate, unit: km}
  time_to_comfort_s: {type: first_time, signal: comfort, unit: s}
  mean_speed_mps: {type: mean, signal: v_car, unit: m/s}
  fogged_once: {type: max, signal: fogged}            # 1 where the glass fogged at all (a total: scenarios)
  peak_hvac_power_kw: {type: max, signal: P_hvac, scale: 0.001, unit: kW}

# The benchmark `mdp compare examples/cabin/ev.yaml` runs (docs/experiment.md, docs/ev-benchmark.md): the
# twelve supervised laws and `off` as rows, the twelve tuned with NLopt on the training scenarios (their
# defog thresholds included), the three best re-tuned at the learner tuning's budget, `rl` and `rl@tuned`;
# both MPC rows as references in every run (one held action per plan, quick and full: 1.18 and 1.09 ms
# per decision, docs/mpc.md). No DP reference (nine moving variables cannot be gridded) and no studies.
experiment:
  controllers:
    # rows: every named controller that is not model-predictive (off and the twelve supervised laws)
    tune: all
    evaluations: 120
    quick_evaluations: 12
  learners:
    seeds: 3
    tuning: {rungs: 4, first_rung: 27, quick_rungs: 3, quick_first_rung: 9}   # rl@tuned (solver.tune)
  parity: {rows: 3, budget: steps}
  references:
    - {controller: mpc}          # clairvoyant: the scenario's future speed
    - {controller: mpc-causal}   # the speed now, held over the plan

# What `mdp compare` reports (docs/ev-benchmark.md): the fog KPIs beside comfort and energy, the
# learning curve on the three, a winter fogging start and a summer cool-down, and every row's figures
# per season of the ambient temperature.
report:
  note: |-
    Average reward is the mean per-step reward r_comfort + r_energy + r_fog (each a penalty, so at most 0). Fog
    time is the fraction of steps with the windscreen below the cabin air's dew point (fog margin M < 0), fog-risk
    time that with M < 2 K; energy is the electric energy of the heat pump, fan and windscreen heater.
  table:
    - {figure: mean_reward, label: average reward}
    - {figure: comfort_fraction, label: "% time in comfort", scale: 100}
    - {figure: fog_time, label: "% time fogged", scale: 100}
    - {figure: fog_risk_time, label: "% time at fog risk (M < 2 K)", scale: 100}
    - {figure: fogged_once, label: scenarios fogged, total: true}
    - {figure: min_fog_margin_K, label: min fog margin (K)}
    - {figure: energy_kwh, label: energy per episode (kWh)}
    - {figure: mean_hvac_power_kw, label: average HVAC power (kW)}
    - {figure: range_lost_km, label: range lost (km)}
    - {figure: time_to_comfort_s, label: time to comfort (s)}
  learning_curve:
    - {figure: mean_reward, label: mean reward per step}
    - {figure: comfort_fraction, label: time in comfort (fraction)}
    - {figure: fog_time, label: time fogged (fraction)}
    - {figure: energy_kwh, label: energy per episode (kWh)}
  trajectories:
    # Soaked starts (T_c = T_m = T_amb + 0.02 I_sol, T_g = T_amb, W_c = W_amb, as ev-soak draws them).
    - name: winter-fog
      title: "Winter start: ambient {T_amb} °C at RH {RH_amb}, {n_occ} occupants (fog risk band shaded)"
      start: {T_c: -10, T_m: -10, T_g: -10, W_c: 1.59, T_amb: -10, RH_amb: 0.9, I_sol: 0, n_occ: 4}
      signal: fog_margin
      label: fog margin T_g − T_dp (K)
      time: minutes
      band: [0, 2]
    - name: winter-cabin
      title: "Winter start: ambient {T_amb} °C at RH {RH_amb}, {n_occ} occupants (comfort band of T_e shaded)"
      start: {T_c: -10, T_m: -10, T_g: -10, W_c: 1.59, T_amb: -10, RH_amb: 0.9, I_sol: 0, n_occ: 4}
      signal: T_c
      label: cabin air T_c (°C)
      time: minutes
      band_from: reward.comfort_band
    - name: summer-cooldown
      title: "Summer cool-down: ambient {T_amb} °C, sun {I_sol} W/m², soaked cabin {T_c} °C (comfort band of T_e shaded)"
      start: {T_c: 51, T_m: 51, T_g: 35, W_c: 14.1, T_amb: 35, RH_amb: 0.4, I_sol: 800, n_occ: 1}
      signal: T_c
      label: cabin air T_c (°C)
      time: minutes
      band_from: reward.comfort_band
    - name: summer-fog
      title: "Summer cool-down: ambient {T_amb} °C, sun {I_sol} W/m² (fog risk band shaded)"
      start: {T_c: 51, T_m: 51, T_g: 35, W_c: 14.1, T_amb: 35, RH_amb: 0.4, I_sol: 800, n_occ: 1}
      signal: fog_margin
      label: fog margin T_g − T_dp (K)
      time: minutes
      band: [0, 2]
  # --front: learners trained along the energy weight (six full trainings: a run of its own).
  front:
    key: reward.energy_weight
    logspace: [3, 4.5, 6]
    x: {figure: energy_kwh, label: energy per episode (kWh)}
    y: {figure: comfort_fraction, label: time in comfort (%), scale: 100}
    title: Energy–comfort trade-off on the test scenarios
    points: "RL, log_{10} w = 3 … 4.5"
  groups:
    by: T_amb
    bins: {winter: [-20, 5], mild: [5, 25], summer: [25, 40]}

# The baselines (issue 27): the paper's four laws x three comfort sensors drive v_i, T_i and A_r, each
# under the defog supervisor every production climate controller has: while the fog margin is below
# the on-threshold (2 K) the windscreen heater is on, the air fresh and the coil dehumidifies, until
# the margin rises above the off-threshold (4 K). The thresholds are tunable parameters
# (defog.below, defog.off within [0, 10] K) beside the law's own. u_def and dehum stay off (the
# initial action) while the rule is off.
controllers:
  off: {type: constant, action: {v_i: 1, T_i: 20.25, A_r: 1, u_def: 0, dehum: 0}}
  bang-bang-air:
    type: supervisor
    family: bang-bang
    controller: {type: bang-bang, sensor: air}
    rules: &defog {defog: {sensor: fog_margin, below: 2, off: 4, set: {u_def: 1, A_r: 0, dehum: 1}, range: [0, 10]}}
  bang-bang-avg:
    type: supervisor
    family: bang-bang
    controller: {type: bang-bang, sensor: avg}
    rules: *defog
  bang-bang-et:
    type: supervisor
    family: bang-bang
    controller: {type: bang-bang, sensor: et}
    rules: *defog
  proportional-air:
    type: supervisor
    family: proportional
    controller: {type: proportional, sensor: air}
    rules: *defog
  proportional-avg:
    type: supervisor
    family: proportional
    controller: {type: proportional, sensor: avg}
    rules: *defog
  proportional-et:
    type: supervisor
    family: proportional
    controller: {type: proportional, sensor: et}
    rules: *defog
  commercial-air:
    type: supervisor
    family: commercial
    controller: {type: commercial, sensor: air}
    rules: *defog
  commercial-avg:
    type: supervisor
    family: commercial
    controller: {type: commercial, sensor: avg}
    rules: *defog
  commercial-et:
    type: supervisor
    family: commercial
    controller: {type: commercial, sensor: et}
    rules: *defog
  fuzzy-air:
    type: supervisor
    family: fuzzy
    controller: {type: fuzzy, sensor: air, rules: fuzzy.fll}
    rules: *defog
  fuzzy-avg:
    type: supervisor
    family: fuzzy
    controller: {type: fuzzy, sensor: avg, rules: fuzzy.fll}
    rules: *defog
  fuzzy-et:
    type: supervisor
    family: fuzzy
    controller: {type: fuzzy, sensor: et, rules: fuzzy.fll}
    rules: *defog
  # The references (model-predictive control on the problem's own model, docs/mpc.md): one held action
  # per plan (240 actions: two decisions would be 57,840 held blocks per step), a 60-step tail, pruned
  # with the rewards' bound 0 (every term is a penalty). `mpc` is given the scenario's future speed (a
  # clairvoyant reference, not a bound); `mpc-causal` holds the speed now over the plan.
  mpc: {type: mpc, horizon: 20, block: 20, terminal: {hold: 60}, step_reward_bound: 0, forecast: perfect}
  mpc-causal: {type: mpc, horizon: 20, block: 20, terminal: {hold: 60}, step_reward_bound: 0, forecast: hold}

# The learner: Sarsa(lambda) with 30 tilings over the nine inputs (the state's eight and the speed
# signal) and three sensors. A dense table over all of them would need ~10^11 weights, so the first
# group is a tiles3-style index table (`memory:`, docs/rl.md): 20,000 rows of its 60 action cells
# (v_i x T_i x A_r) handed out as the learner visits state cells, collisions counted in
# tile_memory.csv. The comfort and fog groups are small enough to be dense.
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
    gamma: [0.95, 0.999]
    epsilon: {range: [0.01, 0.25], scale: log}
    epsilon_until: [0.5, 0.95]
    initial_weight: [-2, 0]
    tiles.1.tilings: {choices: [5, 10, 20]}
    tiles.2.variables.fog_margin.intervals: {range: [8, 30], integer: true}
  features:
    et: {sensor: et}
    fog_margin: {sensor: fog_margin}
    v_car: {sensor: v_car}
  tiles:
    - name: all
      tilings: 10
      offsets: asymmetric
      memory: 1200000
      variables:
        T_c: {min: -10, max: 50, intervals: 12}
        T_m: {min: -10, max: 50, intervals: 4}
        T_g: {min: -20, max: 50, intervals: 4}
        W_c: {min: 0, max: 20, intervals: 3}
        T_amb: {min: -20, max: 40, intervals: 6}
        RH_amb: {min: 0, max: 1, intervals: 2}
        I_sol: {min: 0, max: 800, intervals: 2}
        n_occ: {min: 1, max: 4, intervals: 1}
        v_car: {min: 0, max: 40, intervals: 2}
        v_i: {min: 1, max: 100, intervals: 3}
        T_i: {min: 7, max: 60, intervals: 4}
        A_r: {min: 0, max: 1, intervals: 2}
    - name: comfort
      tilings: 10
      offsets: asymmetric
      variables:
        et: {min: 0, max: 50, intervals: 26}
        T_amb: {min: -20, max: 40, intervals: 6}
        v_i: {min: 1, max: 100, intervals: 3}
        T_i: {min: 7, max: 60, intervals: 4}
        A_r: {min: 0, max: 1, intervals: 2}
    - name: fog
      tilings: 10
      offsets: asymmetric
      variables:
        fog_margin: {min: -10, max: 20, intervals: 15}
        v_car: {min: 0, max: 40, intervals: 4}
        T_amb: {min: -20, max: 40, intervals: 4}
        A_r: {min: 0, max: 1, intervals: 2}
        u_def: {min: 0, max: 1, intervals: 1}
        dehum: {min: 0, max: 1, intervals: 1}
