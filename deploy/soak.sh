#!/usr/bin/env bash
# The soak: a training cluster (deploy/cluster.sh) under faults for a given time, then a verdict.
#
# Usage: deploy/soak.sh [--minutes M] [--actors N] [--loss-percent P] [--delay-ms D]
#                       [--learner-kill-every-s S] [--run-dir DIR] [--domain ID] [--seed X]
#        deploy/soak.sh --verdict-only --run-dir DIR   (judges a finished soak's files again)
#
# Defaults: 30 minutes, 15 actors on the built-in porcine liver model (deploy/config, with a
# checkpoint every 60 s instead of 300), 2 % loss, 5 ms delay, the learner killed about every
# 300 s, run dir runs/soak-<time>, domain 90. Needs root: the
# cluster runs inside a network namespace of its own (gwsoak-<pid>), whose loopback loses and
# delays packets with tc netem, or, where the kernel has no netem (CONFIG_NET_SCH_NETEM), loses
# them with an nftables random-drop rule (no delay then; the report says which was used).
#
# While it runs, every 20-90 s one actor gets SIGKILL or SIGSTOP (for 3-30 s, then SIGCONT), and
# about every --learner-kill-every-s the learner gets SIGKILL; cluster.sh restarts what died (the
# learner with --resume). Each fault is a row of DIR/soak/faults.csv. At the end the cluster is
# stopped (`cluster.sh down`) and the verdict, DIR/soak/report.txt, checks:
#   - every training episode the learner inserted is whole (1..max_episode_steps steps) and was
#     inserted once: (actor, actor_episode) is unique over the whole of episodes.csv;
#   - after each resume the replay held exactly what the checkpoint it resumed from held, and,
#     until the replay is full, every transition of the episodes counted (replay = env steps);
#   - every learner kill was followed by a resume, and no checkpoint was refused;
#   - the success curve went on rising: the best of the last third of the evaluation rounds is
#     above the first round;
#   - every actor kept delivering: its last episode within 180 s of the end;
#   - no process of the run and no new /dev/shm file is left, and the namespace is gone.
# Exit codes: 0 every check passed, 1 a check failed (the report says which), 2 usage.
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$repo_root/deploy/lib/processes.sh"

usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"; }
die_usage() { echo "soak.sh: $*" >&2; usage >&2; exit 2; }
log() { printf '[soak %s] %s\n' "$(date +%H:%M:%S)" "$*"; }

minutes=30
actors=15
loss_percent=2
delay_ms=5
learner_kill_every_s=300
run_dir=""
domain=90
seed=$$
verdict_only=0
while [[ $# -gt 0 ]]; do
  if [[ "$1" == --verdict-only ]]; then verdict_only=1; shift; continue; fi
  [[ $# -ge 2 && -n "$2" && "$2" != --* ]] || { [[ "$1" == -h || "$1" == --help ]] && { usage; exit 0; }; die_usage "$1 expects a value"; }
  case "$1" in
    --minutes) minutes=$2 ;;
    --actors) actors=$2 ;;
    --loss-percent) loss_percent=$2 ;;
    --delay-ms) delay_ms=$2 ;;
    --learner-kill-every-s) learner_kill_every_s=$2 ;;
    --run-dir) run_dir=$2 ;;
    --domain) domain=$2 ;;
    --seed) seed=$2 ;;
    *) die_usage "unknown argument '$1'" ;;
  esac
  shift 2
done
for v in minutes actors delay_ms learner_kill_every_s domain seed; do
  [[ "${!v}" =~ ^[0-9]+$ ]] || die_usage "--${v//_/-} expects a whole number, got '${!v}'"
done
[[ "$loss_percent" =~ ^[0-9]+(\.[0-9]+)?$ ]] && awk -v p="$loss_percent" 'BEGIN { exit !(p >= 0 && p <= 50) }' ||
  die_usage "--loss-percent expects a number in 0..50, got '$loss_percent'"
(( minutes >= 1 && actors >= 1 && learner_kill_every_s >= 30 && domain <= 232 )) ||
  die_usage "--minutes >= 1, --actors >= 1, --learner-kill-every-s >= 30, --domain <= 232"
if (( verdict_only )); then
  [[ -n "$run_dir" && -f "$run_dir/soak/run.txt" ]] ||
    die_usage "--verdict-only needs --run-dir of a finished soak (with soak/run.txt)"
