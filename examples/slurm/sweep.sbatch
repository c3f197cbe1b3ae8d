#!/bin/bash
# The energy-comfort front on a Slurm cluster: 16 energy weights (log10 w = 3.0, 3.1, ..., 4.5,
# the points of `mdp compare`'s front) x 10 seeds = 160 full trainings of examples/cabin/paper.yaml.
# Each MPI rank trains one job at a time on one core; rank 0 also hands out the jobs and writes
# results/front/{sweep.json,sweep.csv,table.md,timing.json}. See docs/mpi.md.
#
#   sbatch examples/slurm/sweep.sbatch            (from the repository root, mdp built in build/)
#   sbatch --ntasks=160 examples/slurm/sweep.sbatch   (one rank per job: wall time = the longest job)
#
# Resubmitting the same script after a time-out or a lost node resumes: finished jobs are read
# back from their done.json, unfinished ones restart from their last checkpoint.
#SBATCH --job-name=mdp-front
#SBATCH --ntasks=32
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=1G
#SBATCH --time=12:00:00
#SBATCH --output=mdp-front-%j.log

set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
MDP=${MDP:-build/mdp}
OUT=${OUT:-results/front}
WEIGHTS=1000,1258.93,1584.89,1995.26,2511.89,3162.28,3981.07,5011.87,6309.57,7943.28,10000,12589.3,15848.9,19952.6,25118.9,31622.8

# One thread per rank: parallelism comes from the ranks.
export OMP_NUM_THREADS=1
# srun starts the ranks through PMIx/PMI (Slurm built with OpenMPI support); with a Slurm
# without it, use: mpirun -np "$SLURM_NTASKS" "$MDP" sweep ...
srun --kill-on-bad-exit=1 "$MDP" sweep examples/cabin/paper.yaml \
  --grid "reward.energy_weight=$WEIGHTS" --seeds 10 --checkpoint-every 10000 --out "$OUT"
