#!/usr/bin/env bash
# Start a whole hopswarm run from one scenario file: the world, the mothership and one
# lander_node process per lander (or several landers per process, see --per-process), all on
# one ROS 2 domain; wait for the run to finish.
#
# usage: launch_scripts/swarm.sh SCENARIO.toml [--landers N] [--steps K] [--seed S]
#                                [--record FILE.mcap] [--domain ID] [--run-dir DIR]
#                                [--per-process K] [--batch N] [--batch-interval S] [--no-build]
#                                [--role all|world|mothership|landers] [--ids A-B]
#                                [--keystore DIR] [--start-paused]
#
#   --record FILE   MCAP recording (default: RUN_DIR/run.mcap)
#   --no-record     do not record (for benchmarks)
#   --domain ID     ROS domain id (default: $ROS_DOMAIN_ID, else 0)
#   --run-dir DIR   where the resolved scenario, logs, summary and recording go
#                   (default: runs/NAME-YYYYmmdd-HHMMSS)
#   --per-process K host K landers in each lander_node process (one DDS participant, one
#                   ROS 2 node per lander). Default 1 up to 64 landers; beyond that the
#                   landers are split over 4 processes: one host allows about 120 DDS
#                   participants per domain, and on 2 cores 100 one-lander processes step
#                   at a third of the shared rate. The run's results do not depend on it.
#   --role R        start only one part of the swarm on this host (default all): the world
#                   (it records and waits for every lander wherever it runs), the
#                   mothership, or landers (--ids A-B, default all); every part finds the
#                   others by DDS discovery on --domain. Give every part the same scenario
#                   and overrides. The multi-host recipe is in docs/multihost.md.
#   --keystore DIR  secure mode: every node joins with its identity enrolled in the DDS
#                   Security keystore DIR (`hopswarm keys init DIR --landers N`); traffic is
#                   authenticated, access-controlled and encrypted. The default hosting is then
#                   at most 10 lander processes (one lander each up to 10 landers, else
#                   ceil(N/10) per process, the ranges `keys init` enrols); a shared process
#                   needs its range enrolled (`hopswarm keys enrol DIR --landers A-B`).
#   --batch N       start lander processes N at a time (default 10) ...
#   --batch-interval S  ... S seconds apart (default 0.3): staggering avoids a discovery storm
#   --start-paused  the world waits at step 0 once every node has joined, until a
#                   simulation_interfaces call plays or steps it (/world/set_simulation_state,
#                   /world/step_simulation; docs/topics.md)
#   --no-build      do not run `cargo build --release` first
#   --lander-args ID:ARGS  extra arguments for the process of lander ID (test hooks)
#
# Exit codes: 0 run complete; the world's code if it failed (1 runtime, 2 bad input);
# 1 if the mothership failed; 130 when stopped by Ctrl-C/SIGTERM (children stopped, recording
# finished). A lander process that dies is reported here and the world carries on without it.
set -uo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() { sed -n '2,40p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }

[ $# -ge 1 ] || usage
scenario="$1"; shift
case "$scenario" in -h|--help) usage ;; esac
declare -A lander_extra=()
overrides=() world_extra=() record="" domain="" run_dir="" batch=10 interval=0.3 build=1 per_process="" role=all ids="" keystore=""

while [ $# -gt 0 ]; do
  case "$1" in
    --landers|--steps|--seed) [ $# -ge 2 ] || usage; overrides+=("$1" "$2"); shift 2 ;;
    --record) [ $# -ge 2 ] || usage; record="$2"; shift 2 ;;
    --domain) [ $# -ge 2 ] || usage; domain="$2"; shift 2 ;;
    --run-dir) [ $# -ge 2 ] || usage; run_dir="$2"; shift 2 ;;
    --batch) [ $# -ge 2 ] || usage; batch="$2"; shift 2 ;;
    --per-process) [ $# -ge 2 ] || usage; per_process="$2"; shift 2 ;;
    --role) [ $# -ge 2 ] || usage; role="$2"; shift 2 ;;
    --ids) [ $# -ge 2 ] || usage; ids="$2"; shift 2 ;;
    --keystore) [ $# -ge 2 ] || usage; keystore="$2"; shift 2 ;;
    --batch-interval) [ $# -ge 2 ] || usage; interval="$2"; shift 2 ;;
    --lander-args) [ $# -ge 2 ] || usage; lander_extra["${2%%:*}"]="${2#*:}"; shift 2 ;;
    --no-build) build=0; shift ;;
    --start-paused) world_extra+=(--start-paused); shift ;;
    --no-record) record="-"; shift ;;
    -h|--help) usage ;;
    *) echo "swarm.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ -f "$scenario" ] || { echo "swarm.sh: $scenario: no such scenario file" >&2; exit 2; }
