#!/bin/sh
# Usage: tune_ranks.sh MDP SOURCE_DIR WORK_DIR [MPIRUN]
# `mdp tune --solver` (successive halving) without mpirun and with mpirun -np 1, 2, 3 writes the same
# tuned file, byte for byte (every trial depends only on its index, whichever rank trains it), and
# the same cost accounting apart from times; `--controller` is refused under mpirun.
set -u
MDP=$1 SRC=$2 WORK=$3 MPIRUN=${4:-}
. "$(dirname "$0")/mpi_env.sh"
ARGS="tune $SRC/examples/cabin/paper.yaml --solver sarsa-lambda --episodes 45 --first-rung 9 --rungs 3 \
  --train-scenarios 4 --set scenarios.train.count=4 --set scenarios.test.count=2 --quiet"
steps() { grep -o '"env_steps": [0-9]*' "$1"; }
$MDP $ARGS --threads 2 --out "$WORK/plain.yaml" >"$WORK/plain.log" 2>&1 || { cat "$WORK/plain.log"; fail "plain run"; }
grep -q "^  - {rung: 2," "$WORK/plain.yaml" || fail "plain: no third rung in the tuned file"
for n in 1 2 3; do
  $MPI -np $n $MDP $ARGS --out "$WORK/np$n.yaml" >"$WORK/np$n.log" 2>&1 || { cat "$WORK/np$n.log"; fail "mpirun -np $n"; }
  cmp "$WORK/plain.yaml" "$WORK/np$n.yaml" || fail "np$n: the tuned file differs"
  [ "$(steps "$WORK/plain.cost.json")" = "$(steps "$WORK/np$n.cost.json")" ] || fail "np$n: other env_steps"
  grep -q '"trainings": 13' "$WORK/np$n.cost.json" || fail "np$n: not 9 + 3 + 1 trainings"
  lines=$(grep -c '^best: setting' "$WORK/np$n.log")
  [ "$lines" = 1 ] || { cat "$WORK/np$n.log"; fail "np$n: the result printed $lines times"; }
  echo "np $n: identical"
done
if $MPI -np 2 $MDP tune "$SRC/examples/cabin/paper.yaml" --controller bang-bang-et --out "$WORK/c.yaml" \
  >"$WORK/controller.log" 2>&1; then
  fail "tune --controller ran under mpirun"
fi
grep -q "only --solver" "$WORK/controller.log" || { cat "$WORK/controller.log"; fail "no reason given"; }
echo "ok"
