#!/bin/bash
# One hydroservo sweep as a Slurm job array: each array task runs one shard (--shard K/N) of the
# same study, then one merge joins the shards into the table a single machine writes, byte for
# byte. The sweep's options are this script's arguments:
#
#   sbatch --array=1-8 examples/slurm/sweep.sbatch --monte-carlo 100000 --seed 7 \
#          --spread plant.mass_kg=0.1 --spread plant.bulk_modulus_pa=0.2
#   # when the array has finished (or: sbatch --dependency=afterok:JOBID ...):
#   hydroservo sweep --merge hydroservo-sweep/shard-* --out hydroservo-sweep/merged
#
# The array must be contiguous (--array=1-8 or 0-7, not 0-14:2): task K of N is its place in it.
# HYDROSERVO names the binary (default: hydroservo on PATH), SWEEP_OUT the folder of the shards
# (default: hydroservo-sweep, relative to the folder sbatch was called from).
#SBATCH --job-name=hydroservo-sweep
#SBATCH --array=1-4
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#SBATCH --output=hydroservo-sweep-%A_%a.out
set -euo pipefail

: "${SLURM_ARRAY_TASK_ID:?run this script with sbatch --array=...}"
first=${SLURM_ARRAY_TASK_MIN:-1}
count=${SLURM_ARRAY_TASK_COUNT:?Slurm set no SLURM_ARRAY_TASK_COUNT}
last=${SLURM_ARRAY_TASK_MAX:-$((first + count - 1))}
if [ $((last - first + 1)) -ne "$count" ]; then
  echo "sweep.sbatch: the array ${first}-${last} has ${count} tasks: give a contiguous one" >&2
  exit 2
fi
shard=$((SLURM_ARRAY_TASK_ID - first + 1))
out=${SWEEP_OUT:-hydroservo-sweep}
exec "${HYDROSERVO:-hydroservo}" sweep "$@" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "${shard}/${count}" --out "${out}/shard-${shard}"
