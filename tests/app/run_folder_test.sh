#!/usr/bin/env bash
# The run folder: a bad --out fails before anything flies, a folder another run holds is
# refused, SIGINT stops a run at its next tick with its summary (interrupted_at_s), report
# and checkpoint written, from which --resume finishes the mission, and a folder changed since
# its checkpoint is not resumed. Processes are stopped by pid.
# Usage: run_folder_test.sh INTERCEPTOR WORK_DIR
set -euo pipefail
bin=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
fail() { echo "run_folder_test: $*" >&2; exit 1; }
expect_exit() {  # expect_exit CODE PATTERN ARGS...
  local code=$1 pattern=$2; shift 2
  set +e; "$bin" "$@" > "$work/out.txt" 2> "$work/err.txt"; local rc=$?; set -e
  [ "$rc" -eq "$code" ] || fail "interceptor $*: exit $rc, expected $code: $(cat "$work/err.txt")"
  grep -q -- "$pattern" "$work/err.txt" || fail "interceptor $*: stderr lacks '$pattern': $(cat "$work/err.txt")"
}

# --out a file, or a folder that cannot be made: exit 2 at once, the path named.
touch "$work/a_file"
expect_exit 2 "a_file is a file, not a folder" run --out "$work/a_file"
expect_exit 2 "cannot create the folder" run --out /proc/interceptor-run

# A folder held by another writer (this shell takes its lock as a run does, flock(2)): refused.
mkdir -p "$work/held"
exec {held}> "$work/held/.lock"
flock -n "$held" || fail "could not take the lock"
expect_exit 2 "is being written by another run" run --out "$work/held"
exec {held}>&-

# SIGINT in mid-mission: exit 130 with the summary, the report and a checkpoint; then resume.
"$bin" run --perception oracle --seed 4 --out "$work/int" --json > "$work/int.json" 2> "$work/int.err" &
run=$!
for _ in $(seq 600); do [ -f "$work/int/checkpoint.json" ] && break; sleep 0.01; done
[ -f "$work/int/checkpoint.json" ] || fail "no checkpoint appeared"
kill -INT "$run"
set +e; wait "$run"; rc=$?; set -e
[ "$rc" -eq 130 ] || fail "interrupted run: exit $rc, expected 130: $(cat "$work/int.err")"
jq -e '.interrupted_at_s > 0 and (.mission_complete | not)' "$work/int/summary.json" > /dev/null ||
  fail "summary.json does not say interrupted: $(head -c 400 "$work/int/summary.json")"
[ -s "$work/int/report.html" ] || fail "no report.html after the interrupt"
at=$(jq .interrupted_at_s "$work/int/summary.json")
jq -e --argjson at "$at" '(.t - $at) | fabs < 0.001' "$work/int/checkpoint.json" > /dev/null || fail "the checkpoint is not at the interrupt ($at s)"
"$bin" run --resume "$work/int" --json > "$work/resumed.json"
jq -e '(has("interrupted_at_s") | not) and .mission_complete' "$work/int/summary.json" > /dev/null ||
  fail "the resumed run did not complete the mission"
echo "interrupted at $at s, resumed and completed"

# A folder changed since its checkpoint is not resumed: a run stopped dead at 30 s (as a kill
# leaves it), then its events deleted, or the checkpoint's line count edited, or a key of the
# checkpoint or of an agent's record in it removed: each refused, exit 2, the file named.
"$bin" run --perception oracle --seed 4 --out "$work/dead" --abort-at 30 > /dev/null
for damage in deleted edited keyless stateless; do
  rm -rf "$work/d_$damage" && cp -r "$work/dead" "$work/d_$damage"
  case $damage in
    deleted)
      rm "$work/d_$damage/events.jsonl"
      pattern="events.jsonl: not the file its checkpoint saw" ;;
    edited)
      jq '.events_lines -= 3' "$work/dead/checkpoint.json" > "$work/d_$damage/checkpoint.json"
      pattern="events.jsonl: not the file its checkpoint saw" ;;
    keyless)
      jq 'del(.agents)' "$work/dead/checkpoint.json" > "$work/d_$damage/checkpoint.json"
      pattern="not a checkpoint" ;;
    stateless)  # an agent's record without its state (read past its end, before)
      jq 'del(.agents[1].state)' "$work/dead/checkpoint.json" > "$work/d_$damage/checkpoint.json"
      pattern="not a checkpoint" ;;
  esac
  expect_exit 2 "$pattern" run --resume "$work/d_$damage"
done
"$bin" run --resume "$work/dead" > /dev/null  # the undamaged one resumes
echo "damaged folders refused"