domain="${domain:-${ROS_DOMAIN_ID:-0}}"
case "$domain" in ''|*[!0-9]*) echo "swarm.sh: --domain $domain is not a domain id (allowed: 0..=232)" >&2; exit 2 ;; esac
[ "$domain" -le 232 ] || { echo "swarm.sh: --domain $domain is out of range (allowed: 0..=232)" >&2; exit 2; }
case "$batch" in ''|*[!0-9]*|0) echo "swarm.sh: --batch $batch must be a positive integer" >&2; exit 2 ;; esac
case "$per_process" in *[!0-9]*|0) echo "swarm.sh: --per-process $per_process must be a positive integer" >&2; exit 2 ;; esac
case "$role" in all|world|mothership|landers) ;; *) echo "swarm.sh: --role $role must be all, world, mothership or landers" >&2; exit 2 ;; esac
if [ -n "$ids" ] && [ "$role" != landers ]; then echo "swarm.sh: --ids needs --role landers" >&2; exit 2; fi

if [ $build -eq 1 ]; then
  # shellcheck source=cargo_features.sh
  . "$root/launch_scripts/cargo_features.sh"
  quiet=(--quiet)
  [ -t 2 ] && quiet=()   # cargo's own progress on a terminal
  if [ ! -x "${CARGO_TARGET_DIR:-$root/target}/release/world_node" ]; then
    echo "swarm.sh: building the release binaries (the first build takes about 8 min on 2 cores)" >&2
  fi
  (cd "$root" && cargo build --release "${quiet[@]}" --bins "${cargo_features[@]}") \
    || { echo "swarm.sh: build failed" >&2; exit 1; }
fi
bin="${CARGO_TARGET_DIR:-$root/target}/release"
for b in world_node lander_node mothership_node hopswarm; do
  [ -x "$bin/$b" ] || { echo "swarm.sh: $bin/$b is missing (run without --no-build to build it)" >&2; exit 1; }
done

