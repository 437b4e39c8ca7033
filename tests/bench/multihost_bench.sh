#!/usr/bin/env bash
# The wire across machines: wire_bench over the multihost profile between three network
# namespaces on a bridge (tests/support/netns_hosts.sh), the reader/writer of the learner in
# host 0 and the actors' side split over hosts 1 and 2, on a clean network and then with
# --loss-percent packet loss (and --delay-ms delay where the kernel has tc netem; this one may
# not: the output says what was applied). Prints wire_bench's JSON per condition.
# Needs root. Usage: tests/bench/multihost_bench.sh [--writers N] [--readers N] [--seconds S]
#                                                  [--loss-percent P] [--delay-ms D] [--domain ID]
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin_dir=${GWNAV_BIN_DIR:-$repo_root/build/bin}
writers=15 readers=15 seconds=6 loss_percent=0.5 delay_ms=1 domain=86
while (( $# )); do
  case $1 in
    --writers) writers=$2; shift 2 ;;
    --readers) readers=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --loss-percent) loss_percent=$2; shift 2 ;;
    --delay-ms) delay_ms=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    *) echo "multihost_bench.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[[ $(id -u) -eq 0 ]] || { echo "multihost_bench.sh: network namespaces need root" >&2; exit 1; }
source "$repo_root/tests/support/netns_hosts.sh"
trap netns_hosts_down EXIT
netns_hosts_up "gwbench$$" 3
export GWNAV_DDS_PEERS=10.77.0.1,10.77.0.2,10.77.0.3
export GWNAV_QOS_PROFILES=${GWNAV_QOS_PROFILES:-$bin_dir/../share/gwnav/qos_profiles.xml}
children="${netns_names[1]},${netns_names[2]}"

measure() {  # measure LABEL
  echo "== $1: $writers writers and $readers readers on hosts 1-2, the learner's side on host 0"
  ip netns exec "${netns_names[0]}" "$bin_dir/wire_bench" --transports multihost \
    --child-netns "$children" --writers "$writers" --readers "$readers" --seconds "$seconds" \
    --domain "$domain" --log-level warn
}
measure "clean bridge"

applied=""
for host in "${netns_names[@]}"; do
  if ip netns exec "$host" tc qdisc add dev eth0 root netem delay "${delay_ms}ms" \
      loss "${loss_percent}%" 2>/dev/null; then
    applied="tc netem delay $delay_ms ms, loss $loss_percent %"
  fi
done
if [[ -z "$applied" ]]; then
  netns_drop "$loss_percent"
  applied="nftables random drop $loss_percent % on every host's eth0, no delay (no tc netem in this kernel)"
fi
measure "$applied"
[[ "$applied" == nftables* ]] && echo "nftables dropped $(netns_dropped) packets during that measurement"
