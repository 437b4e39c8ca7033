#!/bin/sh
# The remote shell of deploy/cluster.sh --hosts for network-namespace hosts
# (tests/support/netns_hosts.sh): `netns_shell.sh NAME COMMAND` runs the sh command line COMMAND
# inside namespace NAME, as `ssh NAME COMMAND` would on host NAME.
[ $# -eq 2 ] || { echo "usage: netns_shell.sh NAMESPACE COMMAND" >&2; exit 2; }
exec ip netns exec "$1" sh -c "$2"
