#!/usr/bin/env bash
# How much of its own speed the learner keeps inside a running training cluster: learner_bench's
# DDPG updates/s on an idle machine first, then the default cluster (deploy/cluster.sh, default
# configs, --actors N) measured over --seconds S after --warmup-s W seconds:
#   updates/s and env steps/s             from the learner's metrics.csv (first and last row of
#                                         the window)
#   in-cluster share                      updates/s as a percentage of learner_bench's
#   learner CPU                           the learner's training thread (its main thread) and its
#                                         other threads (Fast DDS receive and event threads), in
#                                         % of one core, from /proc/PID/task/*/stat; how often
#                                         the training thread was preempted (involuntary context
#                                         switches) and how often it gave up the CPU itself
#                                         (voluntary: it waited for data or a lock) per second
#   loopback traffic                      UDP datagrams/s and MB/s over lo, the whole machine
#                                         (/proc/net/snmp, /proc/net/dev)
#   intake closings                       times the learner closed gw/rl/IngestGate (its log)
# Usage: tests/bench/cluster_bench.sh [--actors N] [--warmup-s W] [--seconds S] [--domain ID]
#                                     [--sim-nice N] [--skip-learner-bench]
# --sim-nice goes to cluster.sh (the actors' simulation threads; its default when not given).
# GWNAV_BIN_DIR picks the binaries (default build/bin), so an older build runs side by side.
# Prints one line per figure and a summary; leaves nothing behind (its run dir is a temp folder).
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin_dir=${GWNAV_BIN_DIR:-$repo_root/build/bin}
actors=15 warmup_s=120 seconds=180 domain=85 skip_learner_bench=0 sim_nice=()
value_of() { [[ $# -ge 2 && -n "$2" ]] || { echo "cluster_bench.sh: $1 expects a value" >&2; exit 2; }; }
while (( $# )); do
  case $1 in
    --actors|--warmup-s|--seconds|--domain|--sim-nice)
      value_of "$@"
      case $1 in
        --actors) actors=$2 ;; --warmup-s) warmup_s=$2 ;; --seconds) seconds=$2 ;;
        --domain) domain=$2 ;; --sim-nice) sim_nice=(--sim-nice "$2") ;;
      esac
      shift 2 ;;
    --skip-learner-bench) skip_learner_bench=1; shift ;;
    -h|--help) sed -n '2,21p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "cluster_bench.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
for n in "$actors" "$warmup_s" "$seconds" "$domain"; do
  [[ $n =~ ^[0-9]+$ ]] || { echo "cluster_bench.sh: '$n' is not a whole number" >&2; exit 2; }
done
(( seconds > 0 )) || { echo "cluster_bench.sh: --seconds must be > 0" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/cluster_bench.XXXXXX")
cluster_pid=""
cleanup() {
  if [[ -n "$cluster_pid" ]]; then
    kill -TERM "$cluster_pid" 2>/dev/null || true
    wait "$cluster_pid" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

bench_updates=""
if (( ! skip_learner_bench )); then
  json=$("$bin_dir/learner_bench" --seconds 10 | tail -1)
  bench_updates=$(grep -o '"updates_per_s": *[0-9.]*' <<< "$json" | grep -o '[0-9.]*$')
  echo "learner_bench (idle machine): $bench_updates updates/s"
fi

run="$work/run"
echo "cluster: $actors actors, domain $domain, binaries $bin_dir, ${sim_nice[*]:-default sim nice};" \
  "$seconds s measured after $warmup_s s"
"$repo_root/deploy/cluster.sh" up --actors "$actors" --domain "$domain" --run-dir "$run" \
  --max-wall-s $((warmup_s + seconds + 60)) "${sim_nice[@]}" > "$work/cluster.log" 2>&1 &
cluster_pid=$!

# The newest metrics row: wall_s, training env steps + evaluation env steps, updates.
newest() { tail -1 "$run/metrics.csv" | awk -F, '{ print $1, $2 + $3, $5 }'; }
# CPU ticks of the learner's main thread, and of all its threads.
learner_ticks() {
  local pid=$1 main=0 all=0 t ticks
  for t in /proc/"$pid"/task/*; do
    ticks=$(awk '{ sub(/^.*\) /, ""); print $12 + $13 }' "$t/stat" 2>/dev/null) || continue
    all=$((all + ticks))
    [[ ${t##*/} == "$pid" ]] && main=$ticks
  done
  echo "$main $all"
}
# Context switches of the learner's main thread: involuntary, voluntary.
switches() {
  awk '/^nonvoluntary_ctxt_switches/ { n = $2 } /^voluntary_ctxt_switches/ { v = $2 }
       END { print n, v }' "/proc/$1/task/$1/status"
}
udp_in() { awk '$1 == "Udp:" && $2 ~ /^[0-9]+$/ { print $2 }' /proc/net/snmp; }
lo_bytes() { awk '$1 == "lo:" { print $2 }' /proc/net/dev; }

