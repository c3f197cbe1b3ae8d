# An office room heated and cooled by a fan-coil unit, from the morning start-up: the problem of
# docs/new-problem.md, written from the core's and the existing modules' plugins alone (no C++).
# One room of 20 m² floor (4 m × 5 m, 2.7 m high: 54 m³ of air) with one external wall and window;
# its building mass is the medium class of ISO 13790:2008 (the simple hourly method's 5R1C network,
# reduced here to two nodes). Every constant says where it comes from.
name: room-fan-coil
description: Office room with a fan-coil unit (fan speed, coil outlet temperature, outdoor-air damper) from start-up.
state:
  - {name: T_a, min: 0, max: 40, unit: degC}     # room air
  - {name: T_s, min: 0, max: 40, unit: degC}     # building mass (walls, slab, furniture); also the mean radiant temperature
  - {name: T_out, min: -10, max: 35, unit: degC} # outdoor air: constant over an episode (a 4-hour morning)
actions:
  # Fan: off and the unit's three speeds. 150 l/s at high is a small ceiling unit for 20 m²
  # (about 7.5 l/s per m² of floor).
  - {name: fan, values: [0, 50, 100, 150], unit: l/s}
  # Coil outlet (supply) air temperature: 12 degC with chilled water at 6/12 degC, 36 degC with low-
  # temperature hot water, 24 degC about neutral air; five settings of the valves. (The unit is off
  # when its fan is: no flow, no coil power.)
  - {name: T_sup, linspace: [12, 36, 5], unit: degC}  # 12, 18, 24, 30, 36
  # Outdoor-air damper, as recirculation: 1 recirculates the room air only, 0.8 takes 20 % outdoor air.
  - {name: damper, values: [0.8, 1]}
# Before the first decision the unit is off.
initial_action: {fan: 0, T_sup: 24, damper: 1}
dt: 60           # s per decision
horizon: 240     # steps: 4 hours, 06:00 to 10:00
discount: 0.99
# Leaving the state box (0-40 degC) absorbs with the worst reward: a unit that overheats the room
# cannot earn anything after it.
out_of_bounds: {variables: [T_a, T_s], penalty: worst}

# The start of a working day: the room has been left alone overnight, so air and mass are within
# 3 K of each other, and the mass within 20 K of outdoors.
start:
  type: uniform
  ranges: {T_a: [8, 32], T_s: [8, 32], T_out: [-10, 35]}
  reject:
    - {abs_difference: [T_a, T_s], greater_than: 3}
    - {abs_difference: [T_s, T_out], greater_than: 20}
scenarios:
  test: {count: 100, seed: 4001}
  train: {count: 100, seed: 4002}

# The room as a thermal RC network (the cabin module's `thermal-network`, docs/cabin.md): node
# temperatures are the state, a port is the fan coil (room air drawn through the coil, mixed with
# outdoor air by the damper, blown back at T_sup), and its coil power Q_h is reported per step.
transition:
  type: thermal-network
  air: {density: 1.2, specific_heat: 1005}   # kg/m^3, J/(kg K): air near 20 degC
  nodes:
    # 54 m³ of air; furnishings and the air in contact with them multiply its capacity (the same
    # device as the cabin's capacity_factor; 5 here, an assumption).
    - {name: room, air_volume: 54, capacity_factor: 5, state: T_a}
    # ISO 13790:2008 Table 12, medium class: C_m = 165,000 J/(m² K) of floor area × 20 m².
    - {name: mass, capacity: 3.3e6, state: T_s}
    - {name: outdoor, boundary: true, from_state: T_out}
  conductances:
    # Air to mass: ISO 13790 12.2.2, H_tr,ms = h_ms A_m, h_ms = 9.1 W/(m² K), A_m = 2.5 A_f = 50 m².
    - {between: [room, mass], conductance: 455}
    # Air to outdoors: a 3 m² window at U = 1.4 W/(m² K) (double glazing), 4.2 W/K, plus 0.5 air
    # changes per hour of infiltration, 54 × 0.5 / 3600 m³/s × 1206 J/(m³ K) = 9.05 W/K.
    - {between: [room, outdoor], conductance: 13.25}
    # Mass to outdoors: 10 m² of opaque wall at U = 0.3 W/(m² K).
    - {between: [mass, outdoor], conductance: 3}
  heat_sources:
    # Two occupants at 75 W sensible each (seated office work, CIBSE Guide A Table 6.3) and
    # 10 W/m² of equipment (a typical office allowance); with the sun through the window these
    # are what a summer morning must remove.
    - {name: occupants, node: room, power: 150}
    - {name: equipment, node: room, power: 200}
    - {name: solar, node: room, power: 150}
  ports:
    - {name: fan-coil, node: room, return: room, fresh: outdoor, flow: fan, vent_temperature: T_sup, recirculation: damper}

