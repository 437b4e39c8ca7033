# A cluster over several machines, for deploy/cluster.sh up --hosts FILE (sourced; the caller
# defines log() and the arrays this file fills).
#
# The hosts file: one host per line, four fields separated by spaces, '#' starts a comment:
#   NAME      ADDRESS    ACTORS  BIN_DIR
#   ws-1      10.0.0.1   3       /home/lab/gwnav/build/bin
#   node-a    10.0.0.2   8       /opt/gwnav/bin
# NAME is what the remote shell is given (an ssh host name or alias), ADDRESS the IPv4 address
# DDS uses on that host (every host must reach every other on it), ACTORS how many gw-actor
# processes run there (0-64), BIN_DIR where that host has the gwnav binaries (gw-actor; the
# first host also gw-learner). The first host runs the learner, and cluster.sh runs on it.
#
# A remote actor runs as `REMOTE_SHELL NAME COMMAND`, where COMMAND is one POSIX sh command
# line. Its stdin is a FIFO that a holder process of the supervisor keeps open: when the holder
# ends (down, the supervisor stopped) or the connection drops, the remote wrapper sees end of
# file and sends SIGTERM to the actor, so no actor outlives the cluster that started it. Its
# stdout and stderr come back over the connection into the run dir's logs/actor-N.log.

host_names=() host_addresses=() host_actors=() host_bins=()

