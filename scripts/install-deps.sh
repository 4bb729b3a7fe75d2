#!/usr/bin/env bash
# Installs the Debian 12 packages interceptor builds and runs with (`make run`), and with
# `--test` also what only the test suite, the benchmarks, the fuzzer and the linter use
# (`make test`, `make lint`, `make bench`).
# Idempotent: packages already installed are skipped; apt-get runs only when something is missing.
set -euo pipefail

WITH_TEST=0
for arg in "$@"; do
  case "$arg" in
    --test) WITH_TEST=1 ;;
    *) echo "install-deps: unknown option $arg (usage: install-deps.sh [--test])" >&2; exit 2 ;;
  esac
done

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-video-dev
  libopencv-ml-dev libopencv-dnn-dev libopencv-calib3d-dev libopencv-videoio-dev
  libmujoco-dev libegl-dev libgl-dev libosmesa6-dev libegl-mesa0 libgl1-mesa-dri
  libqhull-dev
  cyclonedds-dev cyclonedds-tools libddsc0debian openssl
  libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev rapidjson-dev
  libplplot-dev plplot-driver-cairo
  libssl-dev
  libzstd-dev zlib1g-dev
  libkainjow-mustache-dev
)
TEST_PACKAGES=(
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev clang-tidy clang-format
  slurmctld slurmd slurm-client munge jq
  rosidl-tools python3-rosidl python3-catkin-pkg python3-empy
  libfastrtps-dev fastddsgen
  chromium
  gstreamer1.0-plugins-good
)
# Node.js and npm for the report's browser code and the test oracles: Debian's packages where no
# node is on the PATH already (a machine with another Node.js build keeps it; Debian's npm would
# conflict with its bundled one).
if ! { command -v node && command -v npm; } >/dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
fi
if [ "$WITH_TEST" -eq 1 ]; then PACKAGES+=("${TEST_PACKAGES[@]}"); fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

install_apt() {
  if [ ${#missing[@]} -eq 0 ]; then
    echo "install-deps: all ${#PACKAGES[@]} packages present"
    return
  fi
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# npm packages, versions pinned by each folder's package-lock.json, into FOLDER/node_modules:
# tools/report (three.js, which report.html inlines; the build embeds it) and, for the tests,
# tools/oracles (the reference implementations the suite checks against, and the browser driver).
# npm ci runs again only when the lock file changed (a stamp beside the modules keeps its hash).
install_npm() {
  local dir stamp
  dir="$(cd "$(dirname "$0")/.." && pwd)/tools/$1"
  stamp="$dir/node_modules/.interceptor-lock.sha256"
  if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$(sha256sum < "$dir/package-lock.json")" ]; then
    echo "install-deps: npm packages in tools/$1 present"
    return
  fi
  echo "install-deps: npm ci in $dir"
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
  sha256sum < "$dir/package-lock.json" > "$stamp"
}

install_apt
install_npm report
if [ "$WITH_TEST" -eq 1 ]; then install_npm oracles; fi
