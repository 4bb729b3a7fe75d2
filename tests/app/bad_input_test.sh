#!/usr/bin/env bash
# Every command, walked with a table of bad inputs: each exits 2 (bad input; exit 1 is for our
# own faults) with exactly one line on stderr that says what is wrong and where (the pattern),
# before anything flies, joins a DDS domain or opens a port. Each is bounded by `timeout`.
# Usage: bad_input_test.sh INTERCEPTOR WORK_DIR
set -uo pipefail
bin=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
touch "$work/a_file"
printf 'duraton_s: 10\nuavs:\n  - {id: a, role: grabber, start_m: [0, 0]}\n' > "$work/typo.yaml"
printf 'name: "challenge\nuavs:\n  - {id: a, role: grabber, start_m: [0, 0]}\n' > "$work/open_quote.yaml"
printf 'not a key\n' > "$work/bad.key"
mkdir -p "$work/empty_dataset" "$work/empty_campaign"
mkfifo "$work/scenario.fifo"
{ grep -v '^#' "$(dirname "$0")/../../config/challenge1.yaml"; printf -- '---\nname: another\n'; } > "$work/two_documents.yaml"

# PATTERN | ARGUMENTS (split on spaces; W stands for the work folder)
table=$(cat <<'TABLE'
A subcommand is required|
interceptor: no command 'fly'; the commands are config design sim run campaign perception master agent vehicle|fly
--log-level: bogus not in|--log-level bogus config show
config check: file is required|config check
W/missing.yaml:1:1: \(file\): cannot open the file|config check W/missing.yaml
W:1:1: \(file\): a directory, not a scenario file|config check W
typo.yaml:1:1: duraton_s: unknown key 'duraton_s'; did you mean 'duration_s'\?|config check W/typo.yaml
/dev/zero:1:1: \(file\): not a regular file|config check /dev/zero
scenario.fifo:1:1: \(file\): not a regular file|config check W/scenario.fifo
two_documents.yaml:[0-9]+:1: \(top level\): a second YAML document|config check W/two_documents.yaml
interceptor config: no command 'frobnicate'; the commands are check show|config frobnicate
open_quote.yaml:1:7: name: a quote left open|config show W/open_quote.yaml
config show: --seed: Value -3 not in range|config show --seed -3
--engagement: sideways not in|design gripper --engagement sideways
design gripper: --range: Value 0 not in range|design gripper --range 0
target-speed|design gripper --interceptor-speed 2 --engagement head-on
sim: --duration: Value -1 not in range|sim --duration -1
typo.yaml:1:1: duraton_s: unknown key|sim --scenario W/typo.yaml --duration 1
mavlink-ardupilot|sim --serve --vehicles mavlink-betaflight --wait 1 --out W/serve
sim: --script must be watch or hover|sim --script loop --duration 1
sim: --gl: vulkan not in \{auto,egl,osmesa\}|sim --gl vulkan --duration 1
mavlink-ardupilot|sim --vehicles mavlink-betaflight --duration 1
vehicle check: --timeout: a time-out is above 0 and at most 3600 s, not 0|vehicle check --vehicle mavlink:udpin://127.0.0.1:31753 --timeout 0
sim: --wait: a wait is above 0 and at most 3600 s, not 0|sim --serve --wait 0
sim: --mavlink-port: Value 80 not in range|sim --mavlink-port 80
sim: --dataset-every: a frame interval is above 0 and at most 3600 s, not 0|sim --dataset W/ds --dataset-every 0 --duration 1
--duration: a duration is above 0 and at most 86400 s, not nan|run --duration nan
run: --duration: a duration is above 0 and at most 86400 s, not -5|run --duration -5
run: --duration: not a number of seconds: abc|run --duration abc
run: --duration: a duration is above 0 and at most 86400 s, not 1e9|run --duration 1e9
run: a duration of 50 s leaves no time to work|run --duration 50 --out W/r
campaign: a duration of 90 s leaves no time to work|campaign --duration 90 --runs 1 --out W/c
run: --seed: Value -1 not in range|run --seed -1
run: --seed: Value 9007199254740993 not in range|run --seed 9007199254740993
run: --perception must be camera or oracle|run --perception lidar --out W/r
run: --guidance must be pursuit or standoff|run --guidance ram --out W/r
native, mavlink-px4, mavlink-ardupilot or px4-dds|run --vehicles mavlink-betaflight --out W/r
a_file is a file, not a folder|run --out W/a_file
W/nowhere/checkpoint.json: no checkpoint in this run folder|run --resume W/nowhere
W/nowhere/checkpoint.json: no checkpoint in this run folder|export mcap W/nowhere
W/missing.yaml:1:1: \(file\): cannot open the file|run --scenario W/missing.yaml --out W/r
campaign: --runs: Value 0 not in range|campaign --runs 0
campaign: The following arguments were not expected: 1 --bogus|campaign --bogus 1
campaign: --jobs: Value 0 not in range|campaign --jobs 0
campaign: --seed: Value -5 not in range|campaign --seed -5 --runs 1 --out W/c
campaign: --duration: a duration is above 0 and at most 86400 s, not nan|campaign --duration nan --runs 1 --out W/c
campaign: --shard must be K/N with 1 <= K <= N|campaign --shard 3/2 --runs 1 --out W/c
campaign: --guidance must be pursuit or standoff|campaign --guidance ram --runs 1 --out W/c
campaign: --perception must be camera or oracle|campaign --perception lidar --runs 1 --out W/c
--resume: Directory does not exist: W/nowhere|campaign --resume W/nowhere
empty_campaign/.campaign-options.json: cannot open \(not a campaign folder\)|campaign --resume W/empty_campaign
campaign merge: dirs is required|campaign merge
empty_campaign/runs.jsonl: cannot open \(is W/empty_campaign a campaign folder\?\)|campaign merge W/empty_campaign
no dataset index|perception train-color --dataset W/empty_dataset --out W/m.yml
perception train-color: --target must be ball or balloon|perception train-color --dataset W/empty_dataset --target kite --out W/m.yml
no dataset index|perception eval --dataset W/nowhere
perception eval: --uav-detector: magic not in \{classical,dnn\}|perception eval --dataset W/empty_dataset --uav-detector magic
--duration: a duration is above 0 and at most 86400 s, not 0|master --duration 0
master: --wait: a wait is above 0 and at most 3600 s, not -1|master --land-all --wait -1
agent: --uav is required|agent
agent: --domain: Value 235 not in range 0 to 232|agent --uav uav1 --domain 235
vehicle check: --domain: Value 300 not in range 0 to 232|vehicle check --vehicle px4:dds --domain 300
agent: --duration: a duration is above 0 and at most 86400 s, not 0|agent --uav uav1 --duration 0
mavlink:udpin://HOST:PORT|agent --uav uav1 --vehicle udp://127.0.0.1:14540
--vehicle-key signs MAVLink 2; px4:dds:px4_1 carries none|agent --uav uav1 --vehicle px4:dds:px4_1 --vehicle-key W/bad.key --domain 97
run: --vehicles px4-dds flies over a DDS domain|run --vehicles px4-dds --out W/r
agent: --uav uav9 is not in the scenario|agent --uav uav9
agent: --perception must be camera or oracle|agent --uav uav1 --perception lidar
vehicle endpoint tcp://127.0.0.1:1: unknown scheme|agent --uav uav1 --vehicle tcp://127.0.0.1:1
W/missing.key|agent --uav uav1 --vehicle mavlink:udpin://127.0.0.1:31750 --vehicle-key W/missing.key
nofleet/uav1/security.xml: no DDS Security identity for node uav1|agent --uav uav1 --secure W/nofleet --domain 97
nofleet/master/security.xml: no DDS Security identity for node master|master --secure W/nofleet --domain 97
--images W/nothing: no such folder|camera calibrate --images W/nothing --out W/c.yaml
sim: --camera-uav uav9: no such vehicle in the scenario|sim --camera-uav uav9 --record W/rec --duration 1
--manipulator /dev/ttyACM0: give serial:DEVICE:BAUD|agent --uav uav1 --manipulator /dev/ttyACM0 --domain 97
--manipulator: W/no_tty: No such file or directory|agent --uav uav1 --manipulator serial:W/no_tty:115200 --domain 97
--manipulator: W/a_file is not a serial line|agent --uav uav1 --manipulator serial:W/a_file:115200 --domain 97
--camera: tail is no camera \(hand, gimbal or down\)|agent --uav uav1 --perception camera --camera tail=/dev/video0 --domain 97
agent: --camera gives frames to perceive: add --perception camera|agent --uav uav1 --camera hand=/dev/video0 --domain 97
--calibration: down has no --camera source|agent --uav uav1 --perception camera --camera hand=/dev/video0 --calibration down=W/c.yaml --domain 97
sim --serve: --cameras must be dds or gstreamer, not v4l2|sim --serve --cameras v4l2
sim --serve: --cameras gstreamer streams camera mode's frames: add --perception camera|sim --serve --cameras gstreamer --domain 97 --out W/srv
sim --serve: --manipulators must be sim or pty, not usb|sim --serve --manipulators usb
--board 9by6: give the inner corners as COLUMNSx|camera calibrate --images W --board 9by6 --out W/c.yaml
camera calibrate: too_few_views: the board \(9x6 inner corners\) was found in 0 images|camera calibrate --images W/empty_dataset --out W/c.yaml
vehicle check: --vehicle is required|vehicle check
must be an autopilot's endpoint|vehicle check --vehicle sim
vehicle endpoint mavlink:udp://127.0.0.1:99999: bad port '99999'|vehicle hover --vehicle mavlink:udp://127.0.0.1:99999
W/bad.key|vehicle check --vehicle mavlink:udpin://127.0.0.1:31751 --vehicle-key W/bad.key
vehicle hover: --altitude: Value 0 not in range|vehicle hover --vehicle mavlink:udpin://127.0.0.1:31752 --altitude 0
TABLE
)

failures=0 n=0
while IFS='|' read -r pattern args; do
  n=$((n + 1))
  pattern=${pattern//W/$work}
  read -r -a argv <<< "${args//W/$work}"
  timeout 20 "$bin" "${argv[@]}" > "$work/out.txt" 2> "$work/err.txt" < /dev/null
  rc=$?
  lines=$(wc -l < "$work/err.txt")
  if [ "$rc" -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -Eq -- "$pattern" "$work/err.txt"; then
    echo "FAIL interceptor $args: exit $rc (expected 2), $lines stderr lines (expected 1), pattern '$pattern':" >&2
    sed 's/^/    /' "$work/err.txt" | head -5 >&2
    failures=$((failures + 1))
  fi
done <<< "$table"
echo "bad_input_test: $((n - failures)) of $n bad inputs refused with exit 2 and one line"
[ "$failures" -eq 0 ]
