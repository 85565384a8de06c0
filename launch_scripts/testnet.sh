#!/usr/bin/env bash
# Test hosts on one machine: N network namespaces, each a "host" with its own address, loopback,
# multicast route and port space (so the ~120 DDS participants per host limit applies per
# namespace), for running a real multi-host swarm in tests. Needs root and iproute2.
#
# Two kinds of network:
#   bridge (default)  each host's eth0 is a veth into one kernel bridge.
#   --emulated        each host's eth0 is a TAP device on its own VDE switch, joined to a core VDE
#                     switch by a VDE wirefilter (package vde2): the wire's loss, delay and jitter
#                     are set per host while it runs. This is the netem-like link on kernels
#                     without the netem qdisc (this one has none).
#
# usage: launch_scripts/testnet.sh up N [--emulated] [--name NAME] [--subnet K]
#        launch_scripts/testnet.sh down [--name NAME]
#        launch_scripts/testnet.sh exec I [--name NAME] -- COMMAND [ARGS...]
#        launch_scripts/testnet.sh link I up|down [--name NAME]    (a partition: host I's link)
#        launch_scripts/testnet.sh loss I PERCENT [--name NAME]    (drop that share of the packets
#                                  host I receives, at random; 0 ends it; bridge: nftables,
#                                  emulated: the wirefilter)
#        launch_scripts/testnet.sh delay I MS[+JITTER] [--name NAME]   (emulated only: every packet
#                                  host I sends waits MS ms, or uniformly MS-JITTER..MS+JITTER;
#                                  order is kept; 0 ends it)
#        launch_scripts/testnet.sh list [--name NAME]          (each host: address, link up or
#                                  down, and on emulated links its delay and loss)
#
#   --name NAME   prefix of every namespace and link (default hsnet; at most 8 characters, so
#                 interface names stay within Linux's 15): namespaces NAME-0 .. NAME-(N-1),
#                 bridge NAME-br, host I's end of its veth pair NAME-vI (eth0 inside); emulated:
#                 switches, wirefilters and their sockets under /run/hopswarm-testnet/NAME
#   --subnet K    host I gets 10.77.K.(I+1)/24 (default K = 0; 0..=255); use one K per
#                 concurrent test network
#
# A packet from host A to host B meets A's delay and B's loss: with `delay I 5` and `loss I 5` on
# every host, each one-way trip takes 5 ms more and loses 5 % of the packets.
# `up` removes a stale network of the same name first; `down` kills what runs in the namespaces,
# removes them, the bridge and the VDE processes, and succeeds when there is nothing to remove.
# Exit codes: 0 done, 1 failed, 2 bad use.
set -euo pipefail

usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}" >&2; exit 2; }
die() { echo "testnet.sh: $*" >&2; exit 1; }
bad() { echo "testnet.sh: $*" >&2; exit 2; }

[ $# -ge 1 ] || usage
cmd="$1"; shift
name=hsnet subnet=0 count="" host="" state="" emulated=0 rest=()
case "$cmd" in
  up) [ $# -ge 1 ] || usage; count="$1"; shift ;;
  exec|link|loss|delay) [ $# -ge 1 ] || usage; host="$1"; shift ;;
  down|list) ;;
  -h|--help) usage ;;
  *) bad "unknown command $cmd (up, down, exec, link, loss, delay, list)" ;;
esac
if [ "$cmd" = link ]; then
  [ $# -ge 1 ] || usage; state="$1"; shift
  case "$state" in up|down) ;; *) bad "link state $state must be up or down" ;; esac
fi
percent=""
if [ "$cmd" = loss ]; then
  [ $# -ge 1 ] || usage; percent="$1"; shift
  case "$percent" in ''|*[!0-9]*) bad "loss $percent must be a whole percentage 0..=100" ;; esac
  [ "$percent" -le 100 ] || bad "loss $percent must be a whole percentage 0..=100"
fi
delay="" jitter=0
if [ "$cmd" = delay ]; then
  [ $# -ge 1 ] || usage; spec="$1"; shift
  delay="${spec%%+*}"
  [ "$delay" = "$spec" ] || jitter="${spec#*+}"
  case "$delay$jitter" in ''|*[!0-9]*) bad "delay $spec must be MS or MS+JITTER in whole milliseconds" ;; esac
  [ "$delay" -le 10000 ] || bad "delay $delay ms must be 0..=10000"
  [ "$jitter" -le "$delay" ] || bad "jitter $jitter ms must not exceed the delay $delay ms"