# The cabin's comfort/energy reward (docs/cabin.md) fits a room as it stands: comfort is the
# equivalent temperature of the air and the mean radiant (mass) temperature inside a band, the energy
# the coil's |Q_h| plus the fan's electrical power.
reward:
  type: comfort-energy
  # Between EN 16798-1's category II operative-temperature ranges for offices in winter (20-24 degC)
  # and summer (23-26 degC).
  comfort_band: [21, 25]
  discomfort_penalty: 1
  # E/w: 3 kW of coil power costs 0.15 per step, a minute out of the band 1.
  energy_weight: 20000
  # Specific fan power of a fan-coil unit, W per l/s (0.5: an assumption at the usual limit for
  # such units).
  fan_power_per_lps: 0.5
  hvac_power: [Q_h]
  air: T_a
  radiant: T_s
  flow: fan
  # Office clothing between winter (1.0 clo) and summer (0.5 clo), EN ISO 7730 Annex C; the
  # unit's 150 l/s gives 0.15 m/s at the occupant (0.001 m/s per l/s): a draught above 0.1 m/s.
  equivalent_temperature: {clothing_clo: 0.75, flow_to_air_speed: 0.001, still_air_threshold: 0.1, skin_temperature: 36.5}

# What controllers read: the room air (a wall thermostat), the mean of air and mass, and the
# equivalent temperature the comfort band is defined on.
sensors:
  air: {type: state, variable: T_a}
  avg: {type: mean, variables: [T_a, T_s]}
  et: {type: equivalent-temperature, air: T_a, radiant: T_s, flow: fan}

# Per-episode figures of every evaluation (names of the reward's and the transition's values).
metrics:
  comfort_fraction: {type: mean, signal: comfort}
  mean_coil_power_kw: {type: mean, signal: hvac_power, scale: 0.001, unit: kW}
  time_to_comfort_s: {type: first_time, signal: comfort, unit: s}
  never_comfortable: {type: never, signal: comfort}
  energy_kwh: {type: integral, signal: energy, scale: 2.777777777777778e-07, unit: kWh}

# The baselines. A room thermostat that needs no HVAC model: the unit off (a constant action)
# under two rules of the generic `supervisor` (docs/controllers.md): heat at full fan below
# 20.5 degC of air until it reaches 22, cool at full fan above 25.5 degC until 24. Its four thresholds
# are parameters, so compare tunes them. Then the HVAC laws of the controllers module, bound to this unit's actions
# (fan off to full) and the comfort band's middle as their target.
controllers:
  thermostat:
    type: supervisor
    controller: {type: constant, action: {fan: 0, T_sup: 24, damper: 1}}
    rules:
      heat: {sensor: air, below: 20.5, off: 22, set: {fan: 150, T_sup: 36}, range: [15, 25]}
      cool: {sensor: air, above: 25.5, off: 24, set: {fan: 150, T_sup: 12}, range: [20, 30]}
  bang-bang-air: {type: bang-bang, sensor: air, target: 23, fan_high: 150, fan_low: 0, actions: {flow: fan, vent: T_sup, recirculation: damper}, state: {cabin: T_a, ambient: T_out, mass: T_s}}
  bang-bang-et: {type: bang-bang, sensor: et, target: 23, fan_high: 150, fan_low: 0, actions: {flow: fan, vent: T_sup, recirculation: damper}, state: {cabin: T_a, ambient: T_out, mass: T_s}}
  proportional-air: {type: proportional, sensor: air, target: 23, fan_high: 150, fan_low: 0, actions: {flow: fan, vent: T_sup, recirculation: damper}, state: {cabin: T_a, ambient: T_out, mass: T_s}}
  proportional-et: {type: proportional, sensor: et, target: 23, fan_high: 150, fan_low: 0, actions: {flow: fan, vent: T_sup, recirculation: damper}, state: {cabin: T_a, ambient: T_out, mass: T_s}}

