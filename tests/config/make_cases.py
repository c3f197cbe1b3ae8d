#!/usr/bin/env python3
"""Writes tests/config/cases/*.yaml: malformed problem files, each derived from an example by one
edit, each with the error `mdp validate` must give in its header:

    # expect: LINE:COL: key.path: message...     (the message must start with this)
    # expect: --set ...: key.path: message...    (errors in a --set override)
    # set: key.path=value                        (passed to mdp validate as --set, repeatable)

LINE:COL is where the error must point. It is not taken from the program: each edit marks the
spot with @@ (removed from the file), and this script computes its position in the written file.
For YAML syntax errors the parser decides: the column is `*` (any), and the line may be the marked one
or the next (a plain scalar can continue onto it).

Run it after changing the table or the examples:  python3 tests/config/make_cases.py
"""
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
CASES = os.path.join(HERE, "cases")


def read(rel):
    with open(os.path.join(ROOT, rel)) as f:
        return f.read()


def without_solver(text):
    """The Mountain Car example up to its solver section (whose keys belong to the RL module)."""
    cut = text.find("# Sutton & Barto's settings")
    return text[:cut] if cut >= 0 else text


def without_controllers(text):
    """The cabin example without the controllers section (whose keys belong to the controllers module)."""
    cut = text.find("# Hand-coded baselines")
    if cut < 0:
        cut = text.find("controllers:")
    return text[:cut] if cut >= 0 else text


BASES = {
    "mc": ("examples/mountaincar/mountaincar.yaml",
           lambda: without_solver(read("examples/mountaincar/mountaincar.yaml"))),
    "mc-solver": ("examples/mountaincar/mountaincar.yaml", lambda: read("examples/mountaincar/mountaincar.yaml")),
    "cabin": ("examples/cabin/paper.yaml", lambda: without_controllers(read("examples/cabin/paper.yaml"))),
    "cabin-ctrl": ("examples/cabin/paper.yaml", lambda: read("examples/cabin/paper.yaml")),
    "raw": ("nothing", lambda: ""),
}

