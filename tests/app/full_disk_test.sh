#!/usr/bin/env bash
# A run on a disk that fills up: the process's file-size limit (ulimit -f, SIGXFSZ ignored)
# makes a write fail as a full disk does, at a chosen file, without privileges. Each failed
# write ends the run with exit 1 and the file named, never "MISSION COMPLETE"; the files it
# finishes are whole (summary.json, report.html absent rather than torn); the last good
# checkpoint stays, and a resume with room finishes the mission as an unlimited run does.
# Usage: full_disk_test.sh INTERCEPTOR WORK_DIR
set -euo pipefail
bin=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
fail() { echo "full_disk_test: $*" >&2; exit 1; }
args=(run --perception oracle --seed 4 --stop-at 20 --no-mcap)

# limited KIB DIR: the run with every file capped at KIB KiB; its exit status.
limited() {
  set +e
  (ulimit -f "$1"; trap '' XFSZ; exec "$bin" "${args[@]}" --out "$2") > "$2.out" 2> "$2.err"
  local rc=$?
  set -e
  return $rc
}
expect_failed_write() {  # expect_failed_write KIB DIR FILE
  local rc=0
  limited "$1" "$2" || rc=$?
  [ "$rc" -eq 1 ] || fail "capped at $1 KiB: exit $rc, expected 1: $(cat "$2.err")"
  grep -q "error: $2/$3: cannot write: File too large" "$2.err" || fail "capped at $1 KiB: $3 not named: $(cat "$2.err")"
  ! grep -q "MISSION COMPLETE" "$2.out" || fail "capped at $1 KiB: says MISSION COMPLETE"
}

# The whole run (its first 20 s), for comparison.
"$bin" "${args[@]}" --out "$work/whole" > /dev/null 2>&1 || fail "the unlimited run failed"

# 100 KiB: everything fits but report.html, which is then absent, not torn; summary.json is whole.
expect_failed_write 100 "$work/report" report.html
[ ! -e "$work/report/report.html" ] || fail "a torn report.html was left"
jq -e '.sim_time_s > 19' "$work/report/summary.json" > /dev/null || fail "summary.json is not whole"
for p in "$work"/report/plots/*.png; do
  [ "$(tail -c 8 "$p" | od -An -tx1 | tr -d ' \n')" = "49454e44ae426082" ] || fail "$p is not a whole PNG"
done

# run.mcap (its chunks are written when they fill, and at the end, before the summary): named,
# and no summary after it.
args=(run --perception oracle --seed 4 --stop-at 20)
expect_failed_write 100 "$work/mcap" run.mcap
[ ! -e "$work/mcap/summary.json" ] || fail "a summary was written after run.mcap failed"
args=(run --perception oracle --seed 4 --stop-at 20 --no-mcap)

# 40 KiB: telemetry.csv fills up mid-mission. The checkpoint is the last good one, and a resume
# with room flies the mission to the unlimited run's end.
expect_failed_write 40 "$work/tel" telemetry.csv
[ ! -e "$work/tel/summary.json" ] || fail "a summary was written after the failed write"
jq -e '.t > 0' "$work/tel/checkpoint.json" > /dev/null || fail "no whole checkpoint.json left"
[ ! -e "$work/tel/checkpoint.json.tmp" ] || fail "a checkpoint's temporary was left"
"$bin" run --resume "$work/tel" > /dev/null 2> "$work/tel.resume.err" || fail "resume failed: $(cat "$work/tel.resume.err")"
cmp "$work/tel/telemetry.csv" "$work/whole/telemetry.csv" || fail "the resumed telemetry differs from the whole run's"
cmp "$work/tel/events.jsonl" "$work/whole/events.jsonl" || fail "the resumed events differ from the whole run's"

# 2 KiB: the first flush fails, before any checkpoint; nothing claims a mission.
expect_failed_write 2 "$work/early" telemetry.csv
[ ! -e "$work/early/checkpoint.json" ] || fail "a checkpoint after a failed first write"
echo "full_disk_test: every failed write named, exit 1; the last good checkpoint resumed to the whole run"
