#!/usr/bin/env bash
# What discovery costs across machines under the multihost profile, whose participants announce
# themselves by unicast to every host (maxInitialPeersRange ports on each, every
# leaseAnnouncement). Three network namespaces on a bridge (tests/support/netns_hosts.sh); on
# each, --per-host participants that only discover (gw-monitor status: a reader on every gwnav
# topic, no data). Prints the bytes/s on the hosts' links once discovery has settled, and how
# long until a participant on host 0 saw every other one's endpoints. Needs root.
# (A Discovery Server is no like-for-like alternative here: it relays only what matches, and
# these readers match nothing, so its figure would be a floor, not a comparison.)
# Usage: tests/bench/discovery_bench.sh [--per-host N] [--settle-s S] [--window-s S] [--domain ID]
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin_dir=${GWNAV_BIN_DIR:-$repo_root/build/bin}
per_host=8 settle_s=20 window_s=20 domain=85
while (( $# )); do
  case $1 in
    --per-host) per_host=$2; shift 2 ;;
    --settle-s) settle_s=$2; shift 2 ;;
    --window-s) window_s=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    *) echo "discovery_bench.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[[ $(id -u) -eq 0 ]] || { echo "discovery_bench.sh: network namespaces need root" >&2; exit 1; }
source "$repo_root/tests/support/netns_hosts.sh"
work=$(mktemp -d "${TMPDIR:-/tmp}/discovery_bench.XXXXXX")
trap 'netns_hosts_down; rm -rf "$work"' EXIT
netns_hosts_up "gwdisc$$" 3
export GWNAV_DDS_PEERS=10.77.0.1,10.77.0.2,10.77.0.3
export GWNAV_QOS_PROFILES=${GWNAV_QOS_PROFILES:-$bin_dir/../share/gwnav/qos_profiles.xml}
total=$((3 * per_host))

link_bytes() {  # rx + tx bytes of every host's eth0
  local host sum=0 rx tx
  for host in "${netns_names[@]}"; do
    rx=$(ip netns exec "$host" cat /sys/class/net/eth0/statistics/rx_bytes)
    tx=$(ip netns exec "$host" cat /sys/class/net/eth0/statistics/tx_bytes)
    sum=$((sum + rx + tx))
  done
  echo "$sum"
}

measure() {  # measure MODE
  local mode=$1 pids=() host i
  unset ROS_DISCOVERY_SERVER
  local start=$SECONDS
  for host in "${netns_names[@]}"; do
    for ((i = 0; i < per_host; i++)); do
      ip netns exec "$host" "$bin_dir/gw-monitor" status --domain "$domain" --transport multihost \
        --duration-s $((settle_s + window_s + 30)) > "$work/$mode.$host.$i.log" 2>&1 &
      pids+=($!)
    done
  done
  # The first monitor of host 0 lists every participant it knows each second; count the monitors.
  local seen=0 deadline=$((SECONDS + settle_s + window_s)) all_s="not within $((settle_s + window_s)) s"
  while (( SECONDS < deadline )); do
    seen=$(ip netns exec "${netns_names[0]}" "$bin_dir/gw-monitor" list --domain "$domain" \
             --transport multihost --discovery-s 2 2>/dev/null | grep -o 'monitor:[0-9]*' | sort -u | wc -l)
    if (( seen >= total )); then all_s="$((SECONDS - start)) s"; break; fi
  done
  sleep $(( settle_s > SECONDS - start ? settle_s - (SECONDS - start) : 0 ))
  local b0 b1
  b0=$(link_bytes); sleep "$window_s"; b1=$(link_bytes)
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  echo "{\"discovery\": \"$mode\", \"participants\": $total, \"hosts\": 3," \
       "\"link_bytes_per_s\": $(( (b1 - b0) / window_s )), \"all_seen_from_host0\": \"$all_s\"}"
}
echo "== $per_host discovering participants on each of 3 hosts, domain $domain"
measure unicast
