#!/usr/bin/env bash
# The distributed mode on one host: the simulator, the master and one agent per UAV as separate
# processes over Cyclone DDS on loopback. Usage: scripts/distributed-demo.sh OUT_DIR [args for every process]
# (e.g. --seed 4 --domain 7; a scenario file through SCENARIO=FILE; PERCEPTION=camera to send
# the agents frames instead of detections). The run folder is OUT_DIR/run; each process's output
# OUT_DIR/*.log.
set -euo pipefail
out=${1:?usage: $0 OUT_DIR [args]}
shift
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${INTERCEPTOR_BIN:-$here/build/bin/interceptor}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$here/config/dds/cyclonedds-loopback.xml}
mkdir -p "$out"
uavs=$("$bin" config show ${SCENARIO:-} | sed -n 's/^ *- *{id: *\([A-Za-z0-9_]*\).*/\1/p')
[ -n "${SCENARIO:-}" ] && set -- --scenario "$SCENARIO" "$@"
pids=()
"$bin" master "$@" > "$out/master.log" 2>&1 & pids+=($!)
for u in $uavs; do
  "$bin" agent --uav "$u" --perception "${PERCEPTION:-oracle}" "$@" > "$out/$u.log" 2>&1 & pids+=($!)
done
"$bin" sim --serve --perception "${PERCEPTION:-oracle}" --out "$out/run" "$@" 2> "$out/sim.log"
for p in "${pids[@]}"; do wait "$p" || echo "process $p exited with $?" >&2; done
