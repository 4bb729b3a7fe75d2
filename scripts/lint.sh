#!/usr/bin/env bash
# `make lint`: clang-format's check (.clang-format) over every C++ file, then clang-tidy with the
# checks of .clang-tidy over every source file of src/, in a build tree of its own (file by file,
# no unity batches, for the compile commands). Exit 1 on a file clang-format would change, or on any
# finding, except a function over the size or complexity caps that scripts/lint-known-large.txt
# lists; a listed function that is back under the caps is a finding too, so the list only shrinks.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${LINT_BUILD:-build-lint}
JOBS=${JOBS:-$(nproc)}
if ! git ls-files '*.cc' '*.h' | xargs clang-format --dry-run --Werror 2> /tmp/lint-format.$$; then
  echo "lint: not formatted (run: git ls-files '*.cc' '*.h' | xargs clang-format -i):"
  grep -E "^[^ ].*: error:" /tmp/lint-format.$$ | sed -E 's/:[0-9]+:[0-9]+: error.*//' | sort -u | head -20
  rm -f /tmp/lint-format.$$
  exit 1
fi
rm -f /tmp/lint-format.$$
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=OFF -DINTERCEPTOR_BUILD_TESTS=OFF \
  -DINTERCEPTOR_BUILD_BENCH=OFF -DINTERCEPTOR_BUILD_FUZZ=OFF > /dev/null
cmake --build "$BUILD" --target interceptor_msgs_idl_generate px4_msgs_idl_generate > /dev/null  # the IDLs' generated headers
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
git ls-files 'src/*.cc' | xargs -P "$JOBS" -n 4 clang-tidy -p "$BUILD" --quiet > "$out/tidy.txt" 2> "$out/stderr.txt" || true
grep -E "^/.*:[0-9]+:[0-9]+: (warning|error):" "$out/tidy.txt" | sed "s#^$PWD/##" | sort -u > "$out/findings.txt" || true
grep -E "readability-function-(size|cognitive-complexity)" "$out/findings.txt" |
  sed -E "s#:[0-9]+:[0-9]+: (warning|error): function '([^']*)'.*#:\2#" | sort -u > "$out/large.txt" || true
{ grep -v '^#' scripts/lint-known-large.txt || true; } | sort -u > "$out/known.txt"
status=0
if grep -vE "readability-function-(size|cognitive-complexity)" "$out/findings.txt" > "$out/other.txt"; then
  echo "lint: clang-tidy findings:"; cat "$out/other.txt"; status=1
fi
if comm -23 "$out/large.txt" "$out/known.txt" | grep . > "$out/new.txt"; then
  echo "lint: functions over 80 lines or cognitive complexity 40 (split them into named stages):"
  cat "$out/new.txt"; grep -E "readability-function" "$out/findings.txt" | grep -F -f <(sed 's/.*://' "$out/new.txt") || true
  status=1
fi
if comm -13 "$out/large.txt" "$out/known.txt" | grep . > "$out/gone.txt"; then
  echo "lint: now under the caps, remove from scripts/lint-known-large.txt:"; cat "$out/gone.txt"; status=1
fi
if grep -q "error:" "$out/stderr.txt"; then grep "error:" "$out/stderr.txt" | head -20; status=1; fi
files=$(git ls-files 'src/*.cc' | wc -l)
echo "lint: $files files; $(wc -l < "$out/findings.txt") findings; $(wc -l < "$out/known.txt") functions still over the caps"
exit $status
