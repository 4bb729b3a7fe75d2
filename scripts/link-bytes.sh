#!/usr/bin/env bash
# Bytes on the wire for one vehicle's link, each protocol measured the same way: the simulator
# serves the default scenario's uav1 alone on the wall clock (`interceptor sim --vehicles KIND`),
# `interceptor vehicle hover` flies it (take off to 3 m, hold, land), and the loopback interface of a network
# namespace of the script's own, which carries nothing else, counts the packets and bytes of a
# window in mid-hold. Bytes are UDP payloads (the interface's count less 42 bytes a packet of
# Ethernet, IP and UDP headers): MAVLink frames, or RTPS messages with their discovery traffic.
# Both directions together (loopback counts each packet once). The vehicle is held at 50 Hz of
# set-points, the agents' rate.
# Usage (root, for the namespace): scripts/link-bytes.sh BUILD_DIR [KIND ...]
#   KIND: mavlink-px4 mavlink-ardupilot px4-dds (default: all three)
# Prints one JSON line a kind: {"kind", "window_s", "packets_per_s", "payload_bytes_per_s"}.
set -euo pipefail
if [ "${LINK_BYTES_IN_NS:-}" != 1 ]; then
  [ "$(id -u)" -eq 0 ] || { echo "link-bytes: needs root for its network namespace (unshare -n)" >&2; exit 2; }
  exec env LINK_BYTES_IN_NS=1 unshare -n "$0" "$@"
fi
build=$1
shift
kinds=("$@")
[ ${#kinds[@]} -gt 0 ] || kinds=(mavlink-px4 mavlink-ardupilot px4-dds)
bin=$build/bin/interceptor
root=$(cd "$(dirname "$0")/.." && pwd)
ip link set lo up
scenario=$(mktemp --suffix .yaml)
dds_config=$(mktemp --suffix .xml)
trap 'rm -f "$scenario" "$dds_config"' EXIT
sed '/id: uav[23],/d' "$root/config/challenge1.yaml" > "$scenario"
# The loopback configuration with four participant slots (the simulator and the companion need two)
# where the tests' has 60: unicast discovery probes every slot, and 60 of them would outweigh
# the link (about 50 kB/s of SPDP at the tests' 2 s lease).
sed 's#<MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>#<MaxAutoParticipantIndex>3</MaxAutoParticipantIndex>#' \
  "$root/config/dds/cyclonedds-loopback.xml" > "$dds_config"
export CYCLONEDDS_URI=file://$dds_config
readonly settle_s=12 window_s=20
lo_counts() { awk '$1 == "lo:" { print $2, $3 }' /proc/net/dev; }  # rx bytes, rx packets

for kind in "${kinds[@]}"; do
  case "$kind" in
    mavlink-px4 | mavlink-ardupilot) sim_args=(--mavlink-port 31540) vehicle=(--vehicle mavlink:udpin://127.0.0.1:31540) ;;
    px4-dds) sim_args=(--domain 7) vehicle=(--vehicle px4:dds --domain 7) ;;
    *) echo "link-bytes: unknown kind $kind" >&2; exit 2 ;;
  esac
  "$bin" sim --scenario "$scenario" --vehicles "$kind" "${sim_args[@]}" --duration 90 > /dev/null 2>&1 &
  sim=$!
  "$bin" vehicle hover "${vehicle[@]}" --altitude 3 --seconds $((settle_s + window_s + 5)) --timeout 30 > /dev/null &
  hover=$!
  sleep "$settle_s"
  read -r b0 p0 < <(lo_counts)
  sleep "$window_s"
  read -r b1 p1 < <(lo_counts)
  wait "$hover" || { echo "link-bytes: $kind: hover failed" >&2; kill "$sim"; exit 1; }
  kill "$sim"
  wait "$sim" 2> /dev/null || true
  packets=$((p1 - p0))
  echo "{\"kind\": \"$kind\", \"window_s\": $window_s, \"packets_per_s\": $((packets / window_s)),"\
       "\"payload_bytes_per_s\": $(((b1 - b0 - 42 * packets) / window_s))}"
done