# parse_hosts FILE: fills host_* or prints "FILE:LINE: what is wrong" and returns 1.
parse_hosts() {
  local file=$1 line lineno=0 fields n
  [[ -f "$file" ]] || { echo "cluster.sh: --hosts: no file '$file'" >&2; return 1; }
  while IFS= read -r line || [[ -n "$line" ]]; do
    lineno=$((lineno + 1))
    line=${line%%#*}
    read -r -a fields <<< "$line" || true
    n=${#fields[@]}
    (( n == 0 )) && continue
    local where="$file:$lineno"
    if (( n != 4 )); then
      echo "cluster.sh: $where: expected 4 fields 'NAME ADDRESS ACTORS BIN_DIR', got $n: '$line'" >&2
      return 1
    fi
    local name=${fields[0]} address=${fields[1]} count=${fields[2]} bin=${fields[3]}
    [[ "$name" =~ ^[A-Za-z0-9][A-Za-z0-9._@-]*$ ]] ||
      { echo "cluster.sh: $where: host name '$name' may hold only letters, digits and . _ @ -" >&2; return 1; }
    if ! valid_ipv4 "$address"; then
      echo "cluster.sh: $where: address '$address' of $name is not a dotted IPv4 unicast address" >&2
      return 1
    fi
    [[ "$count" =~ ^[0-9]+$ && "$count" -le 64 ]] ||
      { echo "cluster.sh: $where: actor count '$count' of $name is not an integer in 0..64" >&2; return 1; }
    [[ "$bin" == /* ]] ||
      { echo "cluster.sh: $where: bin dir '$bin' of $name must be an absolute path" >&2; return 1; }
    local i
    for i in "${!host_names[@]}"; do
      [[ "${host_names[$i]}" == "$name" ]] &&
        { echo "cluster.sh: $where: host $name is listed twice" >&2; return 1; }
      [[ "${host_addresses[$i]}" == "$address" ]] &&
        { echo "cluster.sh: $where: address $address is listed twice (${host_names[$i]} and $name)" >&2; return 1; }
    done
    host_names+=("$name"); host_addresses+=("$address"); host_actors+=("$count"); host_bins+=("$bin")
  done < "$file"
  (( ${#host_names[@]} > 0 )) || { echo "cluster.sh: $file lists no host" >&2; return 1; }
  local total=0
  for n in "${host_actors[@]}"; do total=$((total + n)); done
  (( total > 0 )) || { echo "cluster.sh: $file starts no actor (every ACTORS is 0)" >&2; return 1; }
  return 0
}

valid_ipv4() {
  local IFS=. octets o
  read -r -a octets <<< "$1"
  [[ "$1" =~ ^[0-9]+\.[0-9]+\.[0-9]+\.[0-9]+$ ]] || return 1
  for o in "${octets[@]}"; do (( 10#$o <= 255 )) || return 1; done
  (( 10#${octets[0]} != 0 && 10#${octets[0]} < 224 ))
}

# The peers flag value every process gets: all addresses, comma-separated.
host_peer_list() { local IFS=,; printf '%s' "${host_addresses[*]}"; }

# shell_quote WORD...: each word in POSIX single quotes, so any sh on the far side reads it back.
shell_quote() {
  local word out=()
  for word in "$@"; do out+=("'${word//\'/\'\\\'\'}'"); done
  printf '%s' "${out[*]}"
}

# This machine's IPv4 addresses, one per line.
local_ipv4_addresses() { ip -4 -o addr show 2>/dev/null | awk '{ split($4, a, "/"); print a[1] }'; }

# check_hosts: before anything starts, every host is reachable, has its binaries and owns its
# address; the first host is this machine. Prints every problem found and returns 1 if any.
check_hosts() {
  local problems=0 i
  if ! local_ipv4_addresses | grep -qx -- "${host_addresses[0]}"; then
    echo "cluster.sh: the first host of the hosts file runs the learner, and so runs cluster.sh:" \
         "this machine has no interface with ${host_addresses[0]} (${host_names[0]});" \
         "it has: $(local_ipv4_addresses | paste -sd' ')" >&2
    problems=1
  fi
  local exe
  for exe in gw-learner gw-actor; do
    [[ -x "${host_bins[0]}/$exe" ]] || {
      echo "cluster.sh: ${host_names[0]}: ${host_bins[0]}/$exe is missing (build with deploy/setup.sh)" >&2
      problems=1; }
  done
  for ((i = 1; i < ${#host_names[@]}; i++)); do
    local name=${host_names[$i]} probe out rc=0
    # One round trip: whether gw-actor is there, and the host's addresses.
    probe="if [ -x $(shell_quote "${host_bins[$i]}/gw-actor") ]; then echo binaries:yes; else echo binaries:no; fi;"
    probe+=" (ip -4 -o addr show 2>/dev/null | awk '{ split(\$4, a, \"/\"); print \"address:\" a[1] }')"
    out=$(timeout "${GWNAV_HOST_CHECK_S:-20}" "${remote_shell[@]}" "$name" "$probe" 2>&1) || rc=$?
    if (( rc != 0 )) || ! grep -q '^binaries:' <<< "$out"; then
      echo "cluster.sh: host $name (${host_addresses[$i]}) is unreachable through '${remote_shell[*]} $name'" \
           "(exit $rc${out:+: $(tail -1 <<< "$out")})" >&2
      problems=1; continue
    fi
    if grep -qx 'binaries:no' <<< "$out"; then
      echo "cluster.sh: host $name has no ${host_bins[$i]}/gw-actor: build gwnav there" \
           "(deploy/setup.sh) or fix its BIN_DIR in the hosts file" >&2
      problems=1
    fi
    if ! grep -qx "address:${host_addresses[$i]}" <<< "$out"; then
      echo "cluster.sh: host $name has no interface with ${host_addresses[$i]} (it has:" \
           "$(sed -n 's/^address://p' <<< "$out" | paste -sd' '))" >&2
      problems=1
    fi
  done
  return "$problems"
}

# The sh program that runs on the remote host: $1 bin dir, $2 the actor config (base64), $3 a
# tag (domain-actor id), then gw-actor's flags. It ends the actor when its stdin ends (see the
# top of this file). A connection that died without the remote sshd noticing (a network cut)
# can leave an actor running there: the next start of the same tag stops it first, found by the
# pid file ${TMPDIR:-/tmp}/gwnav-actor-TAG.pid, which the program removes when its actor ends.
# The config reaches the actor as an open file whose name is already removed. The actor gets
# SIGTERM once, however many ways the stop arrives: a second one makes it exit at once.
remote_actor_program='
bin=$1; config=$2; tag=$3; shift 3
pidfile="${TMPDIR:-/tmp}/gwnav-actor-$tag.pid"
if [ -f "$pidfile" ]; then
  old=$(cat "$pidfile")
  if [ -n "$old" ] && tr "\0" " " < "/proc/$old/cmdline" 2>/dev/null | grep -q gw-actor; then
    echo "[gwnav-remote] actor $tag of an earlier connection still runs (pid $old): SIGTERM" >&2
    kill -TERM "$old" 2>/dev/null
    i=0
    while kill -0 "$old" 2>/dev/null && [ $i -lt 100 ]; do sleep 0.2; i=$((i + 1)); done
    kill -KILL "$old" 2>/dev/null
  fi
fi
cfg=$(mktemp "${TMPDIR:-/tmp}/gwnav-actor.XXXXXX") || exit 1
printf %s "$config" | base64 -d > "$cfg" || { rm -f "$cfg"; exit 1; }
exec 4< "$cfg"
rm -f "$cfg"
exec 3<&0
"$bin/gw-actor" --config /dev/fd/4 "$@" < /dev/null &
child=$!
echo $child > "$pidfile"
sent=""
trap "[ -z \"\$sent\" ] && sent=1 && kill -TERM $child 2>/dev/null" TERM HUP INT
( cat <&3; kill -TERM $$ ) > /dev/null 2>&1 &
watcher=$!
exec 3<&-
rc=0
while kill -0 $child 2>/dev/null; do wait $child; rc=$?; done
kill $watcher 2>/dev/null
[ "$(cat "$pidfile" 2>/dev/null)" = "$child" ] && rm -f "$pidfile"
exit $rc'

# remote_actor_command BIN_DIR CONFIG_FILE TAG FLAG...: the command line for the remote shell.
remote_actor_command() {
  local bin=$1 config_b64 tag=$3
  config_b64=$(base64 -w0 < "$2")
  shift 3
  printf 'exec sh -c %s gw-remote-actor %s' "$(shell_quote "$remote_actor_program")" \
    "$(shell_quote "$bin" "$config_b64" "$tag" "$@")"
}
