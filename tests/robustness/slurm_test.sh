#!/usr/bin/env bash
# Proves the Slurm path for real: starts a single-node Slurm (slurmctld + slurmd on this machine,
# munge for authentication), submits a job array of `vkmarch batch` over a small animation, and
# checks that the union of the array's frames equals a local batch's, file for file.
# Usage: slurm_test.sh VKMARCH_EXE SCENES_DIR
set -euo pipefail
vkmarch=$1
scenes=$2
if [ "$(id -u)" -ne 0 ]; then echo "slurm_test: needs root to run slurmd (skipped)"; exit 77; fi
for tool in slurmctld slurmd sbatch munged; do
  command -v "$tool" >/dev/null || { echo "slurm_test: $tool missing (cmake/setup.sh installs slurm-wlm and munge)"; exit 1; }
done

work=$(mktemp -d)
host=$(hostname -s)
cleanup() {
  for pid in "$work"/slurmd.pid "$work"/slurmctld.pid; do
    [ -f "$pid" ] && kill "$(cat "$pid")" 2>/dev/null || true
  done
  sleep 0.5
  rm -rf "$work"
}
trap cleanup EXIT

# munge: a key, and the daemon (a running munged from an earlier run is reused).
mkdir -p /etc/munge /var/log/munge /var/lib/munge /run/munge
[ -s /etc/munge/munge.key ] || dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
chmod 400 /etc/munge/munge.key
pgrep -x munged >/dev/null || munged --force 2>/dev/null

cat > "$work/slurm.conf" <<CONF
ClusterName=vkmarch-test
SlurmctldHost=$host
SlurmUser=root
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SchedulerType=sched/backfill
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ReturnToService=2
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
mkdir -p "$work/state" "$work/spool"
export SLURM_CONF="$work/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 1 50); do sinfo -h -o %T 2>/dev/null | grep -qE 'idle|mix|alloc' && break; sleep 0.2; done
sinfo -h -o "%P %T %c" || { echo "slurm_test: the node did not come up"; cat "$work"/slurm*.log; exit 1; }

cat > "$work/job.json" <<JOB
{ "animations": [ { "scene": "$scenes/spheres.json", "output": "frames/f_%02d.png", "frames": [0, 11],
    "width": 64, "height": 48,
    "camera": [ { "frame": 0, "position": [0, 2.2, 7.5] }, { "frame": 11, "position": [5, 3, 3] } ] } ] }
JOB
cd "$work"
# The array: 4 tasks, each reading its shard from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT.
job=$(sbatch --parsable --array=0-3 --output="$work/task_%a.log" --wrap "$vkmarch batch $work/job.json")
for _ in $(seq 1 600); do  # poll quickly: sbatch --wait sleeps for many seconds between checks
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
  sleep 0.1
done
[ -z "$(squeue -h -j "$job")" ] || { echo "slurm_test: the job array did not finish in 60 s"; exit 1; }
for a in 0 1 2 3; do
  grep -q "shard $a/4" "$work/task_$a.log" || { echo "slurm_test: task $a did not run shard $a/4"; cat "$work/task_$a.log"; exit 1; }
  if grep -q "validation message" "$work/task_$a.log"; then echo "slurm_test: task $a had validation messages"; cat "$work/task_$a.log"; exit 1; fi
done
mv frames slurm-frames

"$vkmarch" batch "$work/job.json" > local.log 2>&1 || { echo "slurm_test: the local batch failed"; cat local.log; exit 1; }  # the same job, unsharded
count=$(ls slurm-frames | wc -l)
[ "$count" -eq 12 ] || { echo "slurm_test: the array wrote $count frames, expected 12"; exit 1; }
for f in frames/*.png; do
  cmp -s "$f" "slurm-frames/$(basename "$f")" || { echo "slurm_test: $f differs from the array's"; exit 1; }
done
echo "slurm_test: 4-task array wrote the 12 frames of a local batch, byte for byte"
