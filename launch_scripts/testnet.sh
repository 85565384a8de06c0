#!/usr/bin/env bash
# Test hosts on one machine: N network namespaces joined by a bridge, each a "host" with its own
# address, loopback, multicast route and port space (so the ~120 DDS participants per host limit
# applies per namespace), for running a real multi-host swarm in tests. Needs root and iproute2.
#
# usage: launch_scripts/testnet.sh up N [--name NAME] [--subnet K]
#        launch_scripts/testnet.sh down [--name NAME]
#        launch_scripts/testnet.sh exec I [--name NAME] -- COMMAND [ARGS...]
#        launch_scripts/testnet.sh link I up|down [--name NAME]    (a partition: host I's link)
#        launch_scripts/testnet.sh loss I PERCENT [--name NAME]    (drop that share of the packets
#                                  host I receives on its link, at random; 0 ends it; needs nft)
#        launch_scripts/testnet.sh list [--name NAME]
#
#   --name NAME   prefix of every namespace and link (default hsnet; at most 8 characters, so
#                 interface names stay within Linux's 15): namespaces NAME-0 .. NAME-(N-1),
#                 bridge NAME-br, host I's end of its veth pair NAME-vI (eth0 inside)
#   --subnet K    host I gets 10.77.K.(I+1)/24 (default K = 0; 0..=255); use one K per
#                 concurrent test network
#
# `up` removes a stale network of the same name first; `down` removes the namespaces (which
# kills nothing: stop the processes first, `exec` children die with their commands) and the
# bridge, and succeeds when there is nothing to remove. Exit codes: 0 done, 1 failed, 2 bad use.
set -euo pipefail

usage() { sed -n '2,24p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }
die() { echo "testnet.sh: $*" >&2; exit 1; }

[ $# -ge 1 ] || usage
cmd="$1"; shift
name=hsnet subnet=0 count="" host="" state="" rest=()
case "$cmd" in
  up) [ $# -ge 1 ] || usage; count="$1"; shift ;;
  exec|link|loss) [ $# -ge 1 ] || usage; host="$1"; shift ;;
  down|list) ;;
  -h|--help) usage ;;
  *) echo "testnet.sh: unknown command $cmd (up, down, exec, link, loss, list)" >&2; exit 2 ;;
esac
if [ "$cmd" = link ]; then
  [ $# -ge 1 ] || usage; state="$1"; shift
  case "$state" in up|down) ;; *) echo "testnet.sh: link state $state must be up or down" >&2; exit 2 ;; esac
fi
percent=""
if [ "$cmd" = loss ]; then
  [ $# -ge 1 ] || usage; percent="$1"; shift
  case "$percent" in ''|*[!0-9]*) echo "testnet.sh: loss $percent must be a whole percentage 0..=100" >&2; exit 2 ;; esac
  [ "$percent" -le 100 ] || { echo "testnet.sh: loss $percent must be a whole percentage 0..=100" >&2; exit 2; }
fi
while [ $# -gt 0 ]; do
  case "$1" in
    --name) [ $# -ge 2 ] || usage; name="$2"; shift 2 ;;
    --subnet) [ $# -ge 2 ] || usage; subnet="$2"; shift 2 ;;
    --) shift; rest=("$@"); break ;;
    *) echo "testnet.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
case "$name" in ''|*[!a-z0-9]*) echo "testnet.sh: --name $name must be lowercase letters and digits" >&2; exit 2 ;; esac
[ ${#name} -le 8 ] || { echo "testnet.sh: --name $name is longer than 8 characters" >&2; exit 2; }
case "$subnet" in ''|*[!0-9]*) echo "testnet.sh: --subnet $subnet must be 0..=255" >&2; exit 2 ;; esac
[ "$subnet" -le 255 ] || { echo "testnet.sh: --subnet $subnet must be 0..=255" >&2; exit 2; }
if [ -n "$count" ]; then
  case "$count" in ''|*[!0-9]*|0) echo "testnet.sh: N = $count must be 1..=200" >&2; exit 2 ;; esac
  [ "$count" -le 200 ] || { echo "testnet.sh: N = $count must be 1..=200" >&2; exit 2; }
fi
if [ -n "$host" ]; then
  case "$host" in ''|*[!0-9]*) echo "testnet.sh: host $host is not a host number" >&2; exit 2 ;; esac
fi
[ "$(id -u)" -eq 0 ] || die "needs root (ip netns)"
command -v ip >/dev/null || die "needs iproute2 (ip)"

namespaces() { ip netns list | awk '{print $1}' | grep -E "^$name-[0-9]+$" || true; }

down() {
  for ns in $(namespaces); do
    ip netns pids "$ns" 2>/dev/null | xargs -r kill -KILL 2>/dev/null || true
    ip netns del "$ns" 2>/dev/null || true
  done
  ip link del "$name-br" 2>/dev/null || true
}

case "$cmd" in
  up)
    down
    ip link add "$name-br" type bridge mcast_snooping 0 || die "cannot create bridge $name-br"
    ip link set "$name-br" up
    for ((i = 0; i < count; i++)); do
      ns="$name-$i"
      ip netns add "$ns" || { down; die "cannot create namespace $ns"; }
      ip link add "$name-v$i" type veth peer name eth0 netns "$ns" || { down; die "cannot create veth for $ns"; }
      ip link set "$name-v$i" master "$name-br" up
      ip -n "$ns" link set lo up
      ip -n "$ns" addr add "10.77.$subnet.$((i + 1))/24" dev eth0
      ip -n "$ns" link set eth0 up multicast on
      ip -n "$ns" route add 224.0.0.0/4 dev eth0
    done
    echo "testnet.sh: $count hosts $name-0..$name-$((count - 1)) on 10.77.$subnet.0/24 (bridge $name-br)" >&2
    ;;
  down)
    down
    ;;
  exec)
    ip netns list | awk '{print $1}' | grep -qx "$name-$host" || die "no host $name-$host (testnet.sh up first)"
    [ ${#rest[@]} -gt 0 ] || usage
    exec ip netns exec "$name-$host" "${rest[@]}"
    ;;
  link)
    ip link show "$name-v$host" >/dev/null 2>&1 || die "no host $name-$host (testnet.sh up first)"
    # the host's own end: its eth0 goes down (a partition), and its bridge port too
    ip -n "$name-$host" link set eth0 "$state"
    ip link set "$name-v$host" "$state"
    # a link going down takes its routes with it: the multicast route comes back with the link
    if [ "$state" = up ]; then ip -n "$name-$host" route replace 224.0.0.0/4 dev eth0; fi
    ;;
  loss)
    ip netns list | awk '{print $1}' | grep -qx "$name-$host" || die "no host $name-$host (testnet.sh up first)"
    command -v nft >/dev/null || die "needs nft (apt-get install nftables)"
    ip netns exec "$name-$host" nft delete table inet hsloss 2>/dev/null || true
    if [ "$percent" -gt 0 ]; then
      # meta random is uniform over 32 bits: drop below PERCENT/100 of 2^32
      limit=$(( (percent * 4294967296) / 100 ))
      [ "$limit" -le 4294967295 ] || limit=4294967295
      ip netns exec "$name-$host" nft -f - <<NFT || die "cannot set loss on $name-$host"
table inet hsloss {
  chain input {
    type filter hook input priority 0;
    iifname "eth0" meta random < $limit drop
  }
}
NFT
    fi
    ;;
  list)
    for ns in $(namespaces); do
      echo "$ns $(ip -n "$ns" -4 -o addr show dev eth0 | awk '{print $4}')"
    done
    ;;
esac
