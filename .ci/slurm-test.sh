#!/usr/bin/env bash
# Starts a single-node Slurm cluster on localhost, renders a still image and
# an animation as array jobs (one shard per task) with a dependent merge
# job, and checks the results byte-identical to local, unsplit renders.
# Usage: .ci/slurm-test.sh [path/to/strahl]   (as root; installs slurm-wlm and munge)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
strahl=$(readlink -f "${1:-target/release/strahl}")
[ -x "$strahl" ] || { echo "no strahl binary at $strahl" >&2; exit 1; }

export DEBIAN_FRONTEND=noninteractive
command -v slurmctld >/dev/null || { apt-get update -qq; apt-get install -y -qq slurm-wlm munge >/dev/null; }

work=$(mktemp -d /tmp/strahl-slurm.XXXXXX)
chmod 755 "$work"
host=$(hostname -s)
mkdir -p "$work"/{state,spool,log} /etc/slurm
cat > /etc/slurm/slurm.conf <<CONF
ClusterName=strahl-ci
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF

[ -f /etc/munge/munge.key ] || mungekey -c
chown munge:munge /etc/munge/munge.key; chmod 400 /etc/munge/munge.key
mkdir -p /run/munge /var/log/munge /var/lib/munge; chown munge:munge /run/munge /var/log/munge /var/lib/munge
started_munge=0
if ! pgrep -x munged >/dev/null; then
  munged --force 2>/dev/null || munged
  started_munge=1
fi
slurmctld
slurmd

stop() {
  for f in "$work/slurmd.pid" "$work/slurmctld.pid"; do
    [ -f "$f" ] && kill "$(cat "$f")" 2>/dev/null || true
  done
  sleep 2
  for f in "$work/slurmd.pid" "$work/slurmctld.pid"; do
    [ -f "$f" ] && kill -9 "$(cat "$f")" 2>/dev/null || true
  done
  [ "$started_munge" = 1 ] && pkill -x munged || true
}
trap stop EXIT

for _ in $(seq 60); do
  sinfo -h -o %T 2>/dev/null | grep -qE 'idle|mixed' && break
  sleep 1
done
sinfo

wait_job() {
  local id=$1
  for _ in $(seq 600); do
    squeue -h -j "$id" 2>/dev/null | grep -q . || return 0
    sleep 1
  done
  echo "job $id did not finish" >&2; return 1
}

scene=$root/tests/scenes/basic_sphere.pov
opts=(+W160 +H120 +A0.3)
export STRAHL="$strahl"

# A still image in 4 shards, merged by a dependent job.
array=$(sbatch --parsable --chdir="$work" --array=1-4 farm/render-array.sbatch "$scene" "$work/still" "${opts[@]}")
merge=$(sbatch --parsable --chdir="$work" --dependency=afterok:"$array" farm/merge.sbatch "$work/still" "$work/still.png")
wait_job "$array"; wait_job "$merge"
"$strahl" "+I$scene" "+O$work/still-local.png" "${opts[@]}" -V
cmp "$work/still.png" "$work/still-local.png"
echo "still image: merged shards are byte-identical to the local render"

# An animation of 6 frames over 3 tasks.
anim=$root/tests/scenes/animation.pov
array=$(sbatch --parsable --chdir="$work" --array=1-3 farm/animation-array.sbatch "$anim" "$work/anim/anim.png" +W96 +H72 +KFI1 +KFF6)
wait_job "$array"
mkdir -p "$work/local"
"$strahl" "+I$anim" "+O$work/local/anim.png" +W96 +H72 +KFI1 +KFF6 -V
for f in 1 2 3 4 5 6; do
  cmp "$work/anim/anim$f.png" "$work/local/anim$f.png"
done
echo "animation: 6 frames rendered by 3 array tasks are byte-identical to local renders"