name="$(basename "$scenario" .toml)"
run_dir="${run_dir:-$root/runs/$name-$(date +%Y%m%d-%H%M%S)}"
mkdir -p "$run_dir/logs" || exit 1
resolved="$run_dir/scenario.toml"
"$bin/hopswarm" scenario resolve "$scenario" "${overrides[@]}" --out "$resolved" || exit 2
landers="$(sed -n 's/^landers = \([0-9]*\)$/\1/p' "$resolved" | head -1)"
# the lander processes this host starts, one "ENCLAVE FIRST LAST" line each: the hosting rule is
# the Rust code's (`hopswarm scenario hosting`, hopswarm_views::names::hosting)
hosting=("$bin/hopswarm" scenario hosting "$resolved" --role "$role")
[ -n "$ids" ] && hosting+=(--ids "$ids")
[ -n "$per_process" ] && hosting+=(--per-process "$per_process")
[ -n "$keystore" ] && hosting+=(--secure)
hosted="$("${hosting[@]}")" || exit 2
procs=()
[ -n "$hosted" ] && mapfile -t procs <<<"$hosted"
lander_procs=${#procs[@]}
sec=()
if [ -n "$keystore" ]; then
  [ -d "$keystore/enclaves" ] || { echo "swarm.sh: --keystore $keystore: not a keystore (no enclaves/; create one with hopswarm keys init $keystore --landers $landers)" >&2; exit 2; }
  keystore="$(cd "$keystore" && pwd)"
  sec=(--keystore "$keystore")
  # every enclave this host needs, checked before anything starts
  need=()
  { [ "$role" = all ] || [ "$role" = world ]; } && need+=("world:--world")
  { [ "$role" = all ] || [ "$role" = mothership ]; } && need+=("mothership:--mothership")
  for proc in "${procs[@]}"; do
    read -r enclave a b <<<"$proc"
    if [ "$a" -eq "$b" ]; then need+=("$enclave:--lander $a"); else need+=("$enclave:--landers $a-$b"); fi
  done
  for n in "${need[@]}"; do
    for f in identity_ca.cert.pem cert.pem key.pem permissions_ca.cert.pem governance.p7s permissions.p7s; do
      [ -f "$keystore/enclaves/hopswarm/${n%%:*}/$f" ] || {
        echo "swarm.sh: --keystore $keystore: ${n%%:*} is not enrolled ($f is missing; run hopswarm keys enrol $keystore ${n#*:})" >&2; exit 2; }
    done
  done
fi
record="${record:-$run_dir/run.mcap}"
record_args=()
if [ "$record" != "-" ]; then
  mkdir -p "$(dirname "$record")"
  record_args=(--record "$record")
fi

pids=()
world_pid="" ms_pid=""
declare -A lander_of_pid=()
stopping=0
# wait_gone TENTHS: wait up to TENTHS/10 s for every process in pids to exit
wait_gone() {
  for _ in $(seq 1 "$1"); do
    alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && return 0
    sleep 0.1
  done
  return 1
}
stop_all() {
  stopping=1
  echo "swarm.sh: stopping ${#pids[@]} processes" >&2
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  # the world finishes its recording on SIGTERM; give everyone a moment, then force
  wait_gone 100
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  wait 2>/dev/null
  echo "swarm.sh: stopped; logs and recording in $run_dir" >&2
  exit 130
}
trap stop_all INT TERM

case "$role" in
  all) echo "swarm.sh: run $name with $landers landers in $lander_procs lander processes on domain $domain${keystore:+, secure (keystore $keystore)}; logs in $run_dir" >&2 ;;
  world) echo "swarm.sh: run $name: the world for $landers landers on domain $domain (the other parts run elsewhere); logs in $run_dir" >&2 ;;
  mothership) echo "swarm.sh: run $name: the mothership on domain $domain; logs in $run_dir" >&2 ;;
  landers)
    read -r _ first_here _ <<<"${procs[0]}"; read -r _ _ last_here <<<"${procs[$((lander_procs - 1))]}"
    echo "swarm.sh: run $name: landers $first_here-$last_here of $landers in $lander_procs lander processes on domain $domain; logs in $run_dir" >&2 ;;
esac
if [ "$role" = all ] || [ "$role" = world ]; then
  "$bin/world_node" --scenario "$resolved" --domain "$domain" "${record_args[@]}" "${sec[@]}" \
    --summary "$run_dir/summary.json" --events "$run_dir/events.jsonl" --log "$run_dir/logs/world.log" \
    "${world_extra[@]}" &
  world_pid=$!; pids+=("$world_pid")
fi
if [ "$role" = all ] || [ "$role" = mothership ]; then
  "$bin/mothership_node" --scenario "$resolved" --domain "$domain" "${sec[@]}" >"$run_dir/logs/mothership.log" 2>&1 &
  ms_pid=$!; pids+=("$ms_pid")
fi
for ((p = 0; p < lander_procs; p++)); do
  [ $stopping -eq 1 ] && break
  read -r enclave first last <<<"${procs[$p]}"
  extra=""
  for ((i = first; i <= last; i++)); do extra="$extra ${lander_extra[$i]:-}"; done
  log="$run_dir/logs/$enclave.log"
  if [ "$first" -eq "$last" ]; then
    # shellcheck disable=SC2086
    "$bin/lander_node" --scenario "$resolved" --id "$first" --domain "$domain" "${sec[@]}" $extra >"$log" 2>&1 &
    lander_of_pid[$!]="lander $first"
  else
    # shellcheck disable=SC2086
    "$bin/lander_node" --scenario "$resolved" --ids "$first-$last" --domain "$domain" "${sec[@]}" $extra >"$log" 2>&1 &
    lander_of_pid[$!]="landers $first-$last"
  fi
  pids+=("$!")
  if (( (p + 1) % batch == 0 && p + 1 < lander_procs )); then sleep "$interval"; fi
