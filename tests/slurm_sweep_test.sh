#!/usr/bin/env bash
# A sweep on a Slurm cluster, as a user with one runs it: a one-node cluster on this machine from
# Debian's packages (munge, slurmctld, slurmd, slurm-client), started by this test on its own
# ports (46817, 46818) with its own files in a temporary folder, stopped by their pid files. It
# submits examples/slurm/sweep.sbatch as a job array of three shards, waits, merges them and checks
# the table is the one a single machine writes, byte for byte; first it does the same with the
# README's GNU parallel line.
#   slurm_sweep_test.sh HYDROSERVO SOURCE_DIR
# It must run as root (slurmd starts each job as the user who submitted it) and skips, saying
# why, where the cluster cannot start.
set -u
bin=$(realpath "$1")
src=$(realpath "$2")
work=$(mktemp -d)
chmod 755 "$work"
stop() {
  for pidfile in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munged.pid"; do
    [ -s "$pidfile" ] || continue
    pid=$(cat "$pidfile")
    kill "$pid" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  done
  rm -rf "$work"
}
trap stop EXIT
show_logs() {
  for log in "$work"/*.log; do echo "--- $log"; tail -n 20 "$log"; done
}

passed=0
failed=0
check() {
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: $name"; fi
}
# Where the cluster cannot start, the Slurm part is skipped with its reason; a failure before it
# still fails the test.
skip() {
  echo "slurm_sweep: $passed passed, $failed failed before the Slurm part"
  [ "$failed" -eq 0 ] || exit 1
  echo "slurm_sweep: SKIPPED: $1"
  exit 0
}

study=(--monte-carlo 60 --seed 11 --spread plant.mass_kg=0.2 --spread plant.bulk_modulus_pa=0.1)
cd "$work"
"$bin" sweep "${study[@]}" --plot none --out "$work/single" >"$work/single.out" 2>&1
check "the single-machine sweep runs" [ -s "$work/single/sweep.csv" ]

# The README's GNU parallel line, as it is written there but for the binary and the study.
if command -v parallel >/dev/null 2>&1; then
  parallel "$bin" sweep "${study[@]}" --jobs 1 --shard {}/4 --out "$work/par/shard-{}" ::: $(seq 4) \
    >"$work/parallel.out" 2>&1 && "$bin" sweep --merge "$work"/par/shard-* --out "$work/par/merged" \
    >>"$work/parallel.out" 2>&1
  check "the GNU parallel shards merge into the single machine's table, byte for byte" \
    cmp -s "$work/par/merged/sweep.csv" "$work/single/sweep.csv"
else
  echo "slurm_sweep: GNU parallel is not installed (scripts/setup.sh installs parallel); not tried"
fi

[ "$(id -u)" -eq 0 ] || skip "needs root: slurmd runs each job as the user who submitted it"
for tool in munged slurmctld slurmd sbatch sinfo scontrol; do
  command -v "$tool" >/dev/null 2>&1 ||
    skip "$tool is not installed (scripts/setup.sh installs munge, slurmctld, slurmd, slurm-client)"
done

# munge: its own key, socket, pid and log files.
mkdir -p "$work/munge" && chmod 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
socket="$work/munge/munge.socket"
munged --force --key-file="$work/munge/munge.key" --socket="$socket" \
  --pid-file="$work/munged.pid" --log-file="$work/munged.log" \
  --seed-file="$work/munge/munged.seed" 2>"$work/munged.err" ||
  skip "munged did not start: $(cat "$work/munged.err")"

host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$work/state" "$work/spool"
cat >"$work/slurm.conf" <<CONF
ClusterName=hydroservo-test
SlurmctldHost=${host}(127.0.0.1)
SlurmctldPort=46817
SlurmdPort=46818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=${socket}
CredType=cred/munge
StateSaveLocation=${work}/state
SlurmdSpoolDir=${work}/spool
SlurmctldPidFile=${work}/slurmctld.pid
SlurmdPidFile=${work}/slurmd.pid
SlurmctldLogFile=${work}/slurmctld.log
SlurmdLogFile=${work}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
SlurmdTimeout=30
NodeName=${host} NodeAddr=127.0.0.1 CPUs=${cpus} State=UNKNOWN
PartitionName=test Nodes=${host} Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -f "$SLURM_CONF" 2>"$work/slurmctld.err" ||
  { show_logs; skip "slurmctld did not start: $(cat "$work/slurmctld.err")"; }
slurmd -f "$SLURM_CONF" -N "$host" 2>"$work/slurmd.err" ||
  { show_logs; skip "slurmd did not start: $(cat "$work/slurmd.err")"; }
ready=0
for _ in $(seq 60); do
  state=$(sinfo -h -N -o '%T' 2>/dev/null | head -n 1)
  [ "$state" = "idle" ] && { ready=1; break; }
  sleep 0.5
done
[ "$ready" -eq 1 ] || { show_logs; skip "the node did not come up (state: ${state:-none})"; }

HYDROSERVO="$bin" SWEEP_OUT="$work/array" timeout 300 \
  sbatch --wait --array=1-3 --cpus-per-task=1 --output="$work/task-%a.out" \
  "$src/examples/slurm/sweep.sbatch" "${study[@]}" >"$work/sbatch.out" 2>&1
code=$?
[ "$code" -eq 0 ] || { cat "$work/sbatch.out" "$work"/task-*.out 2>/dev/null; show_logs; }
check "the job array finishes" [ "$code" -eq 0 ]
ran_shard() {  # the shard folder's manifest names slice $1 of 3
  tr -d ' \n' <"$work/array/shard-$1/sweep.json" | grep -q "\"shard\":{\"index\":$1,\"count\":3}"
}
check "each array task ran its own shard" eval 'ran_shard 1 && ran_shard 2 && ran_shard 3'
"$bin" sweep --merge "$work"/array/shard-* --out "$work/merged" >"$work/merge.out" 2>&1
check "the shards merge" [ $? -eq 0 ]
check "the merged table is the single machine's, byte for byte" \
  cmp -s "$work/merged/sweep.csv" "$work/single/sweep.csv"
echo "slurm_sweep: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
