#!/usr/bin/env bash
# deploy/slurm/gwnav.sbatch on a real one-node Slurm that this test starts on this host (munged,
# slurmctld and slurmd from Debian's slurm-wlm and munge, each with its own key, socket, ports
# and state in a temp dir, so the machine's own Slurm, if any, is left alone):
#   - two jobs submitted together train at the same time, each on the domain its job id gives
#     (the script's rule), and the two domains differ;
#   - each job's learner sees both of its actors (the job's two tasks), writes metrics and a final
#     checkpoint when --max-wall-s ends it, and the job exits 0;
#   - a bad argument fails the job with a message; nothing is left running afterwards.
# Skipped (exit 77) without root or without Slurm (install with deploy/setup.sh --cluster-tests).
# CTest label "slurm": deploy/test.sh --cluster-tests runs it, the default run does not.
set -euo pipefail

repo=${GWNAV_SOURCE_DIR:?GWNAV_SOURCE_DIR not set}
source "$repo/tests/support/script_helpers.sh"  # quick_config, wait_for
bin=${GWNAV_BIN_DIR:-$repo/build/bin}
[[ $(id -u) -eq 0 ]] || { echo "SKIP: the test's slurmd and munged run as root"; exit 77; }
for exe in munged slurmctld slurmd sbatch; do
  command -v "$exe" > /dev/null ||
    { echo "SKIP: no $exe: install Slurm with deploy/setup.sh --cluster-tests"; exit 77; }
done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/gwnav_slurm.XXXXXX")
chmod 700 "$tmp"
pids=()
cleanup() {
  local p
  scancel --full --signal=KILL --user=root 2>/dev/null || true
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  sleep 1
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  # Job processes that outlived their slurmstepd (none should): by the test's run dirs.
  pkill -KILL -f "$tmp/" 2>/dev/null || true
  [[ -n "${KEEP_TMP:-}" ]] || rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$tmp"/slurmctld.log "$tmp"/slurmd.log "$tmp"/job-*.log "$tmp"/run-*/logs/learner.log \
           "$tmp"/run-*/logs/actor-*.log; do
    [[ -f "$f" ]] && { echo "--- $f (tail)" >&2; tail -n 25 "$f" >&2; }
  done
  exit 1
}

# ---- a one-node Slurm ------------------------------------------------------------------------
node=$(hostname -s)
base_port=$(( 20000 + ($$ % 5000) * 2 ))
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge.key"
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool"
munged --force --key-file "$tmp/munge.key" --socket "$tmp/munge/munge.socket" \
  --pid-file "$tmp/munge/munged.pid" --log-file "$tmp/munge/munged.log" \
  --seed-file "$tmp/munge/seed" || fail "munged did not start"