fi
(( verdict_only )) || [[ $EUID -eq 0 ]] || { echo "soak.sh: needs root (it makes a network namespace)" >&2; exit 1; }
command -v ip >/dev/null || { echo "soak.sh: needs ip (Debian package iproute2)" >&2; exit 1; }

if (( ! verdict_only )); then
run_dir=${run_dir:-$repo_root/runs/soak-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$run_dir/soak"
run_dir=$(cd "$run_dir" && pwd)
soak_dir=$run_dir/soak
RANDOM=$seed

# ---- the network namespace and its faulty loopback -----------------------------------------
netns=gwsoak-$$
shm_before=$soak_dir/shm_before.txt
ls -1 /dev/shm > "$shm_before"
ip netns add "$netns"
cluster_pid=""
stopped_pids=()
cleanup() {
  local p
  for p in "${stopped_pids[@]}"; do kill -CONT "$p" 2>/dev/null || true; done
  if alive "$cluster_pid"; then
    "$repo_root/deploy/cluster.sh" down --run-dir "$run_dir" >/dev/null 2>&1 || true
    stop_pids 30 "$cluster_pid"
  fi
  local left
  left=$(ip netns pids "$netns" 2>/dev/null || true)
  [[ -n "$left" ]] && kill -KILL $left 2>/dev/null || true
  ip netns del "$netns" 2>/dev/null || true
}
trap cleanup EXIT
trap 'exit 1' INT TERM
in_ns() { ip netns exec "$netns" "$@"; }
in_ns ip link set lo up
loss_method=""
if in_ns tc qdisc add dev lo root netem loss "${loss_percent}%" delay "${delay_ms}ms" \
    "$((delay_ms / 2))ms" 2>/dev/null; then
  loss_method="tc netem: loss ${loss_percent} %, delay ${delay_ms} +- $((delay_ms / 2)) ms"
elif command -v nft >/dev/null; then
  per_mille=$(awk -v p="$loss_percent" 'BEGIN { printf "%d", p * 10 + 0.5 }')
  in_ns nft -f - <<EOF
table inet gwsoak {
  chain out {
    type filter hook output priority 0; policy accept;
    oif "lo" numgen random mod 1000 < $per_mille counter drop
  }
}
EOF
  loss_method="nftables random drop: loss ${loss_percent} %, no delay (this kernel has no tc netem)"
else
  echo "soak.sh: this kernel has no tc netem and nft (Debian package nftables) is missing" >&2
  exit 1
fi
log "namespace $netns, loopback with $loss_method"

# ---- the cluster and the faults ------------------------------------------------------------
# The default learner config, but with a checkpoint every 60 s instead of 300: a learner killed
# about every 5 minutes must have a checkpoint to resume from each time.
learner_config=$soak_dir/learner.pbtxt
sed 's/^\( *every_s: *\)300\b/\160/' "$repo_root/deploy/config/learner.pbtxt" > "$learner_config"
grep -q '^ *every_s: *60\b' "$learner_config" ||
  { echo "soak.sh: cannot set checkpoint.every_s in $learner_config" >&2; exit 1; }
log "run dir $run_dir, $actors actors, $minutes min, learner killed about every ${learner_kill_every_s} s"
in_ns "$repo_root/deploy/cluster.sh" up --actors "$actors" --run-dir "$run_dir" --domain "$domain" \
  --config "$learner_config" > "$soak_dir/cluster.log" 2>&1 &
cluster_pid=$!

faults=$soak_dir/faults.csv
echo "wall_s,process,pid,fault,duration_s" > "$faults"
start_s=$SECONDS
deadline=$((SECONDS + minutes * 60))
between() { echo $(($1 + RANDOM % ($2 - $1 + 1))); }  # a whole number in [$1, $2]
next_actor_fault=$((SECONDS + $(between 20 90)))
next_learner_kill=$((SECONDS + $(between $((learner_kill_every_s * 8 / 10)) $((learner_kill_every_s * 12 / 10)))))
declare -A cont_at=()  # pid -> when it gets SIGCONT
fault() { echo "$((SECONDS - start_s)),$1,$2,$3,$4" >> "$faults"; log "$1 (pid $2): $3${4:+ for $4 s}"; }

while (( SECONDS < deadline )); do
  alive "$cluster_pid" || { log "cluster.sh ended before the soak did (see $soak_dir/cluster.log)"; break; }
  for p in "${!cont_at[@]}"; do
    if (( SECONDS >= ${cont_at[$p]} )); then
      kill -CONT "$p" 2>/dev/null || true
      unset "cont_at[$p]"
    fi
  done
  if (( SECONDS >= next_actor_fault )); then
    i=$((RANDOM % actors))
    p=$(pid_of "$run_dir/cluster/actor-$i.pid")
    if [[ -n "$p" && -z "${cont_at[$p]:-}" ]]; then
      if (( RANDOM % 2 )); then
        kill -KILL "$p" 2>/dev/null && fault "actor-$i" "$p" SIGKILL ""
      else
        d=$(between 3 30)
        kill -STOP "$p" 2>/dev/null && fault "actor-$i" "$p" SIGSTOP "$d"
        cont_at[$p]=$((SECONDS + d))
        stopped_pids+=("$p")
      fi
    fi
    next_actor_fault=$((SECONDS + $(between 20 90)))
  fi
  if (( SECONDS >= next_learner_kill )); then
    p=$(pid_of "$run_dir/cluster/learner.pid")
    if [[ -n "$p" ]]; then
      kill -KILL "$p" 2>/dev/null && fault learner "$p" SIGKILL ""
    fi
    next_learner_kill=$((SECONDS + $(between $((learner_kill_every_s * 8 / 10)) $((learner_kill_every_s * 12 / 10)))))
  fi
  sleep 1
done
for p in "${!cont_at[@]}"; do kill -CONT "$p" 2>/dev/null || true; done
cont_at=()

log "soak time is over: stopping the cluster"
"$repo_root/deploy/cluster.sh" down --run-dir "$run_dir" >> "$soak_dir/cluster.log" 2>&1 || true
for _ in $(seq 1 200); do alive "$cluster_pid" || break; sleep 1; done
alive "$cluster_pid" && stop_pids 10 "$cluster_pid"
dropped=$(in_ns nft list ruleset 2>/dev/null | sed -n 's/.*counter packets \([0-9]*\).*/\1/p' || true)
sleep 1
left_pids=$(ip netns pids "$netns" 2>/dev/null | tr '\n' ' ' || true)
[[ -n "${left_pids// }" ]] && kill -KILL $left_pids 2>/dev/null || true
ip netns del "$netns" 2>/dev/null || true
trap - EXIT
new_shm=$(comm -13 "$shm_before" <(ls -1 /dev/shm) | tr '\n' ' ')
netns_left=$(ip netns list | grep -c "^$netns\b" || true)
rm -f "$shm_before"
# What the verdict needs besides the run's files (the verdict can be drawn again from them).
{
  echo "minutes=$minutes"; echo "actors=$actors"; echo "domain=$domain"; echo "seed=$seed"
  echo "loss_method='$loss_method'"; echo "dropped='$dropped'"; echo "left_pids='$left_pids'"
  echo "new_shm='$new_shm'"; echo "netns_left=$netns_left"
} > "$soak_dir/run.txt"

fi
run_dir=$(cd "$run_dir" && pwd)
soak_dir=$run_dir/soak
source "$soak_dir/run.txt"
faults=$soak_dir/faults.csv  # the one count of what was done, for a rerun of the verdict too
actor_kills=$(grep -c ',actor-[0-9]*,[0-9]*,SIGKILL,' "$faults" || true)
actor_stops=$(grep -c ',SIGSTOP,' "$faults" || true)
learner_kills=$(grep -c ',learner,[0-9]*,SIGKILL,' "$faults" || true)

# ---- the verdict ---------------------------------------------------------------------------
report=$soak_dir/report.txt
failures=0
check() {  # check OK|FAIL TEXT
  printf '%-4s %s\n' "$1" "$2" >> "$report"
  [[ "$1" == OK ]] || failures=$((failures + 1))
}
{
  echo "gwnav soak, $(date -u +%Y-%m-%dT%H:%M:%SZ): $minutes min, $actors actors, domain $domain, seed $seed"
  echo "network: $loss_method${dropped:+ ($dropped packets dropped)}"
  echo "faults: $actor_kills actor SIGKILL, $actor_stops actor SIGSTOP/SIGCONT, $learner_kills learner SIGKILL (faults.csv)"
} > "$report"

max_steps=$(sed -n 's/^ *max_episode_steps: *\([0-9]*\).*/\1/p' "$run_dir/config.pbtxt" | head -1)
capacity=$(sed -n '/^replay {/,/^}/s/^ *capacity: *\([0-9]*\).*/\1/p' "$run_dir/config.pbtxt" | head -1)
# episodes.csv: wall_s,kind,episode,outcome,steps,target,policy_version,rotation_sign_changes,actor,actor_episode
read -r training duplicates bad_steps < <(awk -F, -v max="${max_steps:-1000000}" '
  NR > 1 && $2 == "training" && $9 >= 0 {
    ++n; key = $9 ":" $10; if (seen[key]++) ++dup
    if ($5 < 1 || $5 > max) ++bad
  }
  END { printf "%d %d %d\n", n, dup, bad }' "$run_dir/episodes.csv")
check "$( (( training > 0 && duplicates == 0 )) && echo OK || echo FAIL)" \
  "$training training episodes inserted, $duplicates inserted more than once"
check "$( (( bad_steps == 0 )) && echo OK || echo FAIL)" \
  "$bad_steps of them outside 1..${max_steps:-?} steps"

# An actor whose episodes stopped coming (hung in a write, say) shows as a gap before the end.
stalled=$(awk -F, -v n="$actors" 'NR > 1 && $2 == "training" && $9 >= 0 { last[$9] = $1 }
  NR > 1 { if ($1 > end) end = $1 }
  END { for (a = 0; a < n; ++a) if (!(a in last) || end - last[a] > 180) printf "%s%d", (k++ ? " " : ""), a }' \
  "$run_dir/episodes.csv")
check "$([[ -z "$stalled" ]] && echo OK || echo FAIL)" \
  "actors whose last episode came more than 180 s before the run's end: ${stalled:-none}"

# learner.log: "checkpoint ckpt-U.gwck holds replay R transitions" before each
# "resumed at U updates, ..., E env steps, replay R transitions".
read -r resumes replay_mismatch steps_mismatch wrapped < <(sed -n \
  -e 's/.*checkpoint \(ckpt-[0-9]*\.gwck\) holds replay \([0-9]*\) transitions.*/held \1 \2/p' \
  -e 's/.*resuming from .*\/\(ckpt-[0-9]*\.gwck\)$/from \1/p' \
  -e 's/.*resumed at .* \([0-9]*\) training episodes, \([0-9]*\) env steps, replay \([0-9]*\) transitions.*/resumed \2 \3 \1/p' \
  "$run_dir/logs/learner.log" | awk -v capacity="${capacity:-0}" '
  $1 == "held" { held[$2] = $3 }
  $1 == "from" { from = $2 }
  $1 == "resumed" { ++n; if (!(from in held) || held[from] != $3) ++bad; if (capacity > 0 && $2 + $4 > capacity) ++wrapped; else if ($2 != $3) ++steps_bad }
  END { printf "%d %d %d %d\n", n, bad, steps_bad, wrapped }')
check "$( (( resumes >= learner_kills && replay_mismatch == 0 )) && echo OK || echo FAIL)" \
  "$resumes resumes after $learner_kills learner kills; $replay_mismatch with a replay other than its checkpoint's"
check "$( (( steps_mismatch == 0 )) && echo OK || echo FAIL)" \
  "$steps_mismatch resumes whose replay did not hold every transition counted (replay != env steps; $wrapped resumed with a full replay, ${capacity:-?} slots, not countable so)"
refused=$(grep -c "checkpoint refused" "$run_dir/logs/learner.log" || true)
check "$( (( refused == 0 )) && echo OK || echo FAIL)" "$refused checkpoints refused"

# evaluations.csv: round,training_env_steps,training_episodes,updates,wall_s,success_rate,...
curve=$(awk -F, 'NR > 1 { printf "%s%.0f%%", (n++ ? " " : ""), 100 * $6 }' "$run_dir/evaluations.csv" 2>/dev/null || true)
rising=$(awk -F, 'NR > 1 { s[++n] = $6 }
  END { if (n < 3) { print "no"; exit } best = -1
        for (i = n - int(n / 3); i <= n; ++i) if (s[i] > best) best = s[i]
        print (best > s[1] ? "yes" : "no") }' "$run_dir/evaluations.csv" 2>/dev/null || echo no)
check "$([[ $rising == yes ]] && echo OK || echo FAIL)" "success over the rounds: ${curve:-none}"

# Every process of the cluster ran inside the namespace: what is left there is a leak.
check "$([[ -z "${left_pids// }" ]] && echo OK || echo FAIL)" \
  "processes left in the namespace: ${left_pids:-none}"
check "$([[ -z "${new_shm// }" ]] && echo OK || echo FAIL)" "new /dev/shm files: ${new_shm:-none}"
check "$( (( netns_left == 0 )) && echo OK || echo FAIL)" "network namespace removed"

cat "$report"
log "report: $report; learning curve: $run_dir/learning_curve.png"
(( failures == 0 ))
