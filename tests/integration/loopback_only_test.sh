#!/usr/bin/env bash
# No gwnav packet leaves loopback. Runs inside a network namespace of its own (so no other
# traffic on the machine can move its counters) that has lo and a dummy interface gw0 with an
# address, which is exactly where Fast DDS's untouched defaults would send discovery multicast.
#   1. the given DDS tests run there (the wire round trip: every topic, two processes; the
#      1.2 MB weights over loopback and shared memory): gw0's tx_packets and the namespace's
#      OutMcastPkts must not move, lo's must;
#   2. control: one participant with Fast DDS's untouched defaults must move gw0's counter,
#      or this check could not see traffic at all and proves nothing.
# Usage: loopback_only_test.sh PEER_BIN DEFAULTS_PROFILE_XML TEST_BIN...
# Exit 77 (CTest: skipped) without the privileges for a network namespace.
set -euo pipefail

if [[ "${1:-}" != "--inside" ]]; then
  if ! unshare --net true 2>/dev/null; then
    echo "SKIP: creating a network namespace needs root (CAP_SYS_ADMIN)"
    exit 77
  fi
  exec unshare --net "$0" --inside "$@"
fi
shift
peer=$1 defaults_xml=$2
shift 2

ip link set lo up
if ! ip link add gw0 type veth peer name gw1; then
  echo "SKIP: this kernel offers no veth interfaces for the check"
  exit 77
fi
# The kernel itself sends IPv6 neighbour discovery and MLD reports when a link comes up; they
# would move the counter without any gwnav packet. gwnav's check is about IPv4 UDP: IPv6 off.
for dev in gw0 gw1; do
  echo 1 >"/proc/sys/net/ipv6/conf/$dev/disable_ipv6" 2>/dev/null || true
done
# 198.18.0.0/15 is the benchmarking range (RFC 2544): it exists only inside this namespace.
ip addr add 198.18.0.1/24 dev gw0
ip link set gw1 up
ip link set gw0 up

# /proc/net/dev is per network namespace (unlike /sys/class/net, which shows the host's).
tx() { sed 's/:/ /' /proc/net/dev | awk -v dev="$1" '$1 == dev { print $11 }'; }
out_mcast() {  # OutMcastPkts of this namespace's IpExt counters
  awk '/^IpExt:/ { if (!n++) { for (i = 1; i <= NF; i++) if ($i == "OutMcastPkts") c = i }
                   else print $c }' /proc/net/netstat
}

gw0_before=$(tx gw0) lo_before=$(tx lo) mcast_before=$(out_mcast)
for test_bin in "$@"; do "$test_bin" --gtest_brief=1; done
gw0_after=$(tx gw0) lo_after=$(tx lo) mcast_after=$(out_mcast)
echo "gwnav profiles: gw0 tx $((gw0_after - gw0_before)) packets," \
     "lo tx $((lo_after - lo_before)), OutMcastPkts $((mcast_after - mcast_before))"

status=0
if (( lo_after - lo_before == 0 )); then
  echo "FAIL: no traffic on lo at all: the tests did not run"; status=1
fi
if (( gw0_after != gw0_before )); then
  echo "FAIL: gwnav sent $((gw0_after - gw0_before)) packets on a non-loopback interface"; status=1
fi
if (( mcast_after != mcast_before )); then
  echo "FAIL: gwnav sent $((mcast_after - mcast_before)) multicast packets"; status=1
fi

control_before=$(tx gw0)
"$peer" discover --dds-profiles "$defaults_xml" --transport fastdds_defaults \
  --domain "${GWNAV_TEST_DOMAIN}" --expect 1000 --seconds 3 >/dev/null 2>&1 || true
control_after=$(tx gw0)
echo "control, Fast DDS defaults: gw0 tx $((control_after - control_before)) packets"
if (( control_after == control_before )); then
  echo "FAIL: the control sent nothing on gw0: this check cannot see off-loopback traffic"
  status=1
fi
exit $status