# (name, base, description, [(old, new), ...], expected "key: message" after the position, [--set ...])
# `old` must occur exactly once in the base; `new` carries @@ where the error must point. A case
# with --set and an expectation starting "--set" has no @@.
CASES_TABLE = [
    # ---- YAML syntax ---------------------------------------------------------------------------
    ("syntax-unclosed-flow-list", "mc", "a flow list that is never closed",
     [("values: [-1, 0, 1]}", "values: [-1, 0, 1}")], "YAML syntax error"),
    ("syntax-bad-indentation", "mc", "a key indented deeper than its siblings",
     [("dt: 1\n", "dt: 1\n   @@horizon_typo: 3\n")], "YAML syntax error"),
    ("syntax-missing-colon", "mc", "a key without its colon",
     [("discount: 1.0\n", "@@discount 1.0\n")], "YAML syntax error"),
    ("syntax-tab-indentation", "mc", "a tab used for indentation",
     [("  type: uniform\n", "\ttype: uniform\n")], "YAML syntax error"),
    ("syntax-unclosed-map", "mc", "a flow map that is never closed",
     [("reward: {type: step-cost, per_step: -1}", "reward: {type: step-cost, per_step: -1")], "YAML syntax error"),
    ("syntax-two-documents", "mc", "a second YAML document after the problem",
     [("  full-throttle: {type: constant, action: {throttle: 1}}\n",
       "  full-throttle: {type: constant, action: {throttle: 1}}\n---\n@@name: another\n")],
     "a problem file holds one YAML document; a second one starts here"),
    ("syntax-stray-comma", "mc",
     "a stray comma after the last value (yaml-cpp 0.7's multi-document loader never returns)",
     [("  full-throttle: {type: constant, action: {throttle: 1}}\n",
       "  full-throttle: {type: constant, action: {throttle: 1}}\n@@, oops\n")], "YAML syntax error"),
    ("syntax-not-a-map", "raw", "the document is a list, not a map of keys",
     [("", "@@- position\n- velocity\n")], "the document must be a map of keys, got a list"),
    # ---- misspelt keys -------------------------------------------------------------------------
    ("misspelt-top-level-key", "mc", "'horizon' misspelt: the required key is missing, the misspelling is named",
     [("horizon: 5000", "@@horizn: 5000")], "horizon: missing key 'horizon' (is 'horizn' a misspelling of it?)"),
    ("misspelt-optional-top-level-key", "mc", "'metrics' misspelt",
     [("metrics:\n", "@@metric:\n")], "metric: unknown key 'metric' (did you mean 'metrics'?)"),
    ("misspelt-state-key", "mc", "'max' of a state variable misspelt",
     [("{name: velocity, min: -0.07, max: 0.07}", "{name: velocity, min: -0.07, @@mx: 0.07}")],
     "state.1.max: missing key 'max' (is 'mx' a misspelling of it?)"),
    ("misspelt-model-constant", "mc", "a Mountain Car constant misspelt",
     [("transition: {type: mountain-car}", "transition: {type: mountain-car, @@gravty: 0.0025}")],
     "transition.gravty: unknown key 'gravty' (did you mean 'gravity'?)"),
    ("misspelt-reward-key", "mc", "the step cost misspelt",
     [("reward: {type: step-cost, per_step: -1}", "reward: {type: step-cost, @@per_stp: -1}")],
     "reward.per_stp: unknown key 'per_stp' (did you mean 'per_step'?)"),
    ("misspelt-start-key", "mc", "'fixed' misspelt in the start distribution",
     [("  fixed: {velocity: 0}", "  @@fixd: {velocity: 0}")], "start.fixd: unknown key 'fixd' (did you mean 'fixed'?)"),
    ("misspelt-scenario-key", "mc", "'count' misspelt in a scenario set",
     [("test: {count: 50, seed: 11}", "test: {@@cont: 50, seed: 11}")],
     "scenarios.test.cont: unknown key 'cont' (did you mean 'count'?)"),
    ("misspelt-sensor-variable", "mc", "a sensor reading a misspelt state variable",
     [("position: {type: state, variable: position}", "position: {type: state, variable: @@positon}")],
     "sensors.position.variable: 'positon' is not a state variable (did you mean 'position'?)"),
    ("misspelt-plugin-name", "mc", "a transition type misspelt",
     [("transition: {type: mountain-car}", "transition: {type: @@mountain-cart}")],
     "transition.type: unknown transition 'mountain-cart' (did you mean 'mountain-car'?)"),
    ("misspelt-controller-action", "mc", "a constant controller naming a misspelt action dimension",
     [("coast: {type: constant, action: {throttle: 0}}", "coast: {type: constant, action: {@@throtle: 0}}")],
     "controllers.coast.action.throttle: missing key 'throttle' (is 'throtle' a misspelling of it?)"),
    ("misspelt-metric-signal", "mc", "a metric over an unknown signal",
     [("final_position: {type: final, signal: position}", "final_position: {type: final, signal: @@postion}")],
     "metrics.final_position.signal: unknown signal 'postion'"),
    # ---- duplicate keys ------------------------------------------------------------------------
    ("duplicate-top-level-key", "mc", "'horizon' given twice",
     [("discount: 1.0\n", "discount: 1.0\n@@horizon: 100\n")], "horizon: duplicate key 'horizon'"),
    ("duplicate-key-in-flow-map", "mc", "'min' given twice for one state variable",
     [("{name: position, min: -1.2, max: 0.5}", "{name: position, min: -1.2, @@min: -1.0, max: 0.5}")],
     "state.0.min: duplicate key 'min'"),
    ("duplicate-nested-section", "mc", "the test scenario set given twice",
     [("  train: {count: 50, seed: 22}\n", "  train: {count: 50, seed: 22}\n  @@test: {count: 5, seed: 3}\n")],
     "scenarios.test: duplicate key 'test'"),
    ("duplicate-state-variable", "mc", "two state variables with the same name",
     [("{name: velocity, min: -0.07, max: 0.07}", "{name: @@position, min: -0.07, max: 0.07}")],
     "state.1.name: duplicate state variable 'position'"),
    ("duplicate-action-value", "mc", "an action value listed twice",
     [("values: [-1, 0, 1]", "values: @@[-1, 0, 0]")], "actions.0.values: value 0 appears twice"),
    ("duplicate-controller", "mc", "two controllers with the same name",
     [("  full-throttle: {type: constant", "  @@coast: {type: constant")], "controllers.coast: duplicate key 'coast'"),
    # ---- missing keys --------------------------------------------------------------------------
    ("missing-name", "mc", "no problem name",
     [("name: mountain-car\ndescription", "@@description")], "name: missing key 'name'"),
    ("missing-horizon", "mc", "no horizon",
     [("name: mountain-car", "@@name: mountain-car"),
      ("horizon: 5000          # step cap per episode (S&B run episodes to the goal)\n", "")],
     "horizon: missing key 'horizon'"),
    ("missing-transition", "mc", "no transition model",
     [("name: mountain-car", "@@name: mountain-car"), ("transition: {type: mountain-car}\n", "")],
     "transition: missing section 'transition'"),
    ("missing-reward", "mc", "no reward",
     [("name: mountain-car", "@@name: mountain-car"), ("reward: {type: step-cost, per_step: -1}\n", "")],
     "reward: missing section 'reward'"),
    ("missing-state", "mc", "no state space",
     [("name: mountain-car", "@@name: mountain-car"),
      ("state:\n  - {name: position, min: -1.2, max: 0.5}\n  - {name: velocity, min: -0.07, max: 0.07}\n", "")],
     "state: missing list 'state'"),
    ("missing-state-bound", "mc", "a state variable without its upper bound",
     [("{name: velocity, min: -0.07, max: 0.07}", "@@{name: velocity, min: -0.07}")], "state.1.max: missing key 'max'"),
    ("missing-action-values", "mc", "an action dimension with neither values nor linspace",
     [("{name: throttle, values: [-1, 0, 1]}", "@@{name: throttle}")],
     "actions.0.values: give exactly one of 'values' or 'linspace: [min, max, count]'"),
    ("missing-type", "mc", "a reward without its type",
     [("reward: {type: step-cost, per_step: -1}", "reward: @@{per_step: -1}")], "reward.type: missing key 'type'"),
    ("missing-start-range", "mc", "a state variable the start distribution gives no value",
     [("  fixed: {velocity: 0}\n", ""), ("  ranges: {position: [-0.6, -0.4]}", "  ranges: @@{position: [-0.6, -0.4]}")],
     "start.ranges: no range or fixed value for state variable 'velocity'"),
    ("missing-metric-signal", "mc", "a metric without its signal",
     [("final_position: {type: final, signal: position}", "final_position: @@{type: final}")],
     "metrics.final_position.signal: missing key 'signal'"),
    ("missing-value", "mc", "a key written without a value is not a default",
     [("dt: 1\n", "@@dt:\n")], "dt: has no value (give one, or leave the key out to use the default)"),
    # ---- wrong types ---------------------------------------------------------------------------
    ("type-horizon-text", "mc", "a horizon that is not a number",
     [("horizon: 5000", "horizon: @@long")], "horizon: expected a number, got 'long'"),
    ("type-horizon-fraction", "mc", "a horizon that is not an integer",
     [("horizon: 5000", "horizon: @@50.5")], "horizon: expected an integer, got 50.5"),
    ("type-state-map", "mc", "the state space as a map, not a list",
     [("state:\n  - {name: position, min: -1.2, max: 0.5}\n  - {name: velocity, min: -0.07, max: 0.07}\n",
       "state:\n  @@position: {min: -1.2, max: 0.5}\n  velocity: {min: -0.07, max: 0.07}\n")],
     "state: expected a list, got a map"),
    ("type-state-element-scalar", "mc", "a state variable given as a bare name",
     [("  - {name: velocity, min: -0.07, max: 0.07}", "  - @@velocity")],
     "state.1: expected a map of keys, got velocity"),
    ("type-action-values-scalar", "mc", "action values as one number",
     [("values: [-1, 0, 1]", "values: @@1")], "actions.0.values: expected a list of numbers, got 1"),
    ("type-action-value-text", "mc", "an action value that is not a number",
     [("values: [-1, 0, 1]", "values: [-1, @@zero, 1]")], "actions.0.values.1: expected a number, got 'zero'"),
    ("type-dt-list", "mc", "the time step as a list",
     [("dt: 1", "dt: @@[1]")], "dt: expected a number, got a list"),
    ("type-name-list", "mc", "the name as a list",
     [("name: mountain-car", "name: @@[mountain, car]")], "name: expected a string, got a list"),
    ("type-transition-scalar", "mc", "the transition as a bare type name",
     [("transition: {type: mountain-car}", "transition: @@mountain-car")],
     "transition: expected a map of keys, got mountain-car"),
    ("type-discount-bool", "mc", "a discount written as yes",
     [("discount: 1.0", "discount: @@yes")], "discount: expected a number, got 'yes'"),
    ("type-count-text", "mc", "a scenario count in words",
     [("test: {count: 50, seed: 11}", "test: {count: @@fifty, seed: 11}")],
     "scenarios.test.count: expected a number, got 'fifty'"),
    ("type-sensors-list", "mc", "sensors as a list instead of a map",
     [("sensors:\n  position: {type: state, variable: position}\n",
       "sensors:\n  @@- {type: state, variable: position}\n")], "sensors: expected a map of keys, got a list"),
    # ---- non-finite numbers --------------------------------------------------------------------
    ("nonfinite-state-bound", "mc", "a state bound of .nan",
     [("{name: position, min: -1.2", "{name: position, min: @@.nan")],
     "state.0.min: non-finite number '.nan' is not allowed"),
    ("nonfinite-model-constant", "mc", "a model constant of .inf",
     [("transition: {type: mountain-car}", "transition: {type: mountain-car, force: @@.inf}")],
     "transition.force: non-finite number '.inf' is not allowed"),
    ("nonfinite-reward-weight", "mc", "a reward of -.inf per step",
     [("per_step: -1", "per_step: @@-.inf")], "reward.per_step: non-finite number '-.inf' is not allowed"),
    ("nonfinite-start-range", "mc", "a start range ending at .nan",
     [("position: [-0.6, -0.4]", "position: [-0.6, @@.NaN]")],
     "start.ranges.position.1: non-finite number '.NaN' is not allowed"),
    ("nonfinite-dt", "mc", "a time step of .inf",
     [("dt: 1", "dt: @@.inf")], "dt: non-finite number '.inf' is not allowed"),
    ("nonfinite-action-value", "mc", "an action value of .nan",
     [("values: [-1, 0, 1]", "values: [-1, 0, @@.nan]")],
     "actions.0.values.2: non-finite number '.nan' is not allowed"),
    ("nonfinite-metric-scale", "mc", "a metric scale of .inf",
     [("final_position: {type: final, signal: position}",
       "final_position: {type: final, signal: position, scale: @@.Inf}")],
     "metrics.final_position.scale: non-finite number '.Inf' is not allowed"),
    # ---- out-of-range values, negative counts, inverted bounds ---------------------------------
    ("range-discount-above-one", "mc", "a discount above 1",
     [("discount: 1.0", "discount: @@1.5")], "discount: 1.5 is out of range [0, 1]"),
    ("range-dt-zero", "mc", "a zero time step",
     [("dt: 1", "dt: @@0")], "dt: 0 is out of range (0, inf]"),
    ("range-horizon-zero", "mc", "a zero horizon",
     [("horizon: 5000", "horizon: @@0")], "horizon: 0 is out of range [1, 100000000]"),
    ("range-negative-count", "mc", "a negative scenario count",
     [("test: {count: 50, seed: 11}", "test: {count: @@-5, seed: 11}")],
     "scenarios.test.count: -5 is out of range [1, 1000000]"),
    ("range-negative-seed", "mc", "a negative seed",
     [("train: {count: 50, seed: 22}", "train: {count: 50, seed: @@-22}")],
     "scenarios.train.seed: -22 is out of range [0, 9000000000000000]"),
    ("range-negative-gravity", "mc", "a negative gravity",
     [("transition: {type: mountain-car}", "transition: {type: mountain-car, gravity: @@-0.0025}")],
     "transition.gravity: -0.0025 is out of range [0, inf]"),
    ("range-goal-beyond-bound", "mc", "a goal beyond the position bound",
     [("transition: {type: mountain-car}", "transition: {type: mountain-car, goal: @@0.6}")],
     "transition.goal: goal 0.6 is beyond the position bound 0.5"),
    ("range-max-tries-zero", "mc", "no tries for the start distribution",
     [("  fixed: {velocity: 0}\n", "  fixed: {velocity: 0}\n  max_tries: @@0\n")],
     "start.max_tries: 0 is out of range [1, 10000000]"),
    ("inverted-state-bounds", "mc", "a state variable with min above max",
     [("{name: position, min: -1.2, max: 0.5}", "{name: position, min: 0.5, max: @@-1.2}")],
     "state.0.max: max -1.2 must be greater than min 0.5"),
    ("inverted-equal-state-bounds", "mc", "a state variable with min equal to max",
     [("{name: velocity, min: -0.07, max: 0.07}", "{name: velocity, min: 0.07, max: @@0.07}")],
     "state.1.max: max 0.07 must be greater than min 0.07"),
    ("inverted-start-range", "mc", "a start range with min above max",
     [("position: [-0.6, -0.4]", "position: @@[-0.4, -0.6]")],
     "start.ranges.position: expected [min, max] with min <= max"),
    ("range-start-outside-state", "mc", "a start range leaving the state space",
     [("position: [-0.6, -0.4]", "position: @@[-2, -0.4]")],
     "start.ranges.position: range [-2, -0.4] leaves the state space [-1.2, 0.5]"),
    ("range-fixed-start-outside-state", "mc", "a fixed start value outside the state space",
     [("fixed: {velocity: 0}", "fixed: {velocity: @@1}")], "start.fixed.velocity: 1 is out of range [-0.07, 0.07]"),
    ("inverted-linspace", "mc", "a linspace from high to low",
     [("values: [-1, 0, 1]", "linspace: @@[1, -1, 3]")],
     "actions.0.linspace: expected [min, max, count] with min < max and a positive integer count"),
    ("range-linspace-negative-count", "mc", "a linspace with a negative count",
     [("values: [-1, 0, 1]", "linspace: @@[-1, 1, -3]")],
     "actions.0.linspace: expected [min, max, count] with min < max and a positive integer count"),
    ("range-same-scenario-seeds", "mc", "the training set drawn with the test set's seed",
     [("train: {count: 50, seed: 22}", "train: @@{count: 50, seed: 11}")],
     "scenarios.train: the training and test sets must use different seeds"),
    ("range-too-many-actions", "mc", "an action set too large to enumerate",
     [("actions:\n  - {name: throttle, values: [-1, 0, 1]}",
       "actions:\n  @@- {name: throttle, linspace: [-1, 1, 1000]}\n  - {name: b, linspace: [-1, 1, 1000]}\n"
       "  - {name: c, linspace: [-1, 1, 1000]}")],
     "actions: the action set would have more than 1000000 actions"),
    # ---- empty sets ----------------------------------------------------------------------------
    ("empty-action-list", "mc", "no action dimensions",
     [("actions:\n  - {name: throttle, values: [-1, 0, 1]}\n", "actions: @@[]\n"),
      ("initial_action: {throttle: 0}\n", "")], "actions: the list must not be empty"),
    ("empty-action-values", "mc", "an action dimension without values",
     [("values: [-1, 0, 1]", "values: @@[]")], "actions.0.values: an action dimension needs at least one value"),
    ("empty-state-list", "mc", "no state variables",
     [("state:\n  - {name: position, min: -1.2, max: 0.5}\n  - {name: velocity, min: -0.07, max: 0.07}\n",
       "state: @@[]\n")],
     "state: the list must not be empty"),
    ("empty-out-of-bounds-variables", "mc", "an out-of-bounds rule naming no variable",
     [("dt: 1\n", "dt: 1\nout_of_bounds: {variables: @@[]}\n")],
     "out_of_bounds.variables: name at least one state variable"),
    # ---- unknown plugins and names -------------------------------------------------------------
    ("unknown-transition", "mc", "a transition no module registers",
     [("transition: {type: mountain-car}", "transition: {type: @@warp-drive}")],
     "transition.type: unknown transition 'warp-drive'"),
    ("unknown-reward", "mc", "a reward no module registers",
     [("reward: {type: step-cost, per_step: -1}", "reward: {type: @@happiness}")],
     "reward.type: unknown reward 'happiness'"),
    ("unknown-start", "mc", "a start distribution no module registers",
     [("  type: uniform", "  type: @@gaussian")], "start.type: unknown start distribution 'gaussian'"),
    ("unknown-sensor", "mc", "a sensor type no module registers",
     [("position: {type: state, variable: position}", "position: {type: @@lidar, variable: position}")],
     "sensors.position.type: unknown sensor 'lidar'"),
    ("unknown-controller", "mc", "a controller type no module registers",
     [("coast: {type: constant, action: {throttle: 0}}", "coast: {type: @@magic}")],
     "controllers.coast.type: unknown controller 'magic'"),
    ("unknown-metric-kind", "mc", "a metric reduction that does not exist",
     [("final_position: {type: final, signal: position}", "final_position: {type: @@average, signal: position}")],
     "metrics.final_position.type: 'average' is not one of: mean, sum, integral, first_time, never, final, max, min"),
    ("unknown-out-of-bounds-variable", "mc", "an out-of-bounds rule over an unknown variable",
     [("dt: 1\n", "dt: 1\nout_of_bounds: {variables: @@[speed]}\n")],
     "out_of_bounds.variables: 'speed' is not a state variable"),
    ("unknown-initial-action-value", "mc", "an initial action not in the action set",
     [("initial_action: {throttle: 0}", "initial_action: {throttle: @@0.5}")],
     "initial_action.throttle: 0.5 is not one of the values of 'throttle' (-1, 0, 1)"),
    ("unknown-constant-action-value", "mc", "a constant controller applying an action not in the set",
     [("full-throttle: {type: constant, action: {throttle: 1}}",
       "full-throttle: {type: constant, action: @@{throttle: 2}}")],
     "controllers.full-throttle.action: is not in the action set"),
    # ---- missing referenced files --------------------------------------------------------------
    ("missing-plugin-library", "mc", "a plugin library that does not exist",
     [("description: Sutton", "plugins: @@[libno-such-plugin.so]\ndescription: Sutton")],
     "plugins: "),
    # ---- bad --set overrides -------------------------------------------------------------------
    ("set-wrong-type", "mc", "--set with a value of the wrong type", [],
     "--set horizon=abc: horizon: expected a number, got 'abc'",
     ["horizon=abc"]),
    ("set-unknown-path", "mc", "--set naming a key no part of the problem reads", [],
     "--set horizn=10: no such key 'horizn'", ["horizn=10"]),
    ("set-unknown-list-index", "mc", "--set naming a list element that does not exist", [],
     "--set state.5.max=1: no such key 'state.5.max'", ["state.5.max=1"]),
    ("set-out-of-range", "mc", "--set with a value out of range", [],
     "--set discount=2: discount: 2 is out of range [0, 1]",
     ["discount=2"]),
    ("set-non-finite", "mc", "--set with a non-finite value", [],
     "--set transition.force=.nan: transition.force: non-finite number '.nan' is not allowed",
     ["transition.force=.nan"]),
    ("set-no-equals", "mc", "--set without '='", [], "--set horizon: expected key.path=value", ["horizon"]),
    ("set-empty-segment", "mc", "--set with an empty path segment", [], "--set state..max=1: empty segment in key path",
     ["state..max=1"]),
    ("set-missing-value", "mc", "--set without a value", [], "--set horizon=: missing value", ["horizon="]),
    ("set-inverted-bound", "mc", "--set making a state variable's bounds inverted", [],
     "--set state.0.max=-5: state.0.max: max -5 must be greater than min -1.2", ["state.0.max=-5"]),
    ("set-bad-section", "mc", "--set replacing a section by a scalar", [],
     "--set reward=5: reward: expected a map of keys, got 5", ["reward=5"]),
    # ---- solver section (lambda, counts): the RL module's keys -----------------------------------
    ("solver-lambda-above-one", "mc-solver", "lambda above 1",
     [("lambda: 0.9", "lambda: @@1.5")], "solver.lambda: 1.5 is out of range [0, 1]"),
    ("solver-lambda-negative", "mc-solver", "lambda below 0",
     [("lambda: 0.9", "lambda: @@-0.1")], "solver.lambda: -0.1 is out of range [0, 1]"),
    ("solver-negative-episodes", "mc-solver", "a negative episode count",
     [("episodes: 500", "episodes: @@-10")], "solver.episodes: -10 is out of range [1, "),
    ("solver-nonfinite-alpha", "mc-solver", "a step size of .nan",
     [("alpha: 0.5", "alpha: @@.nan")], "solver.alpha: non-finite number '.nan' is not allowed"),
    ("solver-unknown-type", "mc-solver", "a solver no module registers",
     [("type: sarsa-lambda", "type: @@q-learning-xyz")], "solver.type: unknown solver 'q-learning-xyz'"),
    ("solver-epsilon-above-one", "mc-solver", "an exploration rate above 1",
     [("epsilon: 0", "epsilon: @@2")], "solver.epsilon: 2 is out of range [0, 1]"),
    ("solver-set-lambda", "mc-solver", "--set lambda outside [0, 1]", [],
     "--set solver.lambda=-1: solver.lambda: -1 is out of range [0, 1]", ["solver.lambda=-1"]),
    # ---- the cabin (paper.yaml): the cabin module's keys ---------------------------------------
    ("cabin-nonfinite-energy-weight", "cabin", "the energy weight w as .nan",
     [("energy_weight: 30000", "energy_weight: @@.nan")],
     "reward.energy_weight: non-finite number '.nan' is not allowed"),
    ("cabin-negative-energy-weight", "cabin", "a negative energy weight",
     [("energy_weight: 30000", "energy_weight: @@-30000")], "reward.energy_weight: -30000 is out of range (0, inf]"),
    ("cabin-unknown-integrator", "cabin", "an integrator that does not exist",
     [("integrator: exact", "integrator: @@rk5")],
     "transition.integrator: 'rk5' is not one of: exact, rk4 (did you mean 'rk4'?)"),
    ("cabin-negative-volume", "cabin", "a negative cabin air volume",
     [("air_volume: 2.5", "air_volume: @@-2.5")], "transition.nodes.0.air_volume: -2.5 is out of range (0, inf]"),
    ("cabin-zero-substeps", "cabin", "zero RK4 substeps",
     [("rk4_substeps: 10", "rk4_substeps: @@0")], "transition.rk4_substeps: 0 is out of range [1, 100000]"),
    ("cabin-unknown-node", "cabin", "a conductance to a node that does not exist",
     [("{between: [cabin, mass], conductance: 81}", "{between: @@[cabin, masss], conductance: 81}")],
     "transition.conductances.1.between: unknown node 'masss'"),
    ("cabin-unknown-flow-action", "cabin", "a vent port driven by an unknown action dimension",
     [("flow: v_i,", "flow: @@v_x,")], "transition.ports.0.flow: 'v_x' is not an action dimension"),
    ("cabin-misspelt-reward-key", "cabin", "'comfort_band' misspelt",
     [("comfort_band: [23, 25]", "@@comfort_bnd: [23, 25]")],
     "reward.comfort_band: missing key 'comfort_band' (is 'comfort_bnd' a misspelling of it?)"),
    ("cabin-reject-unknown-variable", "cabin", "a start rejection rule over an unknown variable",
     [("abs_difference: [T_m, T_c]", "abs_difference: @@[T_m, T_x]")],
     "start.reject.0.abs_difference: 'T_x' is not a state variable"),
    ("cabin-out-of-bounds-unknown-variable", "cabin", "an out-of-bounds rule over an unknown variable",
     [("out_of_bounds: {variables: [T_c, T_m]", "out_of_bounds: {variables: @@[T_c, T_q]")],
     "out_of_bounds.variables: 'T_q' is not a state variable"),
    ("cabin-fuzzy-missing-rules", "cabin-ctrl", "a fuzzy controller whose rule file does not exist",
     [("fuzzy-air: {type: fuzzy, sensor: air, rules: fuzzy.fll}",
       "fuzzy-air: {type: fuzzy, sensor: air, rules: @@no-such-rules.fll}")],
     "controllers.fuzzy-air.rules: file '"),
    ("cabin-controller-unknown-sensor", "cabin-ctrl", "a controller reading a sensor the problem does not declare",
     [("bang-bang-air: {type: bang-bang, sensor: air}", "bang-bang-air: {type: bang-bang, sensor: @@cabin-air}")],
     "controllers.bang-bang-air.sensor: "),
]


