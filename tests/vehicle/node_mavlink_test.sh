#!/usr/bin/env bash
# Our MAVLink 2 frames through node-mavlink and node-mavlink's frames through our parser, signed
# and unsigned (tests/vehicle/node_mavlink_check.cjs, tests/vehicle/mavlink_vectors.cc).
# usage: node_mavlink_test.sh VECTORS_BIN SOURCE_DIR WORK_DIR
set -euo pipefail
bin=$1 src=$2 work=$3
modules=${INTERCEPTOR_NODE_MODULES:-$src/tools/oracles/node_modules}
if [ ! -d "$modules/node-mavlink" ]; then
  echo "node-mavlink is not installed in $modules: run scripts/install-deps.sh --test" >&2
  exit 1
fi
mkdir -p "$work"
key=$(printf 'interceptor test link' | sha256sum | cut -c1-64)
"$bin" write "$work/ours.jsonl" "$key"
INTERCEPTOR_NODE_MODULES=$modules node "$src/tests/vehicle/node_mavlink_check.cjs" "$work/ours.jsonl" "$work/theirs.jsonl" "$key"
"$bin" read "$work/theirs.jsonl" "$key"
