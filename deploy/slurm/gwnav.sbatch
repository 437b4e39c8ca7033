#!/usr/bin/env bash
#SBATCH --job-name=gwnav
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=2
#SBATCH --time=02:00:00
#SBATCH --output=gwnav-%j.log
#SBATCH --signal=B:TERM@180
# A gwnav training cluster as a Slurm job: the learner on the job's first node (where this
# script runs), gw-actor processes with srun on every node of the job (task N is actor N).
#
# Usage (from a gwnav checkout whose build/bin every node can read, e.g. on a shared home):
#   sbatch [--nodes N] [--ntasks-per-node K] [--time T] deploy/slurm/gwnav.sbatch \
#          [--run-dir D] [--config F] [--actor-config F] [--max-wall-s S] [--stop-at-success R]
# The actors are the job's tasks: N nodes x K tasks per node. Defaults: the built-in porcine
# liver configs, run dir runs/slurm-<job id>, GWNAV_ROOT = the directory sbatch was called from.
#
# The DDS domain comes from the job id, so jobs sharing nodes do not hear each other: the 119
# ids 0-100 and 215-232 (101-214 would put DDS ports into Linux's ephemeral range), job id
# modulo 119. Two jobs collide only when their ids differ by a multiple of 119 and they share a
# node. One node: the loopback profile. Several: the multihost profile with every node's address
# (getent), so the nodes must reach each other on those addresses.
# An actor that dies is restarted after 1-30 s (doubling); the learner stopping (--max-wall-s,
# --stop-at-success) ends the job; scancel or the time limit (SIGTERM 180 s before it, from
# --signal) stops the actors and lets the learner write its final checkpoint. A run dir that
# holds checkpoints is resumed.
set -euo pipefail

root=${GWNAV_ROOT:-${SLURM_SUBMIT_DIR:-$PWD}}
bin=${GWNAV_BIN_DIR:-$root/build/bin}
log() { printf '[gwnav-slurm %s] %s\n' "$(date +%H:%M:%S)" "$*"; }
die() { echo "gwnav.sbatch: $*" >&2; exit 2; }

[[ -n "${SLURM_JOB_ID:-}" ]] || die "run it with sbatch (no SLURM_JOB_ID)"
run_dir="" config="$root/deploy/config/learner.pbtxt" actor_config="$root/deploy/config/actor_worker.pbtxt"
learner_flags=()
while [[ $# -gt 0 ]]; do
  [[ $# -ge 2 && "$2" != --* ]] || die "$1 expects a value"
  case "$1" in
    --run-dir) run_dir=$2 ;;
    --config) config=$2 ;;
    --actor-config) actor_config=$2 ;;
    --max-wall-s|--stop-at-success) learner_flags+=("$1" "$2") ;;
    *) die "unknown argument '$1'" ;;
  esac
  shift 2
done
for exe in gw-learner gw-actor; do
  [[ -x "$bin/$exe" ]] || die "$bin/$exe is missing: build gwnav (deploy/setup.sh) or set GWNAV_ROOT"
done
[[ -f "$config" ]] || die "--config: no file '$config'"
[[ -f "$actor_config" ]] || die "--actor-config: no file '$actor_config'"
[[ -n "$run_dir" ]] || run_dir="$root/runs/slurm-$SLURM_JOB_ID"
mkdir -p "$run_dir/logs"
run_dir=$(cd "$run_dir" && pwd)