pids+=("$(cat "$tmp/munge/munged.pid")")
export SLURM_CONF="$tmp/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=gwnavtest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$base_port
SlurmdPort=$((base_port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=gwnav Nodes=$node Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE:2
CONF
slurmctld -D -i -f "$SLURM_CONF" > "$tmp/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$node" > "$tmp/slurmd.out" 2>&1 &
pids+=($!)
deadline=$((SECONDS + 60))
until sinfo -h -N -o '%t' 2>/dev/null | grep -qE '^(idle|mix|alloc)'; do
  (( SECONDS < deadline )) || { sinfo -N 2>&1 >&2 || true; fail "the Slurm node never became idle"; }
  sleep 0.5
done
echo "one-node Slurm up ($node, ports $base_port-$((base_port + 1)))"

# ---- jobs ------------------------------------------------------------------------------------
quick_config "$repo/deploy/config/learner.pbtxt" > "$tmp/learner.pbtxt"
quick_config "$repo/deploy/config/actor_worker.pbtxt" > "$tmp/actor.pbtxt"
submit() {  # submit NAME: prints the job id
  sbatch --parsable --nodes=1 --ntasks-per-node=2 --time=10 --chdir="$tmp" \
    --output="$tmp/job-$1.log" --export="ALL,GWNAV_ROOT=$repo,GWNAV_BIN_DIR=$bin" \
    "$repo/deploy/slurm/gwnav.sbatch" --run-dir "$tmp/run-$1" --config "$tmp/learner.pbtxt" \
    --actor-config "$tmp/actor.pbtxt" --max-wall-s 75
}
job_a=$(submit a) || fail "sbatch refused job a"
job_b=$(submit b) || fail "sbatch refused job b"
echo "submitted jobs $job_a and $job_b"
job_state() { scontrol show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2; }
deadline=$((SECONDS + 240))
for job in "$job_a" "$job_b"; do
  while :; do
    state=$(job_state "$job")
    [[ "$state" == COMPLETED ]] && break
    [[ "$state" =~ ^(FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY)$ ]] && fail "job $job ended $state"
    (( SECONDS < deadline )) || fail "job $job still $state after 240 s"
    sleep 1
  done
done
expected_domain() { local s=$(( $1 % 119 )); echo $(( s <= 100 ? s : s + 114 )); }
overlap=0
for name in a b; do
  job=$([[ $name == a ]] && echo "$job_a" || echo "$job_b")
  log="$tmp/job-$name.log" run="$tmp/run-$name"
  domain=$(expected_domain "$job")
  grep -q "job $job: domain $domain (from the job id)" "$log" || fail "job $job: not on domain $domain"
  for id in 0 1; do
    grep -q "actor $id joined" "$run/logs/learner.log" || fail "job $job: actor $id never joined"
  done
  grep -q "reached the wall-time limit" "$run/logs/learner.log" &&
    grep -q "done: [0-9]* training env steps" "$run/logs/learner.log" ||
    fail "job $job: the learner did not stop at --max-wall-s"
  ls "$run"/checkpoints/*.gwck > /dev/null 2>&1 || fail "job $job: no checkpoint file"
  steps=$(tail -n 1 "$run/metrics.csv" | cut -d, -f2)
  (( steps > 0 )) || fail "job $job: no env steps in metrics.csv"
  # Each learner heard only its own two actors.
  joined=$(grep -c "actor [0-9]* joined" "$run/logs/learner.log")
  (( joined == 2 )) || fail "job $job: $joined actor joins, expected its own 2"
  for id in 0 1; do
    grep -q "actor $id stops: " "$run/logs/actor-$id.log" ||
      fail "job $job: actor $id was not stopped cleanly (SIGTERM, not SIGKILL)"
  done
  echo "job $job: domain $domain, $steps env steps, 2 actors, exit COMPLETED"
done
[[ $(expected_domain "$job_a") != $(expected_domain "$job_b") ]] || fail "the two jobs shared a domain"
# They ran at the same time: each learner started before the other one ended.
stamp() { grep -m1 "$2" "$tmp/job-$1.log" | sed 's/^\[gwnav-slurm \([0-9:]*\)\].*/\1/'; }
start_a=$(stamp a "learner pid") end_a=$(stamp a "the learner ended")
start_b=$(stamp b "learner pid") end_b=$(stamp b "the learner ended")
[[ -n "$start_a" && -n "$end_a" && -n "$start_b" && -n "$end_b" ]] || fail "job logs lack their timestamps"
[[ ! "$end_b" < "$start_a" && ! "$end_a" < "$start_b" ]] ||
  fail "the jobs did not overlap (a $start_a-$end_a, b $start_b-$end_b)"
echo "jobs overlapped: a $start_a-$end_a, b $start_b-$end_b"

# ---- a bad argument ends the job with a message --------------------------------------------
bad=$(sbatch --parsable --nodes=1 --ntasks-per-node=1 --time=2 --chdir="$tmp" \
  --output="$tmp/job-bad.log" --export="ALL,GWNAV_ROOT=$repo,GWNAV_BIN_DIR=$bin" \
  "$repo/deploy/slurm/gwnav.sbatch" --max-wal-s 10) || fail "sbatch refused the bad job"
deadline=$((SECONDS + 60))
until [[ "$(job_state "$bad")" =~ ^(FAILED|COMPLETED)$ ]]; do
  (( SECONDS < deadline )) || fail "the bad job did not end"; sleep 0.5
done
[[ "$(job_state "$bad")" == FAILED ]] || fail "the bad job did not fail"
grep -q "unknown argument '--max-wal-s'" "$tmp/job-bad.log" || fail "the bad job's log has no message"
pgrep -f "$tmp/run-" > /dev/null && fail "processes of the jobs are still running"
echo "PASS: two concurrent jobs on their own domains, both trained and stopped cleanly; bad argument refused"
