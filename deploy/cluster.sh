#!/usr/bin/env bash
# A training cluster: one gw-learner and N gw-actor processes on one DDS domain, supervised,
# loopback-only unless the configs choose another transport profile or --hosts spreads it over
# several machines.
#
# Usage:
#   deploy/cluster.sh up     [--actors N | --hosts FILE [--remote-shell CMD]] [--config F]
#                            [--actor-config F] [--run-dir D] [--domain ID] [--max-wall-s S]
#                            [--stop-at-success R] [--security PKI_DIR] [--sim-nice N]
#   deploy/cluster.sh down   --run-dir D
#   deploy/cluster.sh status --run-dir D
#   deploy/cluster.sh logs   --run-dir D [--follow]
#
# up runs in the foreground: it starts the learner and the actors (defaults: 15 actors, the
# built-in porcine liver model of deploy/config/*.pbtxt, run dir runs/cluster-<time>, domain 0),
# restarts a process that dies with a back-off (1 s doubling to 30 s, back to 1 s once the
# process has run for 60 s), keeps one log per process in D/logs/, and prints a status line
# every 5 s. A run dir that already holds checkpoints is resumed. Ctrl-C (or `down` from
# another shell) stops it cleanly: SIGTERM to every process, the learner's final checkpoint
# (down waits for it), no process and no /dev/shm file left behind. Pid files
# (D/cluster/*.pid) hold "PID START_TIME": a pid is signalled only while the process with that
# pid is the one that was started, so a stale file never hits another process.
# --security PKI_DIR runs every process on the secure profile (DDS Security) with the
# certificates of PKI_DIR (deploy/pki.sh; README, section "Security").
# --hosts FILE runs the learner here, on the file's first host, and the file's actors on its
# hosts (deploy/lib/hosts.sh describes the file), all on the multihost transport profile; the
# remote ones through --remote-shell (default $GWNAV_REMOTE_SHELL, else ssh in batch mode),
# their logs in D/logs/ like the local ones. Every host is checked before anything starts.
# --sim-nice N (0-19, default 19) is the nice value of every actor's simulation thread (below).
# Exit codes: 0 stopped cleanly, 1 a process could not be started or stopped, 2 usage.
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin_dir=${GWNAV_BIN_DIR:-$repo_root/build/bin}

usage() { sed -n '2,30p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die_usage() { echo "cluster.sh: $*" >&2; usage >&2; exit 2; }
log() { printf '[cluster %s] %s\n' "$(date +%H:%M:%S)" "$*"; }

command=${1:-}
[[ -n "$command" ]] || die_usage "no command (up, down, status, logs)"
shift

actors=15
config="$repo_root/deploy/config/learner.pbtxt"
actor_config="$repo_root/deploy/config/actor_worker.pbtxt"
run_dir=""
domain=0
max_wall_s=""
stop_at_success=""
security=""
hosts_file=""
actors_given=0
remote_shell_text=${GWNAV_REMOTE_SHELL:-ssh -o BatchMode=yes -o ConnectTimeout=5 -o ServerAliveInterval=5 -o ServerAliveCountMax=3}
follow=0
sim_nice=19
# The value of flag $1, which must follow it ($2 is "" when it is missing).
value_of() {
  [[ $# -ge 2 && -n "$2" && "$2" != --* ]] || die_usage "$1 expects a value"
  printf '%s' "$2"
}
while [[ $# -gt 0 ]]; do
  case "$1" in
    --actors|--config|--actor-config|--run-dir|--domain|--max-wall-s|--stop-at-success|--security|--hosts|--remote-shell|--sim-nice)
      value=$(value_of "$@") || exit 2
      case "$1" in
        --actors) actors=$value; actors_given=1 ;;
        --hosts) hosts_file=$value ;;
        --remote-shell) remote_shell_text=$value ;;
        --config) config=$value ;;
        --actor-config) actor_config=$value ;;
        --run-dir) run_dir=$value ;;
        --domain) domain=$value ;;
        --max-wall-s) max_wall_s=$value ;;
        --stop-at-success) stop_at_success=$value ;;
        --security) security=$value ;;
        --sim-nice) sim_nice=$value ;;
      esac
      shift 2 ;;
    --follow) follow=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) die_usage "unknown argument '$1'" ;;
  esac