# ---- the domain and the transport from the job ------------------------------------------------
slot=$(( SLURM_JOB_ID % 119 ))
domain=$(( slot <= 100 ? slot : slot + 114 ))
mapfile -t nodes < <(scontrol show hostnames "${SLURM_JOB_NODELIST:?}")
dds_flags=(--domain "$domain")
if (( ${#nodes[@]} > 1 )); then
  addresses=()
  for node in "${nodes[@]}"; do
    address=$(getent ahostsv4 "$node" | awk 'NR == 1 { print $1 }')
    [[ -n "$address" ]] || die "node $node has no IPv4 address (getent ahostsv4 $node)"
    addresses+=("$address")
  done
  dds_flags+=(--transport multihost --dds-peers "$(IFS=,; echo "${addresses[*]}")")
fi
actors=$(( ${SLURM_NNODES:-1} * ${SLURM_NTASKS_PER_NODE:-1} ))
log "job $SLURM_JOB_ID: domain $domain (from the job id), ${#nodes[@]} node(s) ${nodes[*]}, $actors actors, run dir $run_dir"
"$bin/gw-learner" --config "$config" --print-config > /dev/null
"$bin/gw-actor" --config "$actor_config" --actor-id 0 --print-config > "$run_dir/actor_config.pbtxt"

# ---- the learner here, the actors as the job's tasks -------------------------------------------
mode=(--run-dir "$run_dir")
compgen -G "$run_dir/checkpoints/*.gwck" > /dev/null && mode=(--resume "$run_dir")
"$bin/gw-learner" --config "$config" "${dds_flags[@]}" --progress-period-s 30 "${mode[@]}" \
  "${learner_flags[@]}" >> "$run_dir/logs/learner.log" 2>&1 &
learner=$!
log "learner pid $learner (${mode[0]})"

# Each task runs its actor and restarts it when it dies. Slurm signals every process of a task,
# the actor included, so the trap only ends the loop: a second SIGTERM from here would make the
# actor exit at once instead of stopping cleanly (deploy/runtime/shutdown_signal.h).
actor_loop='
cfg=$1; shift
id=$SLURM_PROCID backoff=1 child=""
trap "stopping=1" TERM INT
stopping=0
while [ $stopping -eq 0 ]; do
  started=$(date +%s)
  "$0" --config "$cfg" "$@" --actor-id "$id" --sim-nice 10 &
  child=$!
  rc=0; wait $child || rc=$?
  while kill -0 $child 2>/dev/null; do wait $child || true; done
  [ $stopping -eq 0 ] || break
  [ $(( $(date +%s) - started )) -ge 60 ] && backoff=1
  echo "[gwnav-slurm] actor $id ended with status $rc: restart in $backoff s" >&2
  sleep $backoff
  backoff=$(( backoff * 2 > 30 ? 30 : backoff * 2 ))
done'
srun --overlap --kill-on-bad-exit=0 --ntasks="$actors" --ntasks-per-node="${SLURM_NTASKS_PER_NODE:-1}" \
  --output="$run_dir/logs/actor-%t.log" --open-mode=append \
  sh -c "$actor_loop" "$bin/gw-actor" "$run_dir/actor_config.pbtxt" "${dds_flags[@]}" &
actors_step=$!
actors_step_id=0  # the job's first and only srun step
log "actors: srun step $SLURM_JOB_ID.$actors_step_id (pid $actors_step), logs $run_dir/logs/actor-N.log"

# SIGTERM to srun itself would make it SIGKILL the tasks; scancel delivers SIGTERM to them, so
# each actor stops cleanly (its unsent episode dropped, its status STOPPING sent).
stop_actors() {
  kill -0 "$actors_step" 2>/dev/null || return 0
  scancel --signal=TERM "$SLURM_JOB_ID.$actors_step_id" 2>/dev/null || true
  local deadline=$((SECONDS + 30))
  while kill -0 "$actors_step" 2>/dev/null && (( SECONDS < deadline )); do sleep 0.5; done
  kill -TERM "$actors_step" 2>/dev/null || true
  wait "$actors_step" 2>/dev/null || true
}
stop() {
  log "stopping: SIGTERM to the actors, then to the learner (final checkpoint)"
  stop_actors
  kill -TERM "$learner" 2>/dev/null || true
  wait "$learner" 2>/dev/null || true
}
trap 'stop; exit 0' TERM INT
rc=0
wait "$learner" || rc=$?
# `wait` also returns when a trapped signal arrives; the trap has then stopped everything.
log "the learner ended with status $rc"
stop_actors
log "done; resume with: sbatch deploy/slurm/gwnav.sbatch --run-dir $run_dir"
exit "$rc"
