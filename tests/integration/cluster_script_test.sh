#!/usr/bin/env bash
# deploy/cluster.sh as a user runs it: `up` with two actors on a small config starts the learner
# and the actors and prints status lines; `status` sees them; an actor killed twice is restarted
# after 1 s both times (its back-off reset once it ran stably); `down` stops everything with a
# final checkpoint and leaves no process and no /dev/shm file behind, and never signals a
# process a stale pid file names; gw-eval on the run dir uses the actor config the run
# recorded; a flag without its value, or --sim-nice out of range, is a usage error. Bounded:
# every wait has a deadline, and an exit trap kills whatever it started.
set -euo pipefail

repo=${GWNAV_SOURCE_DIR:?GWNAV_SOURCE_DIR not set}
source "$repo/tests/support/script_helpers.sh"  # quick_config, wait_for
bin=${GWNAV_BIN_DIR:-$repo/build/bin}
domain=${GWNAV_TEST_DOMAIN:?GWNAV_TEST_DOMAIN not set}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gwnav_cluster_script.XXXXXX")
run="$tmp/run"
up_pid=""
decoy_pid=""

cleanup() {
  [[ -n "$up_pid" ]] && kill -KILL "$up_pid" 2>/dev/null || true
  [[ -n "$decoy_pid" ]] && kill -KILL "$decoy_pid" 2>/dev/null || true
  for f in "$run"/cluster/*.pid; do
    [[ -f "$f" ]] && kill -KILL "$(cut -d' ' -f1 "$f")" 2>/dev/null || true
  done
  [[ -n "${KEEP_TMP:-}" ]] || rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; echo "--- up.log" >&2; cat "$tmp/up.log" >&2 || true; exit 1; }

quick_config "$repo/deploy/config/learner.pbtxt" > "$tmp/learner.pbtxt"
quick_config "$repo/deploy/config/actor_worker.pbtxt" > "$tmp/actor.pbtxt"

# A flag at the end without its value: exit 2 naming it.
rc=0; "$repo/deploy/cluster.sh" up --actors > "$tmp/usage.txt" 2>&1 || rc=$?
[[ $rc -eq 2 ]] || fail "'up --actors' exited $rc, not 2"
grep -q -- "--actors expects a value" "$tmp/usage.txt" || { cat "$tmp/usage.txt"; fail "no message for a missing value"; }

shm_before=$(ls /dev/shm | sort)

# --sim-nice outside 0..19: exit 2 naming it.
rc=0; "$repo/deploy/cluster.sh" up --sim-nice 20 --run-dir "$run" > "$tmp/usage.txt" 2>&1 || rc=$?
[[ $rc == 2 ]] || fail "--sim-nice 20 exited $rc, expected 2"
grep -q -- "--sim-nice expects an integer in 0..19, got '20'" "$tmp/usage.txt" ||
  { cat "$tmp/usage.txt"; fail "no message for --sim-nice 20"; }

GWNAV_CLUSTER_STABLE_S=3 "$repo/deploy/cluster.sh" up --actors 2 --config "$tmp/learner.pbtxt" \
  --actor-config "$tmp/actor.pbtxt" --run-dir "$run" --domain "$domain" > "$tmp/up.log" 2>&1 &
up_pid=$!

wait_for 30 "$tmp/up.log" "2 actors started" || fail "the actors did not start"
wait_for 90 "$tmp/up.log" "actors 2/2" || fail "no status line with both actors"
wait_for 90 "$tmp/up.log" "success [0-9]" || fail "no evaluation round in the status lines"
"$repo/deploy/cluster.sh" status --run-dir "$run" > "$tmp/status.txt"
grep -q "actors: 2 of 2 running" "$tmp/status.txt" || { cat "$tmp/status.txt"; fail "status"; }
grep -q "learner: running" "$tmp/status.txt" || { cat "$tmp/status.txt"; fail "status"; }
"$repo/deploy/cluster.sh" logs --run-dir "$run" > "$tmp/logs.txt"
grep -q "learner.log <==" "$tmp/logs.txt" && grep -q "\[gw-learner\]" "$tmp/logs.txt" || fail "logs does not show the learner's log"

# Killed, actor 1 comes back after 1 s; once it has run 3 s (GWNAV_CLUSTER_STABLE_S) its
# back-off is reset, so killed again it comes back after 1 s, not 2.
kill -KILL "$(cut -d' ' -f1 "$run/cluster/actor-1.pid")"
wait_for 20 "$tmp/up.log" "actor-1 (pid [0-9]*) ended with status [0-9]*: restart in 1 s" || fail "no restart of the killed actor"
wait_for 30 "$tmp/up.log" "actor-1 has run 3 s: its restart back-off is 1 s again" || fail "the back-off was not reset"
kill -KILL "$(cut -d' ' -f1 "$run/cluster/actor-1.pid")"
deadline=$((SECONDS + 20))
until (( $(grep -c "actor-1 (pid [0-9]*) ended" "$tmp/up.log") >= 2 )); do
  (( SECONDS < deadline )) || fail "the second kill was not noticed"
  sleep 0.2
done
grep "actor-1 (pid [0-9]*) ended" "$tmp/up.log" | tail -n 1 | grep -q "restart in 1 s" ||
  fail "the second restart did not wait 1 s"
wait_for 30 "$tmp/up.log" "actors 2/2" || fail "the restarted actor did not come back"


pids=$(cut -d' ' -f1 "$run"/cluster/*.pid)
"$repo/deploy/cluster.sh" down --run-dir "$run" > "$tmp/down.log" 2>&1 || fail "down failed"
for _ in $(seq 1 100); do kill -0 "$up_pid" 2>/dev/null || break; sleep 0.1; done
kill -0 "$up_pid" 2>/dev/null && fail "the supervisor still runs after down"
wait "$up_pid" || fail "up exited with an error status after down"
up_pid=""
for p in $pids; do kill -0 "$p" 2>/dev/null && fail "process $p still runs after down"; done

# Pid files a killed supervisor left behind, whose pids now belong to another process (the
# start time differs): down must leave that process alone.
sleep 300 &
decoy_pid=$!
for f in supervisor learner actor-0; do echo "$decoy_pid 1" > "$run/cluster/$f.pid"; done
"$repo/deploy/cluster.sh" down --run-dir "$run" > "$tmp/down2.log" 2>&1 || fail "down of a stopped cluster failed"
kill -0 "$decoy_pid" 2>/dev/null || fail "down signalled the process of a stale pid file"
grep -q "learner.pid: not running" "$tmp/down2.log" || { cat "$tmp/down2.log"; fail "down did not say it skipped the stale pid file"; }
kill -KILL "$decoy_pid"; decoy_pid=""
ls "$run"/checkpoints/*.gwck > /dev/null || fail "no final checkpoint"
grep -q "stop requested: writing a final checkpoint" "$run/logs/learner.log" || fail "the learner did not stop cleanly"
[[ -f "$run/learning_curve.png" && -f "$run/policy.onnx" ]] || fail "no curve or policy"
# New files only: down may also clean segments that crashed processes left before this test.
new_shm=$(comm -13 <(echo "$shm_before") <(ls /dev/shm | sort))
[[ -z "$new_shm" ]] || fail "left in /dev/shm: $new_shm"
grep -q "^  max_episode_steps: 30$" "$run/actor_config.pbtxt" || fail "the run dir does not record the actors' config"
timeout 120 "$bin/gw-eval" --run-dir "$run" --targets-per-branch 1 --probe-max-steps 0 \
  > "$tmp/eval.log" 2>&1 ||
  { cat "$tmp/eval.log" >&2; fail "gw-eval on the run dir failed"; }
grep -q "actor config $run/actor_config.pbtxt" "$tmp/eval.log" ||
  { cat "$tmp/eval.log" >&2; fail "gw-eval did not take the run's actor config"; }
echo "PASS: up, status, logs, down, eval; no process and no /dev/shm file left"
