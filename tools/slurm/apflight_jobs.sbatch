#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# One line of an apflight-experiments job list (--emit-jobs FILE) per Slurm array task:
#
#   apflight-experiments airframes --count 100 --seed 1 --emit-jobs jobs.txt
#   sbatch --array=1-$(wc -l < jobs.txt) tools/slurm/apflight_jobs.sbatch jobs.txt
#   apflight-experiments airframes --count 100 --seed 1 --merge RUNS   # when all have ended
#
# The lines hold absolute paths (build, airframe files, run directories): the build and the
# run root must be on a file system the nodes share. One flight is one single-threaded process.
#SBATCH --job-name=apflight
#SBATCH --cpus-per-task=1
#SBATCH --mem=1G
#SBATCH --time=00:15:00
#SBATCH --output=apflight_%A_%a.log
set -euo pipefail
jobs_file="${1:?usage: sbatch --array=1-N apflight_jobs.sbatch JOBS_FILE}"
line="$(sed -n "${SLURM_ARRAY_TASK_ID:?not a Slurm array task}p" "$jobs_file")"
[ -n "$line" ] || { echo "no line ${SLURM_ARRAY_TASK_ID} in $jobs_file" >&2; exit 2; }
exec bash -c "$line"