def position(text, offset):
    line = text.count("\n", 0, offset) + 1
    col = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return line, col


def make(case):
    name, base, desc, edits, expect = case[:5]
    sets = case[5] if len(case) > 5 else []
    source, body_of = BASES[base]
    body = body_of()
    for old, new in edits:
        n = body.count(old)
        if n != 1:
            sys.exit(f"{name}: edit target occurs {n} times: {old!r}")
        body = body.replace(old, new)
    fixed_rel = os.path.relpath(os.path.join(ROOT, os.path.dirname(source)), CASES)
    # Files named relative to the example (fuzzy.fll) resolve against the case's folder: point them back.
    if base.startswith("cabin"):
        body = re.sub(r"rules: (fuzzy\.fll)", lambda m: f"rules: {fixed_rel}/{m.group(1)}", body)
    header = [f"# Malformed on purpose: {desc}.",
              f"# Derived from {source} by tests/config/make_cases.py; `mdp validate` must reject it with:"]
    for s in sets:
        header.append(f"# set: {s}")
    header_text = "\n".join(header) + "\n# expect: {EXPECT}\n"
    full_prefix = header_text.replace("{EXPECT}", "")  # the same number of lines as the final header
    mark = body.find("@@")
    body = body.replace("@@", "", 1)
    if expect.startswith("--set"):
        assert mark < 0, name
        line_expect = expect
    elif mark < 0:
        assert name.startswith("syntax-"), f"{name}: no @@ marker"
        line_expect = f"*:*: {expect}"
    else:
        line, col = position(full_prefix + body, len(full_prefix) + mark)
        # YAML syntax errors: the parser decides the column (and may only notice the error later).
        line_expect = f"{line}:*: {expect}" if "YAML syntax error" in expect else f"{line}:{col}: {expect}"
    assert "@@" not in body, name
    with open(os.path.join(CASES, name + ".yaml"), "w") as f:
        f.write(header_text.replace("{EXPECT}", line_expect) + body)


def main():
    os.makedirs(CASES, exist_ok=True)
    for f in os.listdir(CASES):
        if f.endswith(".yaml"):
            os.remove(os.path.join(CASES, f))
    names = set()
    for case in CASES_TABLE:
        if case[0] in names:
            sys.exit(f"duplicate case name {case[0]}")
        names.add(case[0])
        make(case)
    print(f"wrote {len(CASES_TABLE)} cases to {os.path.relpath(CASES, ROOT)}")


if __name__ == "__main__":
    main()
