#!/bin/bash
# A particlebox sweep as a Slurm job array: one array task per line of the
# jobs file written by `particlebox sweep ... --emit-jobs jobs.txt --out DIR`
# (README.md, "Sweeps"). Each line is a complete single-threaded
# `particlebox run ... --out DIR/runs/<id> --quiet` command with absolute paths,
# so DIR must be on a file system the compute nodes share.
#
#   particlebox sweep friction --vary collision.restitution=0.5,0.7,0.8,0.9 \
#       --seeds 20 --out /shared/sweeps/e --emit-jobs /shared/sweeps/e/jobs.txt
#   sbatch --array=1-$(wc -l < /shared/sweeps/e/jobs.txt) assets/slurm/sweep.sbatch /shared/sweeps/e/jobs.txt
#   # when the array has finished (or any time, for the runs done so far):
#   particlebox sweep --collect /shared/sweeps/e
#
# A task that fails or is cut short leaves its run without a complete
# summary.json; --collect marks it (complete = 0), and resubmitting just those
# array indices (sbatch --array=7,12 ...) redoes them.
#SBATCH --job-name=particlebox-sweep
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=slurm-%A_%a.out

set -euo pipefail
JOBS=${1:-jobs.txt}
sed -n "${SLURM_ARRAY_TASK_ID}p" "$JOBS" | bash
