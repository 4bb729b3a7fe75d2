#!/usr/bin/env bash
# The default mission's run.mcap (oracle perception) through the reference implementation:
# @mcap/core reads every record and checks the CRCs and the index, @foxglove/schemas validates
# every message (tests/record/mcap_check.cjs). A copy with one byte changed must fail the same
# check. `export mcap` writes, for a folder flown with --no-mcap, the very file the run wrote; a
# folder whose events.jsonl is not its checkpoint's flight is refused, and nothing written.
# usage: mcap_oracle_test.sh INTERCEPTOR SOURCE_DIR WORK_DIR
set -euo pipefail
bin=$1 src=$2 work=$3
modules=${INTERCEPTOR_NODE_MODULES:-$src/tools/oracles/node_modules}
if [ ! -d "$modules/@mcap/core" ] || [ ! -d "$modules/@foxglove/schemas" ]; then
  echo "@mcap/core and @foxglove/schemas are not installed in $modules: run scripts/install-deps.sh --test" >&2
  exit 1
fi
rm -rf "$work" && mkdir -p "$work"
export INTERCEPTOR_NODE_MODULES=$modules
"$bin" run --perception oracle --json --out "$work/live" > "$work/live.json"
node "$src/tests/record/mcap_check.cjs" "$work/live/run.mcap" /tf /scene /events /uav1/pose /uav1/state \
  /uav2/state /uav3/state > "$work/check.json"
echo "run.mcap: $(jq -c '{bytes, chunks, messages, invalid}' "$work/check.json")"

# One byte changed inside the first chunk: the chunk's CRC (or its decompression) must fail.
cp "$work/live/run.mcap" "$work/corrupt.mcap"
printf '\x5a' | dd of="$work/corrupt.mcap" bs=1 seek=400 conv=notrunc status=none
if node "$src/tests/record/mcap_check.cjs" "$work/corrupt.mcap" > "$work/corrupt.json" 2>&1; then
  echo "a corrupted file passed the check" >&2
  exit 1
fi

"$bin" run --perception oracle --json --no-mcap --out "$work/plain" > /dev/null
[ ! -e "$work/plain/run.mcap" ] || { echo "--no-mcap wrote run.mcap" >&2; exit 1; }
"$bin" export mcap "$work/plain" > /dev/null
cmp "$work/live/run.mcap" "$work/plain/run.mcap"

cp -r "$work/plain" "$work/changed" && rm "$work/changed/run.mcap"
echo '{"kind":"note","t":1.0}' >> "$work/changed/events.jsonl"
status=0
"$bin" export mcap "$work/changed" 2> "$work/changed.err" || status=$?
[ "$status" -eq 2 ] || { echo "export of a changed folder exited $status, not 2" >&2; exit 1; }
[ ! -e "$work/changed/run.mcap" ] || { echo "export of a changed folder wrote run.mcap" >&2; exit 1; }
echo "mcap oracle test: passed"
