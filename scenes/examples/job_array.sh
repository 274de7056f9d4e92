#!/bin/bash
# The turntable job as a Slurm job array: each of 8 tasks renders every 8th frame (vkmarch reads
# SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT), --resume skips frames already on disk when the
# array is submitted again, and each task writes a summary of its frames. Submit from this folder:
#   sbatch job_array.sh
#SBATCH --job-name=vkmarch-turntable
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --output=logs/turntable_%A_%a.log
set -euo pipefail
mkdir -p logs
srun vkmarch batch turntable.json --resume --threads "${SLURM_CPUS_PER_TASK:-2}" \
  --summary "logs/summary_${SLURM_ARRAY_TASK_ID}.json"
