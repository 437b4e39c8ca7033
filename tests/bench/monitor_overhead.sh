#!/usr/bin/env bash
# What a monitor costs the writers it reads (gw-monitor reads best effort, so the answer should
# be "nothing but its CPU"). Two measurements, each alternating without and with monitors:
#   ingest_bench   chunks/s of one writer process into the learner's ingest, alone and with
#                  `gw-monitor hz EpisodeChunk` and `gw-monitor echo EpisodeChunk` on its domain
#   cluster        env steps/s of a cluster (deploy/cluster.sh, default 15 actors) in --pairs
#                  pairs of phases of --phase-s seconds, each without, then with monitors
#                  (status + hz EpisodeChunk + serve with the run dir), from its metrics.csv.
#                  Alternating cancels most of the run's own drift; each pair is printed too.
# Usage: tests/bench/monitor_overhead.sh [--actors N] [--phase-s S] [--warmup-s S] [--pairs N]
#                                        [--rounds N] [--domain ID] [--skip-cluster]
# Prints one line per phase and a summary; leaves nothing behind (its run dir is a temp folder).
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin_dir=${GWNAV_BIN_DIR:-$repo_root/build/bin}
actors=15 phase_s=120 warmup_s=90 pairs=3 rounds=3 domain=87 skip_cluster=0
while (( $# )); do
  case $1 in
    --actors) actors=$2; shift 2 ;;
    --phase-s) phase_s=$2; shift 2 ;;
    --warmup-s) warmup_s=$2; shift 2 ;;
    --pairs) pairs=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --skip-cluster) skip_cluster=1; shift ;;
    *) echo "monitor_overhead.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
work=$(mktemp -d "${TMPDIR:-/tmp}/monitor_overhead.XXXXXX")
monitor_pids=() cluster_pid=""
cleanup() {
  for p in "${monitor_pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  if [[ -n "$cluster_pid" ]]; then
    kill -TERM "$cluster_pid" 2>/dev/null || true
    wait "$cluster_pid" 2>/dev/null || true
  fi
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

start_monitors() {  # start_monitors DOMAIN VERB...: one gw-monitor per "verb args" word
  local d=$1; shift
  monitor_pids=()
  for verb in "$@"; do
    # shellcheck disable=SC2086
    "$bin_dir/gw-monitor" $verb --domain "$d" > "$work/monitor.$RANDOM.log" 2>&1 &
    monitor_pids+=($!)
  done
}
stop_monitors() {
  for p in "${monitor_pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${monitor_pids[@]}"; do wait "$p" 2>/dev/null || true; done
  monitor_pids=()
}

echo "== ingest_bench, one writer (10 s each, domain $domain)"
for ((round = 1; round <= rounds; round++)); do
  for with in no yes; do
    if [[ $with == yes ]]; then
      start_monitors "$domain" "hz EpisodeChunk" "echo EpisodeChunk --field chunk_seq"
      sleep 2
    fi
    line=$("$bin_dir/ingest_bench" --writers 1 --updates off --seconds 10 --domain "$domain" | tail -1)
    [[ $with == yes ]] && stop_monitors
    echo "ingest_bench round $round, monitors $with: $line"
  done
done

(( skip_cluster )) && exit 0
run="$work/run"
echo "== cluster, $actors actors, domain $((domain + 1)), $pairs pairs of $phase_s s phases after $warmup_s s"
"$repo_root/deploy/cluster.sh" up --actors "$actors" --domain $((domain + 1)) --run-dir "$run" \
  --max-wall-s $((warmup_s + 2 * pairs * phase_s + 60)) > "$work/cluster.log" 2>&1 &
cluster_pid=$!
sleep "$warmup_s"
# env steps (training + evaluation) and wall time of the newest metrics row
newest() { tail -1 "$run/metrics.csv" | awk -F, '{ print $1, $2 + $3 }'; }
results=()
phases=()
for ((p = 0; p < pairs; p++)); do phases+=(off on); done
for phase in "${phases[@]}"; do
  if [[ $phase == on ]]; then
    start_monitors $((domain + 1)) "status" "hz EpisodeChunk" "serve --run-dir $run --port 0"
  fi
  read -r wall0 steps0 < <(newest)
  sleep "$phase_s"
  read -r wall1 steps1 < <(newest)
  [[ $phase == on ]] && stop_monitors
  rate=$(awk -v a="$steps0" -v b="$steps1" -v s="$wall0" -v e="$wall1" \
           'BEGIN { printf "%.1f", (b - a) / (e - s) }')
  echo "cluster phase monitors $phase: wall $wall0-$wall1 s, $((steps1 - steps0)) env steps, $rate env steps/s"
  results+=("$phase $rate")
done
printf '%s\n' "${results[@]}" | awk '
  $1 == "off" { off += $2; n_off++; last_off = $2 }
  $1 == "on" { on += $2; n_on++; printf "pair %d: without %.1f, with %.1f (%+.1f %%)\n", n_on,
               last_off, $2, 100 * ($2 - last_off) / last_off }
  END { printf "cluster mean env steps/s: without %.1f, with monitors %.1f (%+.1f %%)\n",
               off / n_off, on / n_on, 100 * (on / n_on - off / n_off) / (off / n_off) }'
