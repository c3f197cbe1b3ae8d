#!/bin/sh
# Usage: compare_ranks.sh MDP SOURCE_DIR WORK_DIR [MPIRUN]
# A small compare of the paper cabin (the learner tuning, 12 controller tunings, parity re-tunes
# that wait for them, rl and rl@tuned trainings, the oracle, the α study) without mpirun and with
# mpirun -np 1, 2 (--threads 2: two tasks at once on each rank) and 3: results.json is the same
# apart from timing_seconds, scenarios.csv, table.md and alpha.json byte for byte; under 2 and 3
# ranks every pool task ran exactly once (each says `compare: rank R runs LABEL`), on more than one
# rank; `compare: N tasks over R ranks` is printed.
set -u
MDP=$1 SRC=$2 WORK=$3 MPIRUN=${4:-}
. "$(dirname "$0")/mpi_env.sh"
ARGS="compare $SRC/examples/cabin/paper.yaml --quick --seeds 2 --tune-evals 4 --tune-episodes 40
  --set solver.episodes=60 --set scenarios.test.count=10 --bootstrap 200"
# results.json without its timing_seconds records (the one place a run's times live).
untimed() {
  /usr/bin/python3 -c '
import json, sys
def drop(j):
    if isinstance(j, dict): return {k: drop(v) for k, v in j.items() if k != "timing_seconds"}
    if isinstance(j, list): return [drop(v) for v in j]
    return j
print(json.dumps(drop(json.load(open(sys.argv[1]))), indent=1, sort_keys=True))' "$1"
}
same() {  # same DIR_A DIR_B
  untimed "$1/results.json" >"$WORK/a.json" && untimed "$2/results.json" >"$WORK/b.json" || fail "results.json unreadable"
  diff "$WORK/a.json" "$WORK/b.json" >"$WORK/diff.txt" || { head -40 "$WORK/diff.txt"; fail "$2/results.json differs from $1's"; }
  for f in scenarios.csv table.md alpha.json; do cmp "$1/$f" "$2/$f" || fail "$2/$f differs from $1/$f"; done
}
tasks_line() {  # tasks_line LOG RANKS: N from `compare: N tasks over RANKS ranks`
  n=$(sed -n "s/.*compare: \([0-9][0-9]*\) tasks over $2 ranks.*/\1/p" "$1")
  [ "$(printf '%s\n' "$n" | grep -c .)" = 1 ] || { cat "$1"; fail "$1: no single 'compare: N tasks over $2 ranks' line"; }
  echo "$n"
}
$MDP $ARGS --threads 1 --out "$WORK/plain" >"$WORK/plain.log" 2>&1 || { cat "$WORK/plain.log"; fail "plain run"; }
N=$(tasks_line "$WORK/plain.log" 1) || exit 1
[ "$N" -ge 15 ] || fail "only $N tasks (expected the learner tuning, 12 tunings, re-tunes, trainings)"
for n in 1 2 3; do
  threads=1
  [ "$n" = 2 ] && threads=2  # two lanes a rank: two tasks at once on each
  $MPI -np $n $MDP $ARGS --threads $threads --out "$WORK/np$n" >"$WORK/np$n.log" 2>&1 || { cat "$WORK/np$n.log"; fail "mpirun -np $n"; }
  [ "$(tasks_line "$WORK/np$n.log" $n)" = "$N" ] || fail "np$n: not $N tasks"
  same "$WORK/plain" "$WORK/np$n"
  wrote=$(grep -c '^wrote ' "$WORK/np$n.log")
  [ "$wrote" = 1 ] || { cat "$WORK/np$n.log"; fail "np$n: the summary printed $wrote times"; }
  if [ "$n" -gt 1 ]; then
    grep -o 'compare: rank [0-9]* runs [^ ]*' "$WORK/np$n.log" | sed 's/compare: rank //' >"$WORK/ran$n.txt"
    ran=$(wc -l <"$WORK/ran$n.txt")
    once=$(cut -d' ' -f3 "$WORK/ran$n.txt" | sort -u | wc -l)
    ranks=$(cut -d' ' -f1 "$WORK/ran$n.txt" | sort -u | wc -l)
    [ "$ran" = "$N" ] && [ "$once" = "$N" ] || { cat "$WORK/ran$n.txt"; fail "np$n: $ran runs of $once tasks, expected $N once each"; }
    [ "$ranks" -gt 1 ] || { cat "$WORK/ran$n.txt"; fail "np$n: every task ran on one rank"; }
    echo "np $n: identical, $N tasks once each over $ranks ranks"
  else
    echo "np 1: identical, $N tasks"
  fi
done
exit 0
