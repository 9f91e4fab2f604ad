#!/usr/bin/env bash
# Runs a kinerr sweep as a Slurm job array on a one-node Slurm started in a temporary directory
# (Debian slurmctld + slurmd + munge), merges the shards and stops the daemons. Used by
# tests/cli/test_sweep.sh; exit 77 with the reason on the last line where Slurm cannot start
# (packages missing, not root: slurmd must run as root to launch jobs, daemons not answering).
#
#   scripts/slurm-one-node.sh KINERR CONFIG OUT_DIR [SHARDS]
set -u
kinerr=$(realpath "$1")
config=$(realpath "$2")
out=$(realpath -m "$3")
shards=${4:-4}
skip() { echo "$1"; exit 77; }
for tool in slurmctld slurmd sbatch squeue munged; do
  command -v "$tool" > /dev/null || skip "Slurm cannot start: $tool is not installed (Debian: slurmctld slurmd slurm-client munge)"
done
[ "$(id -u)" -eq 0 ] || skip "Slurm cannot start: slurmd must run as root"

dir=$(mktemp -d /tmp/kinerr-slurm.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null; done
  # The daemons write their state and logs as they stop: remove the directory once they are gone.
  for _ in $(seq 100); do
    alive=no
    for p in "${pids[@]}"; do kill -0 "$p" 2> /dev/null && alive=yes; done
    [ "$alive" = no ] && break
    sleep 0.1
  done
  rm -rf "$dir"
}
trap cleanup EXIT
mkdir -p "$dir"/{spool,state,munge,log} "$out"
host=$(hostname -s)
# Two ports from 20000-59998, so that two runs at once (two test suites) rarely meet; a port in
# use makes the node fail to come up, which is reported as a skip below.
port=$((20000 + 2 * (RANDOM % 20000)))
cpus=$(nproc)
# munge with its own key and socket, so that nothing outside $dir is touched.
dd if=/dev/urandom of="$dir/munge/key" bs=1024 count=1 2> /dev/null
chmod 400 "$dir/munge/key"
munged --key-file="$dir/munge/key" --socket="$dir/munge/socket" --pid-file="$dir/munge/pid" \
  --log-file="$dir/log/munge.log" --seed-file="$dir/munge/seed" -f || skip "Slurm cannot start: munged failed"
pids+=("$(cat "$dir/munge/pid")")
cat > "$dir/slurm.conf" <<CONF
ClusterName=kinerr
SlurmctldHost=$host
AuthType=auth/munge
AuthInfo=socket=$dir/munge/socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=$port
SlurmdPort=$((port + 1))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -D -f "$SLURM_CONF" > "$dir/log/ctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > "$dir/log/d.out" 2>&1 &
pids+=($!)
for _ in $(seq 30); do
  sinfo -h -o %T 2> /dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %T 2> /dev/null | grep -q idle || skip "Slurm cannot start: the node did not become idle in 30 s ($(tail -n 1 "$dir/log/slurmctld.log" 2> /dev/null))"

# The array job of docs/scale-out.md: task i computes shard i/N.
job=$(sbatch --parsable --wait --array=1-"$shards" --output="$dir/log/task-%a.out" \
  --wrap="'$kinerr' sweep '$config' --shard \${SLURM_ARRAY_TASK_ID}/$shards --out '$out' --progress never")
status=$?
[ "$status" -eq 0 ] || { echo "array job $job failed"; cat "$dir"/log/task-*.out; exit 1; }
"$kinerr" merge "$config" --shards "$shards" --out "$out"