fi
while [ $# -gt 0 ]; do
  case "$1" in
    --name) [ $# -ge 2 ] || usage; name="$2"; shift 2 ;;
    --subnet) [ $# -ge 2 ] || usage; subnet="$2"; shift 2 ;;
    --emulated) [ "$cmd" = up ] || bad "--emulated goes with up"; emulated=1; shift ;;
    --) shift; rest=("$@"); break ;;
    *) bad "unknown option $1 (see --help)" ;;
  esac
done
case "$name" in ''|*[!a-z0-9]*) bad "--name $name must be lowercase letters and digits" ;; esac
[ ${#name} -le 8 ] || bad "--name $name is longer than 8 characters"
case "$subnet" in ''|*[!0-9]*) bad "--subnet $subnet must be 0..=255" ;; esac
[ "$subnet" -le 255 ] || bad "--subnet $subnet must be 0..=255"
if [ -n "$count" ]; then
  case "$count" in ''|*[!0-9]*|0) bad "N = $count must be 1..=200" ;; esac
  [ "$count" -le 200 ] || bad "N = $count must be 1..=200"
fi
if [ -n "$host" ]; then
  case "$host" in ''|*[!0-9]*) bad "host $host is not a host number" ;; esac
fi
[ "$(id -u)" -eq 0 ] || die "needs root (ip netns)"
command -v ip >/dev/null || die "needs iproute2 (ip)"

state_dir="/run/hopswarm-testnet/$name"
namespaces() { ip netns list | awk '{print $1}' | grep -E "^$name-[0-9]+$" | sort -t- -k2 -n || true; }
have_host() { ip netns list | awk '{print $1}' | grep -qx "$name-$host" || die "no host $name-$host (testnet.sh up first)"; }
is_emulated() { [ -e "$state_dir/emulated" ]; }

# one command to host I's wirefilter; its settings are read back, since the management console
# answers nothing a script can check
wf_cmd() {
  local sock="$state_dir/wf$host.mgmt"
  [ -S "$sock" ] || die "no wirefilter for host $name-$host ($sock)"
  unixcmd -f /etc/vde2/vdecmd -s "$sock" "$@" >/dev/null 2>&1 || true
}
wf_shows() { # LINE-PREFIX DIRECTION VALUE: does showinfo say so?
  local info
  info="$(unixcmd -f /etc/vde2/vdecmd -s "$state_dir/wf$host.mgmt" showinfo 2>/dev/null | tr -d '\000' || true)"
  grep -E "^ *$1 " <<<"$info" | sed "s/$/ /" | grep -qF "$2 $3 "
}

