#!/usr/bin/env bash
# The testbench: a trained policy driving a guidewire through gw-tracker and gw-manipulator,
# on a real bench or on the digital twin (gw-twin), on the domain of a running training
# cluster or alone.
#
# Usage:
#   deploy/testbench.sh up      [--twin ideal|bench|FILE] [--policy live|FILE] [--domain ID]
#                               [--run-dir D] [--targets-per-branch N | --targets FILE]
#                               [--confirm] [--videos all|failures|none] [--stream-to-learner]
#                               [--serial-device DEV] [--tracker-config F] [--actor-config F]
#                               [--security PKI_DIR]
#   deploy/testbench.sh down    --run-dir D
#   deploy/testbench.sh status  --run-dir D
#   deploy/testbench.sh logs    --run-dir D [--follow]
#   deploy/testbench.sh confirm --run-dir D
#
# up runs in the foreground: with --twin it starts gw-twin (the phantom behind a pseudo-terminal
# D/bench/device, its ground truth in D/twin/), then gw-tracker (its config: frames from the
# twin's FluoroFrame; for a real bench the camera or frame grabber of --tracker-config),
# gw-manipulator (on the twin's terminal or --serial-device), and gw-testbench, which homes the
# manipulator, runs the episodes (default 10 targets per main branch, --policy live: the
# learner on the domain) and writes D/eval/, D/videos/ and D/logs/. When the testbench is done,
# or on Ctrl-C or `down`, everything stops, the wire first: SIGTERM to the testbench (it stops
# the wire), then the manipulator, the tracker, the twin. --confirm: between episodes the
# testbench waits for the operator to put the wire at the start; `confirm` from another shell
# says it is there. Defaults: domain 0 (the cluster's), run dir runs/testbench-<time>.
# --security PKI_DIR: every process on the secure profile (DDS Security) with the certificates of
# PKI_DIR (deploy/pki.sh; README, section "Security"); the cluster it attaches to must be too.
# Exit codes: the testbench's (0 done), 1 a process could not be started, 2 usage.
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin_dir=${GWNAV_BIN_DIR:-$repo_root/build/bin}

usage() { sed -n '2,29p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die_usage() { echo "testbench.sh: $*" >&2; usage >&2; exit 2; }
log() { printf '[testbench %s] %s\n' "$(date +%H:%M:%S)" "$*"; }
source "$repo_root/deploy/lib/processes.sh"

command=${1:-}
[[ -n "$command" ]] || die_usage "no command (up, down, status, logs, confirm)"
shift

twin="" policy="live" domain=0 run_dir="" per_branch="" targets="" confirm=0 videos=all
stream=0 serial_device="" tracker_config="" actor_config="" follow=0 security=""
value_of() {
  [[ $# -ge 2 && -n "$2" && "$2" != --* ]] || die_usage "$1 expects a value"
  printf '%s' "$2"
}
while [[ $# -gt 0 ]]; do
  case "$1" in
    --twin|--policy|--domain|--run-dir|--targets-per-branch|--targets|--videos|--serial-device|--tracker-config|--actor-config|--security)
      value=$(value_of "$@") || exit 2
      case "$1" in
        --twin) twin=$value ;;
        --policy) policy=$value ;;
        --domain) domain=$value ;;
        --run-dir) run_dir=$value ;;
        --targets-per-branch) per_branch=$value ;;
        --targets) targets=$value ;;
        --videos) videos=$value ;;
        --serial-device) serial_device=$value ;;
        --tracker-config) tracker_config=$value ;;
        --actor-config) actor_config=$value ;;
        --security) security=$value ;;
      esac
      shift 2 ;;
    --confirm) confirm=1; shift ;;
    --stream-to-learner) stream=1; shift ;;
    --follow) follow=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) die_usage "unknown argument '$1'" ;;
  esac
done
[[ "$domain" =~ ^[0-9]+$ && "$domain" -le 232 ]] ||
  die_usage "--domain expects an integer in 0..232, got '$domain'"
dds_args_for "$domain" "$security" || exit 2

# How long each process gets to stop after SIGTERM before SIGKILL.
stop_s=20

need_run_dir() {
  [[ -n "$run_dir" ]] || die_usage "$command needs --run-dir D"
  [[ -d "$run_dir/testbench" ]] ||
    { echo "testbench.sh: $run_dir is not a testbench run dir (no testbench/)" >&2; exit 2; }
}
# The processes in the order they stop: the wire first.
stop_order=(testbench manipulator tracker twin)