# The learner: Sarsa(lambda) with tile coding (docs/rl.md), tiles over the state and the action.
# A minute per step and 240 steps per episode; gamma 0.99 looks about 100 minutes ahead.
solver:
  type: sarsa-lambda
  episodes: 20000
  alpha: 0.01
  alpha_per_tiling: false
  gamma: 0.99
  lambda: 0.9
  epsilon: 0.1
  epsilon_until: 0.9
  epsilon_after: 0
  traces: replacing
  eval_every: 1000
  # The learner search of compare's rl@tuned rows (docs/tuning.md).
  tune:
    alpha: {range: [0.002, 0.05], scale: log}
    lambda: [0.6, 0.98]
    epsilon: {range: [0.01, 0.25], scale: log}
  tiles:
    - name: all
      tilings: 10
      offsets: asymmetric
      variables:
        T_a: {min: 0, max: 40, intervals: 20}
        T_s: {min: 0, max: 40, intervals: 8}
        T_out: {min: -10, max: 35, intervals: 5}
        fan: {min: 0, max: 150, intervals: 3}
        T_sup: {min: 12, max: 36, intervals: 4}
        damper: {min: 0.8, max: 1, intervals: 1}
    - name: air-and-unit
      tilings: 10
      offsets: asymmetric
      variables:
        T_a: {min: 0, max: 40, intervals: 20}
        fan: {min: 0, max: 150, intervals: 3}
        T_sup: {min: 12, max: 36, intervals: 4}
        damper: {min: 0.8, max: 1, intervals: 1}

# The figure tuning, the learner's search, the rankings and the statistics optimise.
objective: {figure: mean_reward, direction: max}

# The experiment `mdp compare` runs (docs/experiment.md): every named controller a row and tuned, the
# learner's 3 seeds and its search, the 3 best tuned rows re-tuned with the search's budget in
# environment steps, the DP reference on the two temperatures that move (outdoors is constant over a
# morning: each scenario's slice solved exactly), and a learning-rate study around the file's alpha.
experiment:
  controllers: {tune: all, evaluations: 120, quick_evaluations: 12}
  learners: {seeds: 3}
  parity: {rows: 3, budget: steps}
  references:
    - type: dynamic-programming   # the `optimal` row
      hold: 10                    # steps per decision of the DP policy
      grid: {T_a: 51, T_s: 51}
      quick_grid: {T_a: 26, T_s: 26}
      constant: [T_out]
  studies:
    - name: alpha
      key: solver.alpha
      values: [0.002, 0.005, 0.01, 0.02, 0.05]
      episodes: 2000
      quick_episodes: 400
      label: learning rate α
      title: Learning-rate sensitivity
      log_x: true

# What compare reports: the table's columns, the learning-curve panels, two mornings' trajectories.
report:
  table:
    - {figure: mean_reward, label: average reward}
    - {figure: comfort_fraction, label: "% time in comfort", scale: 100}
    - {figure: mean_coil_power_kw, label: mean coil power (kW)}
    - {figure: energy_kwh, label: energy per morning (kWh)}
    - {figure: time_to_comfort_s, label: time to comfort (s)}
    - {figure: never_comfortable, label: mornings never in comfort, total: true}
  learning_curve:
    - {figure: mean_reward, label: mean reward per step}
    - {figure: comfort_fraction, label: time in comfort (fraction)}
  trajectories:
    - name: winter
      title: "Winter morning: room {T_a} °C, mass {T_s} °C, outdoors {T_out} °C (comfort band shaded)"
      start: {T_a: 14, T_s: 14, T_out: 0}
      signal: T_e
      label: equivalent temperature T_e (°C)
      time: minutes
      band_from: reward.comfort_band
    - name: summer
      title: "Summer morning: room {T_a} °C, mass {T_s} °C, outdoors {T_out} °C (comfort band shaded)"
      start: {T_a: 28, T_s: 28, T_out: 30}
      signal: T_e
      label: equivalent temperature T_e (°C)
      time: minutes
      band_from: reward.comfort_band