down() {
  for ns in $(namespaces); do
    ip netns pids "$ns" 2>/dev/null | xargs -r kill -KILL 2>/dev/null || true
    ip netns del "$ns" 2>/dev/null || true
  done
  ip link del "$name-br" 2>/dev/null || true
  if [ -d "$state_dir" ]; then
    local pids=() pid alive _
    for pidfile in "$state_dir"/*.pid; do
      [ -e "$pidfile" ] && pids+=("$(cat "$pidfile")")
    done
    [ ${#pids[@]} -eq 0 ] || kill -KILL "${pids[@]}" 2>/dev/null || true
    # gone, not just signalled (a zombie's command line is empty), for at most 5 s
    for _ in $(seq 1 50); do
      alive=0
      for pid in "${pids[@]}"; do
        [ -n "$(tr -d '\000' < "/proc/$pid/cmdline" 2>/dev/null)" ] && alive=1
      done
      [ "$alive" -eq 0 ] && break
      sleep 0.1
    done
    rm -rf "$state_dir"
  fi
}

# host I's eth0 in its namespace: address, loopback, multicast
configure() {
  local ns="$1" i="$2"
  ip -n "$ns" link set lo up
  ip -n "$ns" addr add "10.77.$subnet.$((i + 1))/24" dev eth0
  ip -n "$ns" link set eth0 up multicast on
  ip -n "$ns" route add 224.0.0.0/4 dev eth0
}

up_bridge() {
  ip link add "$name-br" type bridge mcast_snooping 0 || die "cannot create bridge $name-br"
  ip link set "$name-br" up
  for ((i = 0; i < count; i++)); do
    ns="$name-$i"
    ip netns add "$ns" || { down; die "cannot create namespace $ns"; }
    ip link add "$name-v$i" type veth peer name eth0 netns "$ns" || { down; die "cannot create veth for $ns"; }
    ip link set "$name-v$i" master "$name-br" up
    configure "$ns" "$i"
  done
  echo "testnet.sh: $count hosts $name-0..$name-$((count - 1)) on 10.77.$subnet.0/24 (bridge $name-br)" >&2
}

up_emulated() {
  for tool in vde_switch wirefilter unixcmd; do
    command -v "$tool" >/dev/null || die "--emulated needs $tool (apt-get install vde2)"
  done
  mkdir -p "$state_dir"
  touch "$state_dir/emulated"
  vde_switch -sock "$state_dir/core" -numports $((count + 2)) -daemon -pidfile "$state_dir/core.pid" \
    || { down; die "cannot start the core VDE switch"; }
  for ((i = 0; i < count; i++)); do
    ns="$name-$i" tap="$name-t$i"
    ip netns add "$ns" || { down; die "cannot create namespace $ns"; }
    vde_switch -sock "$state_dir/sw$i" -tap "$tap" -numports 4 -daemon -pidfile "$state_dir/sw$i.pid" \
      || { down; die "cannot start the VDE switch of $ns"; }
    # the switch creates its TAP device as it starts; it keeps working in another namespace
    for _ in $(seq 1 50); do ip link show "$tap" >/dev/null 2>&1 && break; sleep 0.1; done
    ip link set "$tap" netns "$ns" || { down; die "cannot move $tap into $ns"; }
    ip -n "$ns" link set "$tap" name eth0
    configure "$ns" "$i"
    # left: the host's switch, right: the core; L->R is what the host sends, R->L what it receives
    wirefilter -v "$state_dir/sw$i:$state_dir/core" -M "$state_dir/wf$i.mgmt" --daemon \
      --pidfile "$state_dir/wf$i.pid" || { down; die "cannot start the wirefilter of $ns"; }
  done
  for ((i = 0; i < count; i++)); do
    for _ in $(seq 1 50); do [ -S "$state_dir/wf$i.mgmt" ] && break; sleep 0.1; done
    [ -S "$state_dir/wf$i.mgmt" ] || { down; die "the wirefilter of $name-$i did not start"; }
  done
  echo "testnet.sh: $count hosts $name-0..$name-$((count - 1)) on 10.77.$subnet.0/24 (emulated links, VDE)" >&2
}

case "$cmd" in
  up)
    down
    if [ "$emulated" -eq 1 ]; then up_emulated; else up_bridge; fi
    ;;
  down)
    down
    ;;
  exec)
    have_host
    [ ${#rest[@]} -gt 0 ] || usage
    exec ip netns exec "$name-$host" "${rest[@]}"
    ;;
  link)
    have_host
    # the host's own end: its eth0 goes down (a partition), and its bridge port too
    ip -n "$name-$host" link set eth0 "$state"
    # (the bridge port is in the machine's own namespace: from a test host, eth0 going down is
    # enough, its veth peer then has no carrier and the bridge stops forwarding to it)
    if ! is_emulated && ip link show "$name-v$host" >/dev/null 2>&1; then ip link set "$name-v$host" "$state"; fi
    # a link going down takes its routes with it: the multicast route comes back with the link
    if [ "$state" = up ]; then ip -n "$name-$host" route replace 224.0.0.0/4 dev eth0; fi
    ;;
  loss)
    have_host
    if is_emulated; then
      wf_cmd loss "RL$percent"
      wf_shows Loss "R->L" "$percent+0U" || die "the wirefilter of $name-$host did not take loss $percent"
    else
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
    fi
    ;;
  delay)
    have_host
    is_emulated || die "delay needs an emulated network (testnet.sh up N --emulated): this kernel has no netem"
    wf_cmd delay "LR$delay+${jitter}U"
    wf_shows Delay "L->R" "$delay+${jitter}U" \
      || die "the wirefilter of $name-$host did not take delay $delay+$jitter"
    ;;
  list)
    for ns in $(namespaces); do
      line="$ns $(ip -n "$ns" -4 -o addr show dev eth0 | awk '{print $4}')"
      line+=" $(ip -n "$ns" -o link show dev eth0 | grep -q 'state DOWN' && echo down || echo up)"
      if is_emulated; then
        # what the host's wirefilter does: delay of what it sends, loss of what it receives
        host="${ns##*-}"
        info="$(unixcmd -f /etc/vde2/vdecmd -s "$state_dir/wf$host.mgmt" showinfo 2>/dev/null | tr -d '\000' || true)"
        d=$(awk '$1 == "Delay" {print $3}' <<<"$info") l=$(awk '$1 == "Loss" {print $5}' <<<"$info")
        line+=" delay ${d%U} ms, loss ${l%+0U} %"
      fi
      echo "$line"
    done
    ;;
esac
