#!/usr/bin/env bash
# `interceptor vehicle check|hover` against the simulator serving its vehicles on the wall clock
# (`interceptor sim --vehicles mavlink-px4|mavlink-ardupilot|px4-dds`), PX4 and ArduPilot over
# MAVLink 2 and PX4 over its DDS topics side by side, each on its own ports on 127.0.0.1 (or
# domain, loopback only): check hears the autopilot and would arm it,
# hover takes off to 3 m, holds 2 s, lands and disarms. (ArduPilot powers on in STABILIZE, a
# mode this end does not arm in: check says so; the take-off asks for GUIDED first.) The simulators are stopped by their pids.
# Usage: vehicle_cli_test.sh INTERCEPTOR WORK_DIR
set -euo pipefail
bin=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; wait "$p" 2> /dev/null || true; done; }
trap cleanup EXIT

export CYCLONEDDS_URI=file://$(cd "$(dirname "$0")/../.." && pwd)/config/dds/cyclonedds-loopback.xml
kinds=(mavlink-px4 mavlink-ardupilot px4-dds)
declare -A sim_args=([mavlink-px4]="--mavlink-port 31540" [mavlink-ardupilot]="--mavlink-port 31640"
                     [px4-dds]="--domain 203")
declare -A check_args=([mavlink-px4]="--vehicle mavlink:udpin://127.0.0.1:31540"
                       [mavlink-ardupilot]="--vehicle mavlink:udpin://127.0.0.1:31640"
                       [px4-dds]="--vehicle px4:dds --domain 203")
declare -A hover_args=([mavlink-px4]="--vehicle mavlink:udpin://127.0.0.1:31541"
                       [mavlink-ardupilot]="--vehicle mavlink:udpin://127.0.0.1:31641"
                       [px4-dds]="--vehicle px4:dds:px4_1 --domain 203")
for kind in "${kinds[@]}"; do
  # shellcheck disable=SC2086  # the arguments are words
  "$bin" sim --vehicles "$kind" ${sim_args[$kind]} --duration 60 --json > "$work/$kind.sim.json" 2>&1 &
  pids+=($!)
done
fail=0
for kind in "${kinds[@]}"; do
  (
    # shellcheck disable=SC2086
    "$bin" vehicle check ${check_args[$kind]} --timeout 10 > "$work/$kind.check.json"
    # shellcheck disable=SC2086
    "$bin" vehicle hover ${hover_args[$kind]} --altitude 3 --seconds 2 --timeout 25 > "$work/$kind.hover.json"
  ) &
  pids+=($!)
done
for i in 3 4 5; do wait "${pids[$i]}" || fail=1; done
for kind in "${kinds[@]}"; do
  autopilot=px4
  [ "$kind" = mavlink-ardupilot ] && autopilot=ardupilot
  for f in check hover; do echo "== $kind $f"; cat "$work/$kind.$f.json" 2> /dev/null || true; done
  jq -e --arg a "$autopilot" '.heard and .autopilot == $a and .landed and (.armed | not) and
         (if $a == "px4" then .would_arm else .mode == "manual" and (.arm_refusal | test("mode manual")) end)' \
    "$work/$kind.check.json" > /dev/null || { echo "$kind: check did not see a landed, disarmed $autopilot in its power-on mode" >&2; fail=1; }
  jq -e '.ok and .takeoff.done and .hold.done and .land.done and .highest_m > 2.7 and .highest_m < 3.5
         and (.report.armed | not) and .report.landed' "$work/$kind.hover.json" > /dev/null ||
    { echo "$kind: hover did not take off to 3 m, hold and land" >&2; fail=1; }
done
exit $fail
