# Process supervision helpers shared by deploy/cluster.sh and deploy/testbench.sh (sourced;
# the caller defines log()). Pid files hold "PID START_TIME": a pid is signalled only while the
# process with that pid is the one that was started, so a stale file never hits another process.

alive() { [[ -n "${1:-}" ]] && kill -0 "$1" 2>/dev/null; }
# The start time of process $1 in clock ticks since boot (/proc/PID/stat field 22), or "".
start_time() {
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 0
  stat=${stat##*) }           # the fields after the command name, which may hold spaces
  set -- $stat
  printf '%s' "${20}"         # field 22 of the whole line is field 20 after the name
}
record_pid() { echo "$1 $(start_time "$1")" > "$2"; }  # record_pid PID FILE
# The pid a pid file records, if that process still runs and is the one recorded; else "".
pid_of() {
  [[ -f "$1" ]] || return 0
  local pid started
  read -r pid started < "$1" || true
  [[ "$pid" =~ ^[0-9]+$ ]] || return 0
  [[ -n "$started" && "$(start_time "$pid")" == "$started" ]] && printf '%s' "$pid"
  return 0
}

stop_pids() {  # SIGTERM, wait up to $1 s, then SIGKILL what is left
  local wait_s=$1; shift
  local pids=("$@") p
  for p in "${pids[@]}"; do alive "$p" && kill -TERM "$p" 2>/dev/null || true; done
  local deadline=$((SECONDS + wait_s))
  while (( SECONDS < deadline )); do
    local any=0
    for p in "${pids[@]}"; do alive "$p" && any=1; done
    (( any )) || return 0
    sleep 0.2
  done
  for p in "${pids[@]}"; do
    if alive "$p"; then log "pid $p did not stop in ${wait_s} s: SIGKILL"; kill -KILL "$p" 2>/dev/null || true; fi
  done
}

clean_shm() {
  # Shared-memory segments of crashed participants (Fast DDS's own tool removes only unused ones).
  if command -v fastdds >/dev/null 2>&1; then fastdds shm clean >/dev/null 2>&1 || true; fi
}

# dds_args_for DOMAIN [PKI_DIR]: sets the array dds_args to the DDS flags of every process:
# the domain, and with a PKI folder (deploy/pki.sh) the secure profile with that folder.
# Returns 1 when PKI_DIR is no PKI folder.
dds_args_for() {
  dds_args=(--domain "$1")
  [[ -n "${2:-}" ]] || return 0
  if [[ ! -f "$2/identity_ca.pem" || ! -f "$2/permissions.p7s" ]]; then
    echo "--security: $2 is no PKI folder (make one with deploy/pki.sh create --out $2)" >&2
    return 1
  fi
  dds_args+=(--transport secure --security-dir "$(cd "$2" && pwd)")
}
