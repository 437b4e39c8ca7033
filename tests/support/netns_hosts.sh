# Several "hosts" on one machine for tests and benchmarks that cross a network (sourced).
# Each host is a network namespace with its own address on one bridge, which lives in a switch
# namespace of its own, so nothing touches this machine's own interfaces:
#
#   <prefix>-h0 eth0 10.77.0.1 --+
#   <prefix>-h1 eth0 10.77.0.2 --+-- br0 in <prefix>-sw
#   <prefix>-h2 eth0 10.77.0.3 --+     (port pI faces host I)
#
# netns_hosts_up PREFIX N   makes them (needs root); sets netns_names, netns_addresses
# netns_cut I / netns_mend I  pulls / plugs host I's cable (its switch port down / up)
# netns_drop PERCENT          drops that share of the packets every host sends (nftables);
#                           netns_dropped prints how many it has dropped
# netns_hosts_down          kills whatever runs in them and deletes them (idempotent)
# tests/support/netns_shell.sh is the remote shell of deploy/cluster.sh for these hosts.

netns_prefix="" netns_names=() netns_addresses=()

netns_hosts_up() {
  netns_prefix=$1
  local n=$2 i
  ip netns add "$netns_prefix-sw"
  ip -n "$netns_prefix-sw" link set lo up
  ip -n "$netns_prefix-sw" link add br0 type bridge
  ip -n "$netns_prefix-sw" link set br0 up
  for ((i = 0; i < n; i++)); do
    local host="$netns_prefix-h$i" address="10.77.0.$((i + 1))"
    ip netns add "$host"
    ip -n "$host" link set lo up
    ip link add eth0 netns "$host" type veth peer name "p$i" netns "$netns_prefix-sw"
    ip -n "$netns_prefix-sw" link set "p$i" master br0
    ip -n "$netns_prefix-sw" link set "p$i" up
    ip -n "$host" addr add "$address/24" dev eth0
    ip -n "$host" link set eth0 up
    netns_names+=("$host"); netns_addresses+=("$address")
  done
}

netns_cut() { ip -n "$netns_prefix-sw" link set "p$1" down; }
netns_mend() { ip -n "$netns_prefix-sw" link set "p$1" up; }

# Random loss on every host's eth0 (this kernel may lack tc netem; nftables has numgen).
netns_drop() {
  local per_mille host
  per_mille=$(awk -v p="$1" 'BEGIN { printf "%d", p * 10 + 0.5 }')
  for host in "${netns_names[@]}"; do
    ip netns exec "$host" nft -f - <<NFT
table inet gwloss {
  chain out {
    type filter hook output priority 0; policy accept;
    oif "eth0" numgen random mod 1000 < $per_mille counter drop
  }
}
NFT
  done
}

# Packets netns_drop has dropped so far, over all hosts.
netns_dropped() {
  local host sum=0 n
  for host in "${netns_names[@]}"; do
    n=$(ip netns exec "$host" nft list table inet gwloss 2>/dev/null |
          awk '/counter packets/ { for (i = 1; i < NF; ++i) if ($i == "packets") print $(i + 1) }')
    sum=$((sum + ${n:-0}))
  done
  echo "$sum"
}

netns_hosts_down() {
  local ns pids
  for ns in "${netns_names[@]}" ${netns_prefix:+"$netns_prefix-sw"}; do
    pids=$(ip netns pids "$ns" 2>/dev/null || true)
    [[ -n "$pids" ]] && kill -KILL $pids 2>/dev/null || true
    ip netns del "$ns" 2>/dev/null || true
  done
  netns_names=() netns_addresses=()
}