sleep "$warmup_s"
kill -0 "$cluster_pid" 2>/dev/null || { cat "$work/cluster.log" >&2; echo "the cluster ended early" >&2; exit 1; }
learner_pid=$(awk '{ print $1 }' "$run/cluster/learner.pid")
read -r wall0 steps0 updates0 < <(newest)
read -r main0 all0 < <(learner_ticks "$learner_pid")
read -r preempted0 yielded0 < <(switches "$learner_pid")
udp0=$(udp_in) bytes0=$(lo_bytes) t0=$(date +%s.%N)
sleep "$seconds"
read -r wall1 steps1 updates1 < <(newest)
read -r main1 all1 < <(learner_ticks "$learner_pid")
read -r preempted1 yielded1 < <(switches "$learner_pid")
udp1=$(udp_in) bytes1=$(lo_bytes) t1=$(date +%s.%N)
# (an older learner has no gate: no such line, 0)
closings=$({ grep -o 'intake closed [0-9]* times' "$run/logs/learner.log" || true; } |
           awk '{ n += $3 } END { print n + 0 }')

hz=$(getconf CLK_TCK)
awk -v w0="$wall0" -v w1="$wall1" -v s0="$steps0" -v s1="$steps1" -v u0="$updates0" \
    -v u1="$updates1" -v m0="$main0" -v m1="$main1" -v a0="$all0" -v a1="$all1" -v hz="$hz" \
    -v d0="$udp0" -v d1="$udp1" -v b0="$bytes0" -v b1="$bytes1" -v t0="$t0" -v t1="$t1" \
    -v bench="$bench_updates" -v closings="$closings" -v p0="$preempted0" -v p1="$preempted1" \
    -v y0="$yielded0" -v y1="$yielded1" 'BEGIN {
  dw = w1 - w0; dt = t1 - t0
  if (dw <= 0) { print "no metrics rows in the window" > "/dev/stderr"; exit 1 }
  updates = (u1 - u0) / dw
  printf "updates/s %.1f, env steps/s %.1f (metrics.csv, wall %.0f-%.0f s)\n", updates, (s1 - s0) / dw, w0, w1
  printf "learner CPU: training thread %.0f %% of a core, other threads %.0f %%\n",
         100 * (m1 - m0) / hz / dt, 100 * ((a1 - a0) - (m1 - m0)) / hz / dt
  printf "training thread: preempted %.0f times/s, waited %.0f times/s\n", (p1 - p0) / dt, (y1 - y0) / dt
  printf "loopback: %.0f UDP datagrams/s, %.1f MB/s\n", (d1 - d0) / dt, (b1 - b0) / dt / 1e6
  printf "intake closings since the start: %d\n", closings
  if (bench != "") printf "in-cluster share: %.0f %% of learner_bench (%.1f of %.1f updates/s)\n",
                          100 * updates / bench, updates, bench
}'
