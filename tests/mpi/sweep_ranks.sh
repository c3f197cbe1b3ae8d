#!/bin/sh
# Usage: sweep_ranks.sh MDP SOURCE_DIR WORK_DIR [MPIRUN]
# Runs a small mountain-car sweep without mpirun and with mpirun -np 1, 2, 3, compares
# sweep.json, sweep.csv and table.md byte for byte, then checks resuming after a lost job
# and that a one-process subcommand (train) refuses several ranks.
set -u
MDP=$1 SRC=$2 WORK=$3 MPIRUN=${4:-}
. "$(dirname "$0")/mpi_env.sh"
ARGS="sweep $SRC/examples/mountaincar/mountaincar.yaml --grid solver.lambda=0.9,0.95 --seeds 2 --set solver.episodes=50"
same() {  # same DIR_A DIR_B: the rank-independent outputs are identical
  for f in sweep.json sweep.csv table.md; do
    cmp "$1/$f" "$2/$f" || fail "$2/$f differs from $1/$f"
  done
}
$MDP $ARGS --out "$WORK/plain" >"$WORK/plain.log" 2>&1 || { cat "$WORK/plain.log"; fail "plain run"; }
for n in 1 2 3; do
  $MPI -np $n $MDP $ARGS --out "$WORK/np$n" >"$WORK/np$n.log" 2>&1 || { cat "$WORK/np$n.log"; fail "mpirun -np $n"; }
  same "$WORK/plain" "$WORK/np$n"
  [ -f "$WORK/np$n/timing.json" ] || fail "np$n: no timing.json"
  # Only rank 0 prints the table.
  tables=$(grep -c '^| point' "$WORK/np$n.log")
  [ "$tables" = 1 ] || { cat "$WORK/np$n.log"; fail "np$n: table printed $tables times"; }
  echo "np $n: identical"
done
# A lost job (its done.json missing, as when its rank died) is redone; the finished ones are kept.
jobs=$(find "$WORK/np2/points" -name done.json | wc -l)
[ "$jobs" = 4 ] || fail "np2: $jobs done.json files, expected 4"
victim=$(find "$WORK/np2/points" -name done.json | sort | head -n 1)
keep=$(find "$WORK/np2/points" -name done.json | sort | tail -n 1)
cp "$keep" "$WORK/keep.json"
rm "$victim" "$WORK/np2/sweep.json"
$MPI -np 2 $MDP $ARGS --out "$WORK/np2" >"$WORK/resume.log" 2>&1 || { cat "$WORK/resume.log"; fail "resume"; }
[ -f "$victim" ] || fail "resume did not redo $victim"
cmp "$keep" "$WORK/keep.json" || fail "resume redid a finished job ($keep)"
same "$WORK/plain" "$WORK/np2"
echo "resume: identical"
# Other subcommands refuse several ranks with a clear message.
if $MPI -np 2 $MDP train "$SRC/examples/mountaincar/mountaincar.yaml" --out "$WORK/train" >"$WORK/train.log" 2>&1; then
  fail "train ran under mpirun -np 2"
fi
grep -q "only \`mdp sweep\`, \`mdp tune --solver\` and \`mdp compare\` are distributed" "$WORK/train.log" ||
  { cat "$WORK/train.log"; fail "train: no clear message"; }
echo "train: refused"
exit 0
