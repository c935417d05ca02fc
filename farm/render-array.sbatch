#!/usr/bin/env bash
# One task of a sharded strahl render: task K of N renders shard K/N.
# Submit with:  sbatch --array=1-N farm/render-array.sbatch SCENE OUTDIR [STRAHL OPTIONS...]
#SBATCH --job-name=strahl-render
#SBATCH --cpus-per-task=1
#SBATCH --output=strahl-%A_%a.log
set -euo pipefail
scene=$1; outdir=$2; shift 2
n=${SLURM_ARRAY_TASK_COUNT:?run this with sbatch --array=1-N}
k=${SLURM_ARRAY_TASK_ID:?}
strahl=${STRAHL:-strahl}
mkdir -p "$outdir"
# Each task writes its own part; the merge job assembles them.
exec "$strahl" "+I$scene" "+O$outdir/part-$k.png" --shard "$k/$n" -V "$@"