done

world_code="" ms_code="" landers_failed=0
# without the world here: wait for every part started on this host
[ -n "$world_pid" ] || world_code=none
while [ -z "$world_code" ] || { [ "$world_code" = none ] && [ ${#pids[@]} -gt 0 ]; }; do
  wait -n -p done_pid "${pids[@]}" 2>/dev/null
  code=$?
  [ -n "${done_pid:-}" ] || { sleep 0.1; continue; }
  if [ "$done_pid" = "$world_pid" ]; then
    world_code=$code
  elif [ "$done_pid" = "$ms_pid" ]; then
    ms_code=$code
    [ "$code" -ne 0 ] && echo "swarm.sh: mothership exited with code $code (see $run_dir/logs/mothership.log)" >&2
  elif [ -n "${lander_of_pid[$done_pid]:-}" ]; then
    if [ "$code" -ne 0 ]; then
      landers_failed=$((landers_failed + 1))
      echo "swarm.sh: ${lander_of_pid[$done_pid]} (pid $done_pid) exited with code $code; the world carries on without it" >&2
    fi
  fi
  pids=($(for p in "${pids[@]}"; do [ "$p" != "$done_pid" ] && echo "$p"; done))
  unset done_pid
done

# The world has sent every node its shutdown tick; give them a few seconds to exit.
wait_gone 50
for p in "${pids[@]}"; do
  if kill -0 "$p" 2>/dev/null; then
    kill -TERM "$p" 2>/dev/null
  fi
done
for p in "${pids[@]}"; do
  wait "$p" 2>/dev/null
  code=$?
  if [ "$p" = "$ms_pid" ]; then ms_code=$code; fi
  # a lander that died during the run but that `wait -n` did not return (two exiting at once):
  # report it now (143 is the TERM just sent, 127 a process bash no longer knows)
  if [ -n "${lander_of_pid[$p]:-}" ] && [ "$code" -ne 0 ] && [ "$code" -ne 143 ] && [ "$code" -ne 127 ]; then
    landers_failed=$((landers_failed + 1))
    echo "swarm.sh: ${lander_of_pid[$p]} (pid $p) exited with code $code; the world carried on without it" >&2
  fi
done

if [ "$world_code" = none ]; then
  # a host without the world: the mothership's code, or whether its landers ended cleanly
  if [ -n "$ms_pid" ] && [ "${ms_code:-1}" -ne 0 ]; then
    echo "swarm.sh: mothership_node failed with code ${ms_code:-?}" >&2
    exit 1
  fi
  if [ $landers_failed -gt 0 ]; then
    echo "swarm.sh: $landers_failed of $lander_procs lander processes failed (see $run_dir/logs)" >&2
    exit 1
  fi
  echo "swarm.sh: $role part complete; logs in $run_dir" >&2
  exit 0
fi
if [ "$world_code" -ne 0 ]; then
  echo "swarm.sh: world_node failed with code $world_code (see $run_dir/logs/world.log)" >&2
  exit "$world_code"
fi
if [ -n "$ms_code" ] && [ "$ms_code" -ne 0 ]; then
  echo "swarm.sh: mothership_node failed with code $ms_code" >&2
  exit 1
fi
if [ ${#record_args[@]} -gt 0 ]; then
  if page="$("$bin/hopswarm" report "$run_dir" --recording "$record" 2>&1)"; then
    echo "swarm.sh: report $page" >&2
  else
    echo "swarm.sh: no report: $page" >&2
  fi
fi
echo "swarm.sh: run complete; recording ${record_args[1]:-(none)}, summary $run_dir/summary.json" >&2
exit 0
