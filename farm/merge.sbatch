#!/usr/bin/env bash
# Assembles the parts written by render-array.sbatch into one image.
# Submit after the array job:  sbatch --dependency=afterok:JOBID farm/merge.sbatch OUTDIR OUT.png
#SBATCH --job-name=strahl-merge
#SBATCH --output=strahl-merge-%j.log
set -euo pipefail
outdir=$1; out=$2
strahl=${STRAHL:-strahl}
exec "$strahl" merge -o "$out" "$outdir"/part-*.png
