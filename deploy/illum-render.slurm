#!/bin/bash
# Renders one image in N parts as a Slurm job array: task k runs
# `illum render --tile k/N`; merge afterwards with
#   illum merge out/part-*.exr -o cornell.exr
# (see docs/scale-out.md). Submit with: sbatch deploy/illum-render.slurm
#SBATCH --job-name=illum-render
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --output=out/part-%a.log
set -euo pipefail
N=8
mkdir -p out
illum render scenes/cornell-box.toml --renderer path --spp 4096 \
  --threads "${SLURM_CPUS_PER_TASK}" \
  --tile "${SLURM_ARRAY_TASK_ID}/${N}" -o "out/part-${SLURM_ARRAY_TASK_ID}.exr"
