#!/usr/bin/env bash
# A campaign through a real Slurm: a single-node cluster on this machine (munged, slurmctld and
# slurmd from Debian's packages, configured in a temporary folder and stopped by their process
# ids), scripts/slurm/campaign.sbatch submitted as a 4-task array, and its merged campaign checked
# against the same campaign flown in one process: the same runs.jsonl records, wall-clock fields
# aside, and the same campaign figures.
#
#   slurm_campaign_test.sh INTERCEPTOR_BINARY SOURCE_DIR
#
# Exit 77 (ctest: skipped) without Slurm, munge or jq, or when not root (slurmd runs jobs as root
# here: ProctrackType=proctrack/linuxproc and TaskPlugin=task/none need no cgroups).
set -euo pipefail
BIN=$(realpath "$1")
SRC=$(realpath "$2")
for tool in munged slurmctld slurmd sbatch sinfo jq; do
  command -v "$tool" > /dev/null || { echo "skipped: $tool is not installed (make test installs it)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "skipped: a single-node Slurm needs root here"; exit 77; }

T=$(mktemp -d /tmp/interceptor-slurm.XXXXXX)
PIDS=()
cleanup() {
  for pid in "${PIDS[@]}"; do kill "$pid" 2> /dev/null || true; done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2> /dev/null || true
  done
  rm -rf "$T"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for log in "$T"/*.log "$T"/camp/*.out "$T"/*.out; do [ -f "$log" ] && { echo "== $log"; tail -20 "$log"; }; done
  exit 1
}
# Waits up to $1 seconds for the command after it to succeed.
wait_for() {
  local seconds=$1; shift
  for _ in $(seq $((seconds * 10))); do "$@" > /dev/null 2>&1 && return 0; sleep 0.1; done
  return 1
}
# A TCP port on 127.0.0.1 that nothing listens on.
free_port() {
  local p
  while :; do
    p=$((20000 + RANDOM % 30000))
    (exec 3<> "/dev/tcp/127.0.0.1/$p") 2> /dev/null || { echo "$p"; return; }
  done
}

# munge: a key of our own and a socket in the folder.
head -c 1024 /dev/urandom > "$T/munge.key"
chmod 400 "$T/munge.key"
munged -F --force --key-file="$T/munge.key" --socket="$T/munge.sock" --pid-file="$T/munged.pid" \
  --log-file="$T/munged.log" --seed-file="$T/munged.seed" > "$T/munged.out" 2>&1 &
PIDS+=($!)
wait_for 10 test -S "$T/munge.sock" || fail "munged did not start"

HOST=$(hostname -s)
CTLD_PORT=$(free_port)
SLURMD_PORT=$(free_port)
while [ "$SLURMD_PORT" = "$CTLD_PORT" ]; do SLURMD_PORT=$(free_port); done
mkdir -p "$T/state" "$T/spool"
cat > "$T/slurm.conf" << CONF
ClusterName=interceptortest
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
AuthType=auth/munge
AuthInfo=socket=$T/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$T/slurm.conf"
slurmctld -D -i -f "$SLURM_CONF" > "$T/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" > "$T/slurmd.out" 2>&1 &
PIDS+=($!)
idle() { [ "$(sinfo -h -o %T -n "$HOST" 2> /dev/null)" = idle ]; }
wait_for 60 idle || fail "the node did not come up idle ($(sinfo 2>&1 | tail -1))"

# The campaign: 8 short missions (the 100 s duration's time fail-safe sends everyone home at 10 s).
ARGS="--runs 8 --duration 100 --randomize --seed 40"
CAMPAIGN_OUT="$T/camp" CAMPAIGN_ARGS="$ARGS" INTERCEPTOR="$BIN" \
  sbatch --parsable --array=1-4 --chdir="$T" --output="$T/camp-%A_%a.out" "$SRC/scripts/slurm/campaign.sbatch" \
  > "$T/array.job" || fail "sbatch refused the array"
wait_for 300 test -f "$T/camp/merged/campaign.json" || fail "no merged campaign within 300 s ($(squeue 2>&1 | tail -3))"
for k in 1 2 3 4; do [ -f "$T/camp/shard-$k/campaign.json" ] || fail "shard $k missing"; done

# shellcheck disable=SC2086 # ARGS is a list of options
"$BIN" campaign $ARGS --jobs 2 --out "$T/one" > /dev/null
records() { jq -cS 'del(.wall_time_s, .real_time_factor, .cpu_time_s, .real_time_factor_cpu)' "$1/runs.jsonl" | sort; }
figures() { jq -S 'del(.timing, .elapsed, .identity, .shard, .merged_from)' "$1/campaign.json"; }
[ "$(records "$T/camp/merged" | wc -l)" -eq 8 ] || fail "the merged campaign has $(records "$T/camp/merged" | wc -l) records, not 8"
diff <(records "$T/camp/merged") <(records "$T/one") > "$T/records.diff" || fail "records differ: $(head -c 2000 "$T/records.diff")"
diff <(figures "$T/camp/merged") <(figures "$T/one") > "$T/figures.diff" || fail "figures differ: $(head -c 2000 "$T/figures.diff")"
echo "PASS: 4 array tasks and a dependent merge on Slurm $(sinfo -V | cut -d' ' -f2) gave the one-process campaign's 8 records"