done

[[ "$actors" =~ ^[0-9]+$ && "$actors" -ge 1 && "$actors" -le 200 ]] ||
  die_usage "--actors expects an integer in 1..200, got '$actors'"
[[ -z "$hosts_file" || "$command" == up ]] || die_usage "--hosts belongs to up"
[[ "$sim_nice" =~ ^[0-9]+$ && "$sim_nice" -le 19 ]] ||
  die_usage "--sim-nice expects an integer in 0..19, got '$sim_nice'"
[[ "$domain" =~ ^[0-9]+$ && "$domain" -le 232 ]] ||
  die_usage "--domain expects an integer in 0..232, got '$domain'"

# How long `up` gives the actors and then the learner (its final checkpoint and export) to stop
# after SIGTERM; `down` waits for both and a margin before it signals anything itself.
actor_stop_s=20
learner_stop_s=120

# alive, pid files (record_pid, pid_of), stop_pids, clean_shm: shared with testbench.sh.
source "$repo_root/deploy/lib/processes.sh"
dds_args_for "$domain" "$security" || exit 2

# ---- several machines: the hosts file decides where the actors run -------------------------
source "$repo_root/deploy/lib/hosts.sh"
read -r -a remote_shell <<< "$remote_shell_text"
if [[ -n "$hosts_file" && "$command" == up ]]; then
  (( actors_given )) && die_usage "--actors and --hosts: the hosts file says how many actors run where"
  [[ -z "$security" ]] || die_usage "--security and --hosts: Fast DDS 2.9 here has no secure" \
    "multi-host profile yet (README, \"Many machines\")"
  (( ${#remote_shell[@]} > 0 )) || die_usage "--remote-shell expects a command"
  parse_hosts "$hosts_file" || exit 2
  actors=0
  for n in "${host_actors[@]}"; do actors=$((actors + n)); done
  bin_dir=${host_bins[0]}
  dds_args+=(--transport multihost --dds-peers "$(host_peer_list)")
fi

# ---- down / status / logs: act on a running (or finished) cluster's run dir ----------------
need_run_dir() {
  [[ -n "$run_dir" ]] || die_usage "$command needs --run-dir D"
  [[ -d "$run_dir/cluster" ]] || { echo "cluster.sh: $run_dir is not a cluster run dir (no cluster/)" >&2; exit 2; }
}

case "$command" in
  down)
    need_run_dir
    supervisor=$(pid_of "$run_dir/cluster/supervisor.pid")
    if alive "$supervisor"; then
      log "stopping the cluster of $run_dir (supervisor pid $supervisor)"
      kill -TERM "$supervisor"
      # The supervisor stops the actors, then waits for the learner's final checkpoint.
      deadline=$((SECONDS + actor_stop_s + learner_stop_s + 10))
      while alive "$supervisor" && (( SECONDS < deadline )); do sleep 0.2; done
    fi
    # Whatever the supervisor left (it was killed, or it is stuck): only processes that are
    # still the ones the pid files recorded.
    # Remote actors first: a holder that ends closes its actor's stdin, which stops that actor.
    holders=()
    for f in "$run_dir"/cluster/*.holder.pid; do
      [[ -f "$f" ]] || continue
      p=$(pid_of "$f"); [[ -n "$p" ]] && holders+=("$p")
    done
    (( ${#holders[@]} )) && stop_pids 5 "${holders[@]}"
    left=()
    for f in "$run_dir"/cluster/*.pid; do
      [[ -f "$f" ]] || continue
      p=$(pid_of "$f")
      if [[ -n "$p" ]]; then left+=("$p"); else log "$(basename "$f"): not running"; fi
    done
    stop_pids "$learner_stop_s" "${left[@]}"
    rm -f "$run_dir"/cluster/*.pid "$run_dir"/cluster/*.stdin
    clean_shm
    log "stopped"
    exit 0 ;;
  status)
    need_run_dir
    supervisor=$(pid_of "$run_dir/cluster/supervisor.pid")
    alive "$supervisor" && echo "supervisor: running (pid $supervisor)" || echo "supervisor: not running"
    learner=$(pid_of "$run_dir/cluster/learner.pid")
    alive "$learner" && echo "learner: running (pid $learner)" || echo "learner: not running"
    n=0; up=0
    for f in "$run_dir"/cluster/actor-*.pid; do
      [[ -f "$f" ]] || continue
      n=$((n + 1)); alive "$(pid_of "$f")" && up=$((up + 1))
    done
    echo "actors: $up of $n running"
    if [[ -f "$run_dir/cluster/hosts.txt" ]]; then
      echo "hosts (cluster/hosts.txt; remote actors are counted by their remote shell):"
      sed 's/^/  /' "$run_dir/cluster/hosts.txt"
    fi
    if [[ -f "$run_dir/metrics.csv" ]]; then
      echo "latest metrics (metrics.csv):"
      head -1 "$run_dir/metrics.csv"; tail -1 "$run_dir/metrics.csv"
    fi
    exit 0 ;;
  logs)
    need_run_dir
    if (( follow )); then exec tail -n 20 -F "$run_dir"/logs/*.log; fi
    tail -n 20 "$run_dir"/logs/*.log
    exit 0 ;;
  up) ;;
  *) die_usage "unknown command '$command'" ;;
esac

# ---- up ------------------------------------------------------------------------------------
# With --hosts, check_hosts below looks for them on every host, the first one included.
for exe in gw-learner gw-actor; do
  [[ -n "$hosts_file" || -x "$bin_dir/$exe" ]] ||
    { echo "cluster.sh: $bin_dir/$exe is missing: run deploy/setup.sh first" >&2; exit 1; }
done
[[ -f "$config" ]] || die_usage "--config: no file '$config'"
[[ -f "$actor_config" ]] || die_usage "--actor-config: no file '$actor_config'"
[[ -n "$run_dir" ]] || run_dir="runs/cluster-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$run_dir/logs" "$run_dir/cluster"
run_dir=$(cd "$run_dir" && pwd)
config=$(cd "$(dirname "$config")" && pwd)/$(basename "$config")
actor_config=$(cd "$(dirname "$actor_config")" && pwd)/$(basename "$actor_config")

old=$(pid_of "$run_dir/cluster/supervisor.pid")
if alive "$old"; then echo "cluster.sh: a cluster already runs in $run_dir (pid $old)" >&2; exit 1; fi
if [[ -n "$hosts_file" ]]; then
  log "checking the ${#host_names[@]} hosts of $hosts_file"
  check_hosts || { echo "cluster.sh: nothing was started" >&2; exit 1; }
fi
record_pid $$ "$run_dir/cluster/supervisor.pid"

# Catch a config error before anything starts (both print file:line:col messages). The
# actors' effective config goes into the run dir (the learner writes its own, config.pbtxt), so
# that gw-eval --run-dir evaluates under the simulator and view the policy was trained with.
"$bin_dir/gw-learner" --config "$config" --print-config >/dev/null
"$bin_dir/gw-actor" --config "$actor_config" --actor-id 0 --print-config \
  > "$run_dir/actor_config.pbtxt.tmp"
mv "$run_dir/actor_config.pbtxt.tmp" "$run_dir/actor_config.pbtxt"

learner_args=(--config "$config" "${dds_args[@]}" --progress-period-s 5)
[[ -n "$max_wall_s" ]] && learner_args+=(--max-wall-s "$max_wall_s")
[[ -n "$stop_at_success" ]] && learner_args+=(--stop-at-success "$stop_at_success")

has_checkpoint() { compgen -G "$run_dir/checkpoints/*.gwck" >/dev/null; }

declare -A pid backoff next_start started_at holder
# Which host each actor runs on (an index into host_*; 0 = this machine, also without --hosts).
actor_host=()
if [[ -n "$hosts_file" ]]; then
  for h in "${!host_names[@]}"; do
    for ((k = 0; k < ${host_actors[$h]}; k++)); do actor_host+=("$h"); done
  done
  : > "$run_dir/cluster/hosts.txt"
  next=0
  for h in "${!host_names[@]}"; do
    n=${host_actors[$h]}
    ids="none"; (( n > 0 )) && ids="$next-$((next + n - 1))"
    printf '%s %s actors %s%s\n' "${host_names[$h]}" "${host_addresses[$h]}" "$ids" \
      "$( (( h == 0 )) && echo ' (learner)')" >> "$run_dir/cluster/hosts.txt"
    next=$((next + n))
  done
else
  for ((k = 0; k < actors; k++)); do actor_host+=(0); done
fi
# A process that has run this long is stable: its next restart waits 1 s again.
stable_after_s=${GWNAV_CLUSTER_STABLE_S:-60}
start_learner() {
  local mode=(--run-dir "$run_dir")
  has_checkpoint && mode=(--resume "$run_dir")
  "$bin_dir/gw-learner" "${learner_args[@]}" "${mode[@]}" >>"$run_dir/logs/learner.log" 2>&1 &
  pid[learner]=$!
  started_at[learner]=$SECONDS
  record_pid "${pid[learner]}" "$run_dir/cluster/learner.pid"
  log "learner started (pid ${pid[learner]}, ${mode[0]} $run_dir)"
}
start_actor() {
  # Simulation threads run at nice --sim-nice (19): the learner is the one process every actor
  # waits for (its rate limiter paces them), so it must not share a core with its own actors.
  # CFS balances weight, not threads: at nice 10 (weight 110 against the learner's 1024) 15
  # actors weigh 1650, so about 3 of them shared the learner's core and its training thread got
  # 75-76 % of it; at 19 (weight 15) they weigh 225, and it got 85-86 % and made 13 % more
  # updates (tests/bench/cluster_bench.sh, README "Benchmarks").
  # The actors' DDS and heartbeat threads stay at 0 (weights arrive promptly).
  local i=$1 h=${actor_host[$1]}
  if (( h > 0 )); then start_remote_actor "$i" "$h"; return; fi
  "$bin_dir/gw-actor" --config "$actor_config" "${dds_args[@]}" --actor-id "$i" \
    --sim-nice "$sim_nice" >>"$run_dir/logs/actor-$i.log" 2>&1 &
  pid[actor-$i]=$!
  started_at[actor-$i]=$SECONDS
  record_pid "${pid[actor-$i]}" "$run_dir/cluster/actor-$i.pid"
}
# A remote actor: the remote shell's pid stands for it; a holder keeps its stdin open.
start_remote_actor() {
  local i=$1 h=$2 fifo="$run_dir/cluster/actor-$1.stdin"
  stop_holder "$i"
  [[ -p "$fifo" ]] || { rm -f "$fifo"; mkfifo "$fifo"; }
  local command
  command=$(remote_actor_command "${host_bins[$h]}" "$run_dir/actor_config.pbtxt" "$domain-$i" \
    "${dds_args[@]}" --actor-id "$i" --sim-nice "$sim_nice")
  echo "[cluster $(date +%H:%M:%S)] actor $i on ${host_names[$h]} (${host_addresses[$h]})" \
    >> "$run_dir/logs/actor-$i.log"
  "${remote_shell[@]}" "${host_names[$h]}" "$command" < "$fifo" >>"$run_dir/logs/actor-$i.log" 2>&1 &
  pid[actor-$i]=$!
  sleep 2147483647 > "$fifo" &
  holder[actor-$i]=$!
  started_at[actor-$i]=$SECONDS
  record_pid "${pid[actor-$i]}" "$run_dir/cluster/actor-$i.pid"
  record_pid "${holder[actor-$i]}" "$run_dir/cluster/actor-$i.holder.pid"
}
stop_holder() {
  local p=${holder[actor-$1]:-}
  if alive "$p"; then kill -TERM "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; fi
  holder[actor-$1]=""
}

stopping=0
shutdown() {
  stopping=1
  log "stopping: SIGTERM to the actors and the learner (final checkpoint)"
  local actor_pids=() k
  # A remote actor stops when its holder ends (its stdin closes); its remote shell ends after
  # it, with its last log lines. A local one gets SIGTERM. Both get actor_stop_s.
  for k in "${!holder[@]}"; do stop_holder "${k#actor-}"; done
  for k in "${!pid[@]}"; do
    [[ $k == actor-* ]] || continue
    actor_pids+=("${pid[$k]}")
    if (( ${actor_host[${k#actor-}]} == 0 )) && alive "${pid[$k]}"; then
      kill -TERM "${pid[$k]}" 2>/dev/null || true
    fi
  done
  local deadline=$((SECONDS + actor_stop_s)) any=1 p
  while (( any && SECONDS < deadline )); do
    any=0
    for p in "${actor_pids[@]}"; do alive "$p" && any=1; done
    (( any )) && sleep 0.2
  done
  stop_pids 2 "${actor_pids[@]}"
  stop_pids "$learner_stop_s" "${pid[learner]:-}"
  rm -f "$run_dir"/cluster/*.pid "$run_dir"/cluster/*.stdin
  clean_shm
  log "stopped; resume with: deploy/cluster.sh up --run-dir $run_dir"
  exit 0
}
trap shutdown INT TERM

log "run dir $run_dir, domain $domain, $actors actors, logs in $run_dir/logs/"
[[ -n "$hosts_file" ]] && log "hosts: $(paste -sd';' "$run_dir/cluster/hosts.txt")"
start_learner
for ((i = 0; i < actors; i++)); do start_actor "$i"; backoff[actor-$i]=1; next_start[actor-$i]=0; done
backoff[learner]=1; next_start[learner]=0
log "$actors actors started"

# The columns of metrics.csv's newest row by header name, as "name=value" lines.
metrics_fields() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) name[i] = $i; next }
           { last = $0 }
           END { if (last == "") exit; n = split(last, v, ",");
                 for (i = 1; i <= n; ++i) print name[i] "=" v[i] }' "$run_dir/metrics.csv" 2>/dev/null
}

status_line() {
  local live=0 k
  for k in "${!pid[@]}"; do [[ $k == actor-* ]] && alive "${pid[$k]}" && live=$((live + 1)); done
  local -A m=()
  local line
  while IFS= read -r line; do m[${line%%=*}]=${line#*=}; done < <(metrics_fields)
  if [[ -z "${m[training_env_steps]:-}" ]]; then
    log "actors $live/$actors running | learner starting"
    return
  fi
  local steps=${m[training_env_steps]} sps=${m[env_steps_per_s]:-?} updates=${m[updates]:-?}
  local ups=${m[updates_per_s]:-?} replay=${m[replay_transitions]:-?} eval=${m[eval_success_rate]:--1}
  local eval_text="-"
  [[ "$eval" != -1* ]] && eval_text=$(awk -v e="$eval" 'BEGIN { printf "%.1f %%", 100 * e }')
  log "$(printf 'success %s | env steps %s (%s/s) | updates %s (%s/s) | replay %s | actors %d/%d' \
    "$eval_text" "$steps" "$sps" "$updates" "$ups" "$replay" "$live" "$actors")"
}

last_status=$SECONDS
while true; do
  now=$SECONDS
  for k in "${!pid[@]}"; do
    [[ -z "${pid[$k]}" ]] && continue  # waiting for its restart
    if alive "${pid[$k]}"; then
      if (( ${backoff[$k]} > 1 && now - ${started_at[$k]} >= stable_after_s )); then
        backoff[$k]=1
        log "$k has run ${stable_after_s} s: its restart back-off is 1 s again"
      fi
      continue
    fi
    (( stopping )) && continue
    rc=0; wait "${pid[$k]}" 2>/dev/null || rc=$?
    if [[ $k == learner && $rc -eq 0 ]]; then
      # It reached a stop condition (--max-wall-s, --stop-at-success): the run is over.
      log "the learner finished (exit 0)"
      shutdown
    fi
    if (( ${next_start[$k]} == 0 )); then
      next_start[$k]=$((now + ${backoff[$k]}))
      log "$k (pid ${pid[$k]}) ended with status $rc: restart in ${backoff[$k]} s (log $run_dir/logs/$k.log)"
      pid[$k]=""  # not alive: waits for its restart time
    fi
  done
  for k in "${!next_start[@]}"; do
    if (( ${next_start[$k]} > 0 && now >= ${next_start[$k]} )); then
      next_start[$k]=0
      backoff[$k]=$(( ${backoff[$k]} * 2 > 30 ? 30 : ${backoff[$k]} * 2 ))
      if [[ $k == learner ]]; then start_learner; else start_actor "${k#actor-}"; log "$k restarted (pid ${pid[$k]})"; fi
    fi
  done
  if (( now - last_status >= 5 )); then status_line; last_status=$now; fi
  sleep 1 &
  wait $! || true
done
