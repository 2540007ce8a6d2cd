#!/usr/bin/env bash
# Tests scripts/slurm/ on a one-node Slurm cluster started here (slurmctld + slurmd on this host,
# munge authentication, no cgroups; ../shared/STACK.md), as root: submits a sharded benchmark of a
# small generated scenario with submit.sh (map job, 3-task array, dependent merge and check) and
# compares the merged rows with the same benchmark run unsharded. Stops the daemons at the end.
# Usage: bash scripts/test_slurm.sh [BUILD_DIR]   (installs slurm-wlm and munge when missing)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# Absolute: the jobs run in the output folder (sbatch --chdir).
build=$(cd "${1:-$root/build}" && pwd)
uneven="$build/uneven"
[ -x "$uneven" ] || { echo "test_slurm: $uneven not built" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || { echo "test_slurm: needs root (the daemons run as root)" >&2; exit 1; }
for p in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || {
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq && apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
    break
  }
done

tmp=$(mktemp -d /tmp/uneven-slurm.XXXXXX)
host=$(hostname -s)
export SLURM_CONF="$tmp/slurm.conf"
cleanup() {
  for pid in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munged.pid"; do
    [ -f "$pid" ] && kill "$(cat "$pid")" 2>/dev/null || true
  done
  sleep 1
  rm -rf "$tmp"
}
trap cleanup EXIT

# munge: a key of our own unless the machine has one.
if [ ! -s /etc/munge/munge.key ]; then
  mkdir -p /etc/munge
  dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none
fi
chown munge:munge /etc/munge/munge.key 2>/dev/null || true
chmod 400 /etc/munge/munge.key
mkdir -p "$tmp/munge"
chown munge:munge "$tmp/munge" 2>/dev/null || true
munged --force --socket="$tmp/munge/munge.socket" --pid-file="$tmp/munged.pid" \
  --log-file="$tmp/munged.log" --seed-file="$tmp/munge/seed"

mkdir -p "$tmp/state" "$tmp/spool"
mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))
cat >"$SLURM_CONF" <<CONF
ClusterName=uneventest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ReturnToService=2
NodeName=$host CPUs=$(nproc) RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 1 60); do
  sinfo -h -o %t 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %t | grep -q idle || { echo "test_slurm: the node did not come up" >&2; cat "$tmp"/slurm*.log >&2; exit 1; }
echo "test_slurm: one-node cluster up ($host, $(nproc) CPUs)"

# A small scenario, sharded 3 ways through the repository's scripts.
work="$tmp/work"
mkdir -p "$work"
export XDG_CACHE_HOME="$work/cache"
"$uneven" scene generate --kind hills --seed 2 --size 4.5 --out "$work/h.pcd" >/dev/null
cat >"$work/s.yaml" <<YAML
name: slurm
terrain: h.pcd
mapping: {bounds: [-2, 2, -2, 2], yaw_cells: 16}
pairs:
  random: {count: 6, seed: 3, min_distance_m: 1.5}
YAML
printf 'pairs: {min: 2}\nerror: {max: 0}\n' >"$work/t.yaml"
ids=$(UNEVEN="$uneven" bash "$root/scripts/slurm/submit.sh" "$work/s.yaml" "$work/out" 3 "$work/t.yaml")
echo "test_slurm: submitted $ids"
merge=${ids##* }
# Until the merge job ends, or a job before it failed (its dependants then wait forever).
for _ in $(seq 1 300); do
  state=$(scontrol show job "$merge" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
  reason=$(scontrol show job "$merge" 2>/dev/null | sed -n 's/.*Reason=\([A-Za-z_]*\).*/\1/p')
  case "$state" in COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY) break ;; esac
  squeue -h -o %r 2>/dev/null | grep -q DependencyNeverSatisfied && { state="never run"; break; }
  sleep 1
done
echo "test_slurm: merge job $merge: ${state:-unknown} ${reason:-}"
if [ "$state" != COMPLETED ]; then
  for f in "$work"/out/*.out; do echo "--- $f" >&2; tail -n 20 "$f" >&2; done
  exit 1
fi
"$uneven" bench "$work/s.yaml" --out "$work/whole" --jobs 2 --quiet >/dev/null
python3 "$root/scripts/compare_runs.py" "$work/out/merged" "$work/whole"
grep -q '^complete: true' "$work/out/merged/meta.yaml"
echo "test_slurm: passed (3 shards as a Slurm array, merged and gated, equal to the unsharded run)"
