#!/bin/bash
# `make demo`'s compare of examples/cabin/paper.yaml on a Slurm cluster: its 22 tasks (the learner
# tuning, 12 controller tunings, 3 parity re-tunes, 3 seeds of rl and of rl@tuned) shared over the
# ranks, one task at a time per rank (--threads 1); rank 0 then solves the oracle, evaluates and
# writes results/paper/; the alpha study's 21 trainings are shared the same way. See docs/mpi.md.
#
#   sbatch examples/slurm/compare.sbatch        (from the repository root, mdp built in build/)
#
# Resubmitting the same script after a time-out or a lost node resumes: finished tasks are read
# back from the output folder.
#SBATCH --job-name=mdp-compare
#SBATCH --ntasks=16
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=2G
#SBATCH --time=2:00:00
#SBATCH --output=mdp-compare-%j.log

set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
MDP=${MDP:-build/mdp}
OUT=${OUT:-results/paper}

export OMP_NUM_THREADS=1
# srun starts the ranks through PMIx/PMI (Slurm built with OpenMPI support); with a Slurm
# without it, use: mpirun -np "$SLURM_NTASKS" "$MDP" compare ...
srun --kill-on-bad-exit=1 "$MDP" compare examples/cabin/paper.yaml --seeds 3 --tune-episodes 20000 \
  --threads 1 --out "$OUT"
