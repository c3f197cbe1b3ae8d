#!/usr/bin/env bash
# docs/rl-study.md: what limits tile-coded Sarsa(lambda) on the cabin, one factor at a time from the
# paper's settings (examples/cabin/paper.yaml), 3 seeds each at the paper's 200,000 episodes unless the
# factor is the budget. Each group is one `mdp compare` run whose --solvers entries are named variants
# of sarsa-lambda (NAME=TYPE, settings by --solver-set), so every variant gets the oracle's normalised
# score with stratified bootstrap intervals, comfort and power in OUT/GROUP/table.md. The paper's own
# rows (`rl`) are trained once, in the first group, and shared by the others (a finished training is
# never redone). Usage: scripts/rl_study.sh [OUT [GROUP ...]]   (default OUT results/study, all groups)
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-results/study}
shift || true
MDP=${MDP:-build/mdp}
PROBLEM=examples/cabin/paper.yaml
ACT='T_i: {min: 0, max: 60, intervals: 3}, v_i: {min: 1, max: 100, intervals: 3}, A_r: {min: 0, max: 1, intervals: 3}'
ACT_SEP='T_i: {min: 0, max: 60, intervals: 5}, v_i: {min: 1, max: 100, intervals: 4}, A_r: {min: 0, max: 1, intervals: 3}'
# (the file's solver.tune names T_c's tiles; a variant that tiles et instead declares a space without them)
TUNE_NO_TC='alpha: {range: [0.002, 0.05], scale: log}, lambda: [0.6, 0.99]'
REST='T_m: {min: 10, max: 40, intervals: 7}, T_amb: {min: 0, max: 40, intervals: 7}'

# Each group: a list of NAME|override;override;...
declare -A GROUPS_
GROUPS_[exploration]="lambda0.9|solver.lambda=0.9
lambda0.8|solver.lambda=0.8
eps0.05|solver.epsilon=0.05
eps-until0.5|solver.epsilon_until=0.5"
GROUPS_[steps]="gamma0.995|solver.gamma=0.995
gamma0.999|solver.gamma=0.999
alpha0.005|solver.alpha=0.005
alpha-exp|solver.alpha={schedule: exponential, start: 0.02, end: 0.002, over: 1}"
GROUPS_[representation]="fine-state|solver.tiles.0.variables.T_c.intervals=50;solver.tiles.0.variables.T_m.intervals=30;solver.tiles.0.variables.T_amb.intervals=20;solver.tiles.1.variables.T_c.intervals=50
action-separate|solver.tiles.0.variables={T_c: {min: 0, max: 50, intervals: 26}, $REST, $ACT_SEP};solver.tiles.1.variables={T_c: {min: 0, max: 50, intervals: 26}, $ACT_SEP}
et-vent|solver.features={et: {sensor: et}};solver.tune={$TUNE_NO_TC};solver.tiles.1.variables={et: {min: 0, max: 50, intervals: 26}, $ACT}
et-both|solver.features={et: {sensor: et}};solver.tune={$TUNE_NO_TC};solver.tiles.0.variables={et: {min: 0, max: 50, intervals: 26}, $REST, $ACT};solver.tiles.1.variables={et: {min: 0, max: 50, intervals: 26}, $ACT}
init-1|solver.initial_weight=-1"
# Combinations of what helped alone (et in the second group, lambda 0.8, separate action tiles, less exploration).
ET_VENT='solver.features={et: {sensor: et}};solver.tune={'"$TUNE_NO_TC"'};solver.tiles.1.variables={et: {min: 0, max: 50, intervals: 26}, '"$ACT"'}'
ET_VENT_SEP='solver.features={et: {sensor: et}};solver.tune={'"$TUNE_NO_TC"'};solver.tiles.0.variables={T_c: {min: 0, max: 50, intervals: 26}, '"$REST, $ACT_SEP"'};solver.tiles.1.variables={et: {min: 0, max: 50, intervals: 26}, '"$ACT_SEP"'}'
GROUPS_[combinations]="et-vent+lambda0.8|$ET_VENT;solver.lambda=0.8
et-vent+lambda0.8+eps0.05|$ET_VENT;solver.lambda=0.8;solver.epsilon=0.05
et-vent+lambda0.8+action-separate|$ET_VENT_SEP;solver.lambda=0.8"
GROUPS_[budget]="episodes20k|solver.episodes=20000;solver.eval_every=1000"
# Five times the paper's budget: about 1,000 CPU seconds per seed on the 2-core machine (not yet run).
GROUPS_[budget-1M]="episodes1M|solver.episodes=1000000;solver.eval_every=20000"
ORDER=(representation exploration steps combinations budget)
[ $# -gt 0 ] && ORDER=("$@")

for g in "${ORDER[@]}"; do
  [ -n "${GROUPS_[$g]+x}" ] || { echo "unknown group $g (known: ${!GROUPS_[*]})" >&2; exit 2; }
  dir="$OUT/$g"
  mkdir -p "$dir"
  if [ "$g" != "${ORDER[0]}" ] && [ -d "$OUT/${ORDER[0]}/rl" ] && [ ! -e "$dir/rl" ]; then
    ln -s "../${ORDER[0]}/rl" "$dir/rl"  # the paper's trainings, shared
  fi
  solvers="" ; args=()
  while IFS= read -r line; do
    name=${line%%|*}; sets=${line#*|}
    solvers+="${solvers:+,}$name=sarsa-lambda"
    IFS=';' read -ra parts <<<"$sets"
    for s in "${parts[@]}"; do args+=(--solver-set "$name:$s"); done
  done <<<"${GROUPS_[$g]}"
  read -ra extra <<<"${STUDY_ARGS:-}"  # e.g. a smoke test: STUDY_ARGS="--quick --set solver.episodes=100"
  cmd=("$MDP" compare "$PROBLEM" --out "$dir" --seeds 3 --no-tune --no-alpha --solvers "$solvers" "${args[@]}" "${extra[@]}")
  printf '%q ' "${cmd[@]}" >"$dir/command.txt"; echo >>"$dir/command.txt"
  echo "== $g: $(cat "$dir/command.txt")"
  /usr/bin/time -v "${cmd[@]}" >"$dir/stdout.txt" 2>"$dir/stderr.txt" || { tail -20 "$dir/stderr.txt"; exit 1; }
  grep -E "Elapsed|User time" "$dir/stderr.txt"
done
