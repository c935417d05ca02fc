#!/usr/bin/env bash
# One task of an animation render: task K of N renders its run of frames.
# Submit with:  sbatch --array=1-N farm/animation-array.sbatch SCENE OUTDIR/anim.png +KFF12 [OPTIONS...]
#SBATCH --job-name=strahl-anim
#SBATCH --cpus-per-task=1
#SBATCH --output=strahl-anim-%A_%a.log
set -euo pipefail
scene=$1; out=$2; shift 2
n=${SLURM_ARRAY_TASK_COUNT:?run this with sbatch --array=1-N}
k=${SLURM_ARRAY_TASK_ID:?}
strahl=${STRAHL:-strahl}
mkdir -p "$(dirname "$out")"
exec "$strahl" "+I$scene" "+O$out" --shard "$k/$n" -V "$@"
