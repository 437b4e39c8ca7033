#!/usr/bin/env bash
# deploy/cluster.sh up --hosts across three "hosts" (network namespaces on a bridge,
# tests/support/netns_hosts.sh), as a lab runs it across machines, with `ip netns exec` as the
# remote shell in place of ssh:
#   - bad hosts files and hosts are refused before anything starts: a missing field, an
#     unreachable host, a host without the binaries, an address the host does not have, and
#     cluster.sh run anywhere but on the first host; nothing is left running after any of them;
#   - the cluster trains across the hosts: each actor runs in its host's namespace, the monitor
#     sees every actor with its host's address;
#   - one actor host's cable is pulled for about 28 s (longer than the DDS lease, so the peers drop each
#     other): the learner declares its actor lost and keeps training on the others; plugged back,
#     the actor rejoins and takes part in evaluation rounds again;
#   - a remote actor whose wrapper died (as a connection that died unnoticed leaves it) is stopped
#     by the next start of that actor: one actor per id;
#   - `down` stops every process on every host.
# Needs root for the namespaces; skipped (exit 77) otherwise. Bounded: every wait has a
# deadline, and the exit trap deletes the namespaces, which kills whatever still runs in them.
set -euo pipefail

repo=${GWNAV_SOURCE_DIR:?GWNAV_SOURCE_DIR not set}
source "$repo/tests/support/script_helpers.sh"  # quick_config, wait_for
bin=${GWNAV_BIN_DIR:-$repo/build/bin}
domain=${GWNAV_TEST_DOMAIN:?GWNAV_TEST_DOMAIN not set}
[[ $(id -u) -eq 0 ]] || { echo "SKIP: network namespaces need root"; exit 77; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/gwnav_multihost.XXXXXX")
run="$tmp/run"
up_pid=""
source "$repo/tests/support/netns_hosts.sh"
prefix="gwmh$$"
shell="$repo/tests/support/netns_shell.sh"

cleanup() {
  [[ -n "$up_pid" ]] && kill -KILL "$up_pid" 2>/dev/null || true
  netns_hosts_down
  [[ -n "${KEEP_TMP:-}" ]] || rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$tmp/up.log" "$run/logs/learner.log"; do
    [[ -f "$f" ]] && { echo "--- $f (tail)" >&2; tail -n 40 "$f" >&2; }
  done
  exit 1
}
# The gwnav processes running in namespace $1, as "pid cmdline" lines.
gw_processes_in() {
  local p
  for p in $(ip netns pids "$1" 2>/dev/null); do
    tr '\0' ' ' < "/proc/$p/cmdline" 2>/dev/null | grep -q 'gw-\(actor\|learner\)' &&
      echo "$p $(tr '\0' ' ' < "/proc/$p/cmdline")"
  done
  return 0
}
# The pids of gw-actor processes for actor $2 in namespace $1 (by comm: the remote wrapper's own
# command line names gw-actor too).
actor_pids() {
  local p
  for p in $(ip netns pids "$1" 2>/dev/null); do
    [[ "$(cat "/proc/$p/comm" 2>/dev/null)" == gw-actor ]] &&
      tr '\0' ' ' < "/proc/$p/cmdline" 2>/dev/null | grep -q -- "--actor-id $2 " && echo "$p"
  done
  return 0
}
no_gw_processes_left() {
  local h
  for h in "${netns_names[@]}"; do [[ -z "$(gw_processes_in "$h")" ]] || return 1; done
}

quick_config "$repo/deploy/config/learner.pbtxt" > "$tmp/learner.pbtxt"
quick_config "$repo/deploy/config/actor_worker.pbtxt" > "$tmp/actor.pbtxt"

netns_hosts_up "$prefix" 3
h0=${netns_names[0]} h1=${netns_names[1]} h2=${netns_names[2]}
in_h0() { ip netns exec "$h0" "$@"; }
cluster_up() {  # cluster_up HOSTS_FILE LOG [cluster.sh flags]: runs up in h0, in the foreground
  local hosts=$1 log=$2; shift 2
  in_h0 "$repo/deploy/cluster.sh" up --hosts "$hosts" --remote-shell "$shell" \
    --config "$tmp/learner.pbtxt" --actor-config "$tmp/actor.pbtxt" --domain "$domain" "$@" \
    > "$log" 2>&1
}

# ---- bad input: refused with a message naming it, nothing started ---------------------------
expect_refused() {  # expect_refused NAME RC MESSAGE HOSTS_LINES...
  local name=$1 want_rc=$2 message=$3; shift 3
  printf '%s\n' "$@" > "$tmp/$name.hosts"
  local rc=0
  cluster_up "$tmp/$name.hosts" "$tmp/$name.log" --run-dir "$tmp/run-$name" || rc=$?
  [[ $rc -eq $want_rc ]] || { cat "$tmp/$name.log" >&2; fail "$name: exit $rc, not $want_rc"; }
  grep -q -- "$message" "$tmp/$name.log" || { cat "$tmp/$name.log" >&2; fail "$name: no message '$message'"; }
  no_gw_processes_left || fail "$name: processes were left running"
  [[ ! -f "$tmp/run-$name/cluster/supervisor.pid" ]] || fail "$name: a supervisor pid file was left"
}
good0="$h0 10.77.0.1 1 $bin" good1="$h1 10.77.0.2 1 $bin" good2="$h2 10.77.0.3 1 $bin"
expect_refused missing_field 2 "missing_field.hosts:2: expected 4 fields 'NAME ADDRESS ACTORS BIN_DIR', got 3" \
  "$good0" "$h1 10.77.0.2 1"
expect_refused bad_count 2 "actor count 'two' of $h1 is not an integer" "$good0" "$h1 10.77.0.2 two $bin"
expect_refused twice 2 "address 10.77.0.1 is listed twice" "$good0" "$h1 10.77.0.1 1 $bin"
expect_refused unreachable 1 "host $prefix-h9 (10.77.0.9) is unreachable" "$good0" "$prefix-h9 10.77.0.9 1 $bin"
expect_refused no_binaries 1 "host $h1 has no /nonexistent/gw-actor" "$good0" "$h1 10.77.0.2 1 /nonexistent" "$good2"
expect_refused wrong_address 1 "host $h2 has no interface with 10.77.0.7" "$good0" "$good1" "$h2 10.77.0.7 1 $bin"
grep -q "nothing was started" "$tmp/wrong_address.log" || fail "wrong_address: no 'nothing was started'"
printf '%s\n' "$good1" "$good0" > "$tmp/not_first.hosts"
rc=0; cluster_up "$tmp/not_first.hosts" "$tmp/not_first.log" --run-dir "$tmp/run-not-first" || rc=$?
[[ $rc -eq 1 ]] && grep -q "this machine has no interface with 10.77.0.2" "$tmp/not_first.log" ||
  { cat "$tmp/not_first.log" >&2; fail "cluster.sh on a host other than the first was not refused"; }
# The README's example file parses (it is refused only because this is not its first host).
rc=0; cluster_up "$repo/deploy/config/hosts.example" "$tmp/example.log" --run-dir "$tmp/run-example" || rc=$?
[[ $rc -eq 1 ]] && grep -q "this machine has no interface with 10.0.0.1 (ws-1)" "$tmp/example.log" ||
  { cat "$tmp/example.log" >&2; fail "deploy/config/hosts.example did not parse"; }
printf '%s\n' "$good0" "$good1" "$good2" > "$tmp/hosts"
rc=0; cluster_up "$tmp/hosts" "$tmp/actors.log" --actors 3 --run-dir "$tmp/run-actors" || rc=$?
[[ $rc -eq 2 ]] && grep -q -- "--actors and --hosts" "$tmp/actors.log" || fail "--actors with --hosts was not refused"
echo "bad input refused"

# ---- a cluster across the three hosts --------------------------------------------------------
GWNAV_CLUSTER_STABLE_S=3 cluster_up "$tmp/hosts" "$tmp/up.log" --run-dir "$run" &
up_pid=$!
wait_for 60 "$tmp/up.log" "3 actors started" || fail "the actors did not start"
wait_for 90 "$tmp/up.log" "actors 3/3" || fail "no status line with the three actors"
for i in 0 1 2; do
  wait_for 60 "$run/logs/learner.log" "actor $i joined" || fail "actor $i never joined the learner"
  gw_processes_in "${netns_names[$i]}" > "$tmp/ps.$i"
  grep -q -- "gw-actor .*--actor-id $i " "$tmp/ps.$i" || { cat "$tmp/ps.$i" >&2;
    fail "actor $i does not run in ${netns_names[$i]}"; }
done
wait_for 120 "$tmp/up.log" "success [0-9]" || fail "no evaluation round"
in_h0 "$bin/gw-monitor" status --once --domain "$domain" --transport multihost \
  --dds-peers 10.77.0.1,10.77.0.2,10.77.0.3 --discovery-s 4 > "$tmp/status.txt" 2>&1 ||
  { cat "$tmp/status.txt" >&2; fail "gw-monitor status on the multihost domain failed"; }
for address in 10.77.0.1 10.77.0.2 10.77.0.3; do
  grep "actor" "$tmp/status.txt" | grep -q "@$address" || { cat "$tmp/status.txt" >&2; fail "the monitor sees no actor on $address"; }
done
grep -q "learner.*@10.77.0.1" "$tmp/status.txt" || { cat "$tmp/status.txt" >&2; fail "the monitor does not place the learner on 10.77.0.1"; }
echo "training across three hosts"

# ---- host 2 cut off for 25 s, then back ------------------------------------------------------
newest_steps() { tail -n 1 "$run/metrics.csv" | cut -d, -f2; }
netns_cut 2
wait_for 30 "$run/logs/learner.log" "actor 2 lost" || fail "the learner did not notice actor 2 gone"
steps_cut=$(newest_steps)
sleep 25  # with the 3 s above, longer than the multihost profile's 20 s DDS lease
steps_later=$(newest_steps)
(( steps_later > steps_cut )) || fail "the learner stopped training while host 2 was cut off ($steps_cut -> $steps_later env steps)"
netns_mend 2
mended_at=$SECONDS
wait_for 90 "$run/logs/learner.log" "actor 2 joined" 2 || fail "actor 2 did not rejoin after its link came back"
rejoin_s=$((SECONDS - mended_at))
rejoined_at=$(grep -n "actor 2 joined" "$run/logs/learner.log" | tail -n 1 | cut -d: -f1)
deadline=$((SECONDS + 120))
until tail -n "+$rejoined_at" "$run/logs/learner.log" | grep -q "episodes over 3 live actors"; do
  (( SECONDS < deadline )) || fail "no evaluation round with all three actors after the rejoin"
  sleep 0.5
done
echo "host 2 cut off: training went on ($steps_cut -> $steps_later env steps); it rejoined $rejoin_s s after its link came back"

# ---- a remote actor whose wrapper died: the next start stops the orphan ----------------------
# What a connection that died unnoticed leaves (its remote shell gone, its actor running on),
# made on purpose: SIGKILL actor 1's remote wrapper and its stdin watcher, not the actor.
wrapper=$(cut -d' ' -f1 "$run/cluster/actor-1.pid")
orphan=$(pgrep -P "$wrapper" -x gw-actor) || fail "no gw-actor under actor 1's remote wrapper"
watchers=$(pgrep -P "$wrapper" -x sh || true)
kill -KILL "$wrapper" $watchers $(for w in $watchers; do pgrep -P "$w"; done) 2>/dev/null || true
wait_for 30 "$run/logs/actor-1.log" "actor $domain-1 of an earlier connection still runs (pid $orphan)" ||
  fail "the restarted remote actor did not stop the orphan of its dead wrapper"
deadline=$((SECONDS + 40))
until ! kill -0 "$orphan" 2>/dev/null && [[ $(actor_pids "$h1" 1 | wc -l) -eq 1 ]]; do
  (( SECONDS < deadline )) || fail "host 1 does not run exactly one actor 1 after the restart"
  sleep 0.3
done
echo "a dead wrapper's orphan was stopped by the next start; one actor 1 runs"

# ---- down stops every host's processes -------------------------------------------------------
in_h0 "$repo/deploy/cluster.sh" down --run-dir "$run" > "$tmp/down.log" 2>&1 || fail "down failed"
deadline=$((SECONDS + 30))
while kill -0 "$up_pid" 2>/dev/null; do (( SECONDS < deadline )) || fail "up still runs after down"; sleep 0.2; done
wait "$up_pid" || fail "up exited with an error status after down"
up_pid=""
deadline=$((SECONDS + 30))
until no_gw_processes_left; do (( SECONDS < deadline )) || fail "processes left after down"; sleep 0.3; done
compgen -G "$run/cluster/*.stdin" > /dev/null && fail "FIFOs left in $run/cluster"
grep -q "stop requested: writing a final checkpoint" "$run/logs/learner.log" || fail "the learner did not stop cleanly"
echo "PASS: refused bad input; trained across 3 namespaces; survived a cut host; clean down"
