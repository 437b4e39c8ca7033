#!/usr/bin/env bash
# deploy/cluster.sh up --hosts over real ssh, as on a lab's machines: hosts 1 and 2 (network
# namespaces, tests/support/netns_hosts.sh) each run an sshd of this test's own (its own host
# key, root login by a key made here, nothing of the machine's ssh set-up used), and cluster.sh
# in host 0 reaches them with its default remote shell, plain ssh in batch mode:
#   - an unreachable ssh host is refused before anything starts;
#   - the remote actors run under sshd in their namespaces, join the learner, and their logs
#     come back over ssh into the run dir;
#   - an actor killed on its host is restarted over ssh;
#   - a host cut off until ssh gives up leaves its actor running (its sshd never heard): once
#     it is back, the orphan ends and one actor per id runs;
#   - `down` stops them on their hosts (their stdin ends over the connection).
# Needs root and sshd (deploy/setup.sh --cluster-tests); skipped (exit 77) otherwise.
# CTest label "ssh": deploy/test.sh --cluster-tests runs it, the default run does not.
set -euo pipefail

repo=${GWNAV_SOURCE_DIR:?GWNAV_SOURCE_DIR not set}
source "$repo/tests/support/script_helpers.sh"  # quick_config, wait_for
bin=${GWNAV_BIN_DIR:-$repo/build/bin}
domain=${GWNAV_TEST_DOMAIN:?GWNAV_TEST_DOMAIN not set}
[[ $(id -u) -eq 0 ]] || { echo "SKIP: network namespaces need root"; exit 77; }
[[ -x /usr/sbin/sshd ]] && command -v ssh > /dev/null ||
  { echo "SKIP: no sshd/ssh: install them with deploy/setup.sh --cluster-tests"; exit 77; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/gwnav_ssh.XXXXXX")
chmod 700 "$tmp"
run="$tmp/run"
up_pid=""
source "$repo/tests/support/netns_hosts.sh"
cleanup() {
  [[ -n "$up_pid" ]] && kill -KILL "$up_pid" 2>/dev/null || true
  netns_hosts_down
  [[ -n "${KEEP_TMP:-}" ]] || rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$tmp/up.log" "$run/logs/learner.log" "$run/logs/actor-1.log" "$tmp"/sshd-*.log; do
    [[ -f "$f" ]] && { echo "--- $f (tail)" >&2; tail -n 30 "$f" >&2; }
  done
  exit 1
}
actor_pids_in() {  # the gw-actor pids running in namespace $1
  local p
  for p in $(ip netns pids "$1" 2>/dev/null); do
    [[ "$(cat "/proc/$p/comm" 2>/dev/null)" == gw-actor ]] && echo "$p"
  done
  return 0
}

netns_hosts_up "gwssh$$" 3
ssh-keygen -q -t ed25519 -N '' -f "$tmp/client_key"
ssh-keygen -q -t ed25519 -N '' -f "$tmp/host_key"
cp "$tmp/client_key.pub" "$tmp/authorized_keys"
mkdir -p /run/sshd
for i in 1 2; do
  cat > "$tmp/sshd_config.$i" <<CONF
ListenAddress ${netns_addresses[$i]}
Port 22
HostKey $tmp/host_key
PidFile $tmp/sshd.$i.pid
AuthorizedKeysFile $tmp/authorized_keys
PermitRootLogin prohibit-password
PasswordAuthentication no
KbdInteractiveAuthentication no
UsePAM no
StrictModes no
CONF
  ip netns exec "${netns_names[$i]}" /usr/sbin/sshd -D -f "$tmp/sshd_config.$i" \
    -E "$tmp/sshd-$i.log" &
done
export GWNAV_REMOTE_SHELL="ssh -i $tmp/client_key -o BatchMode=yes -o ConnectTimeout=5 \
-o ServerAliveInterval=5 -o ServerAliveCountMax=3 \
-o StrictHostKeyChecking=no -o UserKnownHostsFile=/dev/null -o LogLevel=ERROR"
deadline=$((SECONDS + 20))
until ip netns exec "${netns_names[0]}" $GWNAV_REMOTE_SHELL 10.77.0.3 true 2>/dev/null; do
  (( SECONDS < deadline )) || fail "sshd in host 2 does not answer"; sleep 0.3
done

quick_config "$repo/deploy/config/learner.pbtxt" > "$tmp/learner.pbtxt"
quick_config "$repo/deploy/config/actor_worker.pbtxt" > "$tmp/actor.pbtxt"
cluster_up() {  # cluster_up HOSTS_FILE LOG RUN_DIR
  ip netns exec "${netns_names[0]}" "$repo/deploy/cluster.sh" up --hosts "$1" \
    --config "$tmp/learner.pbtxt" --actor-config "$tmp/actor.pbtxt" --domain "$domain" \
    --run-dir "$3" > "$2" 2>&1
}

# An ssh host that does not answer (no machine has 10.77.0.9): refused, nothing started.
printf '%s\n' "${netns_names[0]} 10.77.0.1 1 $bin" "10.77.0.9 10.77.0.9 1 $bin" > "$tmp/bad.hosts"
rc=0; cluster_up "$tmp/bad.hosts" "$tmp/bad.log" "$tmp/run-bad" || rc=$?
[[ $rc -eq 1 ]] && grep -q "host 10.77.0.9 (10.77.0.9) is unreachable through 'ssh" "$tmp/bad.log" ||
  { cat "$tmp/bad.log" >&2; fail "an unreachable ssh host was not refused"; }
[[ -z "$(actor_pids_in "${netns_names[0]}")" ]] || fail "the refused cluster left an actor running"

# Hosts 1 and 2 by their addresses, which is what ssh connects to.
printf '%s\n' "${netns_names[0]} 10.77.0.1 1 $bin" "10.77.0.2 10.77.0.2 1 $bin" \
  "10.77.0.3 10.77.0.3 1 $bin" > "$tmp/hosts"
GWNAV_CLUSTER_STABLE_S=3 cluster_up "$tmp/hosts" "$tmp/up.log" "$run" &
up_pid=$!
wait_for 90 "$tmp/up.log" "actors 3/3" || fail "no status line with the three actors"
for i in 1 2; do
  wait_for 60 "$run/logs/learner.log" "actor $i joined" || fail "remote actor $i never joined"
  [[ -n "$(actor_pids_in "${netns_names[$i]}")" ]] || fail "no gw-actor in ${netns_names[$i]}"
  wait_for 30 "$run/logs/actor-$i.log" "\[gw-actor:$i\]" ||
    fail "the log of remote actor $i did not come back over ssh"
done
wait_for 120 "$tmp/up.log" "success [0-9]" || fail "no evaluation round"

# Killed on its host, actor 2 comes back over ssh.
old=$(actor_pids_in "${netns_names[2]}")
kill -KILL $old
wait_for 30 "$tmp/up.log" "actor-2 (pid [0-9]*) ended" || fail "the supervisor did not notice the remote actor die"
wait_for 60 "$run/logs/learner.log" "actor 2 joined" 2 || fail "the remote actor was not restarted"
new=$(actor_pids_in "${netns_names[2]}")
[[ -n "$new" && "$new" != "$old" ]] || fail "no new gw-actor in host 2"

# Host 1 cut off longer than ssh's keep-alive (3 x 5 s): the local ssh gives up, but the remote
# sshd never hears of it and its actor runs on. Once the cable is back, either the old session
# learns it is dead (the server's retransmission meets a reset) and its wrapper stops the actor,
# or the supervisor's new connection stops the orphan first (pid file; the netns test forces
# that path). Either way: the orphan ends and one actor 1 runs, not two.
orphan=$(actor_pids_in "${netns_names[1]}")
netns_cut 1
wait_for 40 "$tmp/up.log" "actor-1 (pid [0-9]*) ended" || fail "ssh to the cut host did not give up"
kill -0 $orphan 2>/dev/null || fail "the cut host's actor did not run on (the test would prove nothing)"
netns_mend 1
deadline=$((SECONDS + 120))
until ! kill -0 $orphan 2>/dev/null && [[ $(actor_pids_in "${netns_names[1]}" | wc -l) -eq 1 ]]; do
  (( SECONDS < deadline )) || fail "host 1 runs $(actor_pids_in "${netns_names[1]}" | wc -l) actors, not one"
  sleep 0.3
done
how="its old session ended it"
grep -q "actor $domain-1 of an earlier connection still runs (pid $orphan)" "$run/logs/actor-1.log" &&
  how="the new connection stopped it"
echo "the orphan of a dead connection is gone ($how); one actor 1 runs"

ip netns exec "${netns_names[0]}" "$repo/deploy/cluster.sh" down --run-dir "$run" > "$tmp/down.log" 2>&1 ||
  fail "down failed"
deadline=$((SECONDS + 40))
while kill -0 "$up_pid" 2>/dev/null; do (( SECONDS < deadline )) || fail "up still runs after down"; sleep 0.2; done
wait "$up_pid" || fail "up exited with an error status after down"
up_pid=""
deadline=$((SECONDS + 30))
until [[ -z "$(actor_pids_in "${netns_names[1]}")$(actor_pids_in "${netns_names[2]}")" ]]; do
  (( SECONDS < deadline )) || fail "remote actors still run 30 s after down"; sleep 0.3
done
grep -q "actor 1 stops: " "$run/logs/actor-1.log" ||
  fail "remote actor 1 did not log a clean stop"
echo "PASS: over ssh: unreachable host refused, remote actors joined, logged, restarted, stopped by down"