stop_recorded() {
  local k p
  for k in "${stop_order[@]}"; do
    p=$(pid_of "$run_dir/testbench/$k.pid")
    [[ -n "$p" ]] && { log "stopping $k (pid $p)"; stop_pids "$stop_s" "$p"; }
    rm -f "$run_dir/testbench/$k.pid"
  done
  clean_shm
}

case "$command" in
  down)
    need_run_dir
    supervisor=$(pid_of "$run_dir/testbench/supervisor.pid")
    if alive "$supervisor"; then
      log "stopping the testbench of $run_dir (supervisor pid $supervisor)"
      kill -TERM "$supervisor"
      deadline=$((SECONDS + 4 * stop_s + 10))
      while alive "$supervisor" && (( SECONDS < deadline )); do sleep 0.2; done
    fi
    stop_recorded  # what a killed or stuck supervisor left
    rm -f "$run_dir/testbench/supervisor.pid"
    log "stopped"
    exit 0 ;;
  status)
    need_run_dir
    for k in supervisor "${stop_order[@]}"; do
      p=$(pid_of "$run_dir/testbench/$k.pid")
      if alive "$p"; then echo "$k: running (pid $p)"; else echo "$k: not running"; fi
    done
    if [[ -f "$run_dir/logs/testbench.log" ]]; then
      echo "latest episode:"
      grep -E '\] episode [0-9]+ \(' "$run_dir/logs/testbench.log" | tail -1 || echo "(none yet)"
    fi
    exit 0 ;;
  logs)
    need_run_dir
    if (( follow )); then exec tail -n 20 -F "$run_dir"/logs/*.log; fi
    tail -n 20 "$run_dir"/logs/*.log
    exit 0 ;;
  confirm)
    need_run_dir
    [[ -p "$run_dir/testbench/confirm" ]] ||
      { echo "testbench.sh: $run_dir was not started with --confirm" >&2; exit 2; }
    alive "$(pid_of "$run_dir/testbench/testbench.pid")" ||
      { echo "testbench.sh: the testbench of $run_dir is not running" >&2; exit 1; }
    echo > "$run_dir/testbench/confirm"
    log "confirmed: the next episode starts"
    exit 0 ;;
  up) ;;
  *) die_usage "unknown command '$command'" ;;
esac

# ---- up ------------------------------------------------------------------------------------
for exe in gw-tracker gw-manipulator gw-testbench ${twin:+gw-twin}; do
  [[ -x "$bin_dir/$exe" ]] ||
    { echo "testbench.sh: $bin_dir/$exe is missing: run deploy/setup.sh first" >&2; exit 1; }
done
[[ -n "$twin" || -n "$serial_device" ]] ||
  die_usage "a real bench needs --serial-device DEV (the manipulator's port), or choose --twin"
[[ -n "$twin" && -n "$serial_device" ]] && die_usage "--twin and --serial-device exclude each other"
[[ -n "$per_branch" && -n "$targets" ]] && die_usage "give --targets-per-branch or --targets, not both"
[[ -n "$run_dir" ]] || run_dir="runs/testbench-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$run_dir/logs" "$run_dir/testbench"
run_dir=$(cd "$run_dir" && pwd)
absolute() { [[ -z "$1" ]] && return 0; (cd "$(dirname "$1")" && printf '%s/%s' "$(pwd)" "$(basename "$1")"); }
tracker_config=$(absolute "$tracker_config")
actor_config=$(absolute "$actor_config")
targets=$(absolute "$targets")
[[ "$policy" == live ]] || policy=$(absolute "$policy")

old=$(pid_of "$run_dir/testbench/supervisor.pid")
if alive "$old"; then echo "testbench.sh: a testbench already runs in $run_dir (pid $old)" >&2; exit 1; fi
record_pid $$ "$run_dir/testbench/supervisor.pid"

declare -A pid=()
testbench_rc=""
shutdown() {
  local k
  for k in "${stop_order[@]}"; do
    [[ -n "${pid[$k]:-}" ]] && alive "${pid[$k]}" && { log "stopping $k"; stop_pids "$stop_s" "${pid[$k]}"; }
    rm -f "$run_dir/testbench/$k.pid"
  done
  rm -f "$run_dir/testbench/supervisor.pid" "$run_dir/testbench/confirm"
  clean_shm
  log "stopped; report in $run_dir/eval/, videos in $run_dir/videos/"
  exit "${testbench_rc:-0}"
}
trap shutdown INT TERM
# start NAME ARGS...: a process with its log and pid file, in a session of its own: a signal to
# this script's process group (a terminal, timeout, a service manager) reaches this script only,
# which then stops the processes in their order, the wire first. (A process that got that
# signal too would take this script's SIGTERM as a second one and stop at once, its report
# unwritten.)
start() {
  local name=$1; shift
  setsid "$@" >>"$run_dir/logs/$name.log" 2>&1 &
  pid[$name]=$!
  record_pid "${pid[$name]}" "$run_dir/testbench/$name.pid"
  log "$name started (pid ${pid[$name]})"
}
# wait_for NAME SECONDS TEST...: until TEST succeeds, NAME dies (exit 1) or the time is up.
wait_for() {
  local name=$1 wait_s=$2; shift 2
  local deadline=$((SECONDS + wait_s))
  until "$@"; do
    alive "${pid[$name]}" || { log "$name ended early: see $run_dir/logs/$name.log"; testbench_rc=1; shutdown; }
    (( SECONDS < deadline )) || { log "$name not ready in ${wait_s} s: see $run_dir/logs/$name.log"; testbench_rc=1; shutdown; }
    sleep 0.2
  done
}

actor_args=()
[[ -n "$actor_config" ]] && actor_args=(--config "$actor_config")
device=$serial_device
log "run dir $run_dir, domain $domain${security:+ (secure)}, ${twin:+twin ($twin gaps), }policy $policy"
if [[ -n "$twin" ]]; then
  device="$run_dir/bench/device"
  mkdir -p "$run_dir/bench"
  start twin "$bin_dir/gw-twin" "${actor_args[@]}" "${dds_args[@]}" --gaps "$twin" \
    --link "$device" --run-dir "$run_dir/twin"
  wait_for twin 30 test -e "$device"
fi
tracker_args=(run "${dds_args[@]}")
[[ -n "$tracker_config" ]] && tracker_args=(--config "$tracker_config" "${tracker_args[@]}")
start tracker "$bin_dir/gw-tracker" "${tracker_args[@]}"
start manipulator "$bin_dir/gw-manipulator" "${dds_args[@]}" --serial-device "$device"

testbench_args=("${actor_args[@]}" "${dds_args[@]}" --policy "$policy" --run-dir "$run_dir"
                --videos "$videos")
[[ -n "$per_branch" ]] && testbench_args+=(--targets-per-branch "$per_branch")
[[ -n "$targets" ]] && testbench_args+=(--targets "$targets")
[[ -n "$twin" ]] && testbench_args+=(--twin-run-dir "$run_dir/twin")
(( stream )) && testbench_args+=(--stream-to-learner)
if (( confirm )); then
  # Opened read-write as the testbench's stdin: it never sees an end of input between two
  # confirmations, and `confirm` can always open it to write.
  rm -f "$run_dir/testbench/confirm"
  mkfifo "$run_dir/testbench/confirm"
  testbench_args+=(--confirm)
  setsid "$bin_dir/gw-testbench" "${testbench_args[@]}" <>"$run_dir/testbench/confirm" \
    >>"$run_dir/logs/testbench.log" 2>&1 &
  pid[testbench]=$!
  record_pid "${pid[testbench]}" "$run_dir/testbench/testbench.pid"
  log "testbench started (pid ${pid[testbench]}); confirm each start with: $0 confirm --run-dir $run_dir"
else
  start testbench "$bin_dir/gw-testbench" "${testbench_args[@]}"
fi

# Supervise: the testbench's end ends the run; another process's end is a failure of the bench
# (the testbench sees it too, and its episodes say so).
last_line=""
while true; do
  if ! alive "${pid[testbench]}"; then
    testbench_rc=0; wait "${pid[testbench]}" 2>/dev/null || testbench_rc=$?
    log "the testbench finished (exit $testbench_rc)"
    sed -n '/main branch/,$p' "$run_dir/logs/testbench.log" | grep -v '^\[' || true
    shutdown
  fi
  for k in twin tracker manipulator; do
    if [[ -n "${pid[$k]:-}" ]] && ! alive "${pid[$k]}"; then
      log "$k ended: see $run_dir/logs/$k.log"
      pid[$k]=""
    fi
  done
  line=$(grep -E '\] episode [0-9]+ \(' "$run_dir/logs/testbench.log" 2>/dev/null | tail -1 || true)
  if [[ -n "$line" && "$line" != "$last_line" ]]; then log "${line#*\] }"; last_line=$line; fi
  sleep 1 &
  wait $! || true
done
