#!/usr/bin/env bash
# ctest cli_errors: every command-line error exits 2 with deckland's own "error: ..." line
# (never CLI11's exit codes), and a physically impossible scenario never runs.
# Usage: cli_errors.sh DECKLAND_BINARY SOURCE_DIR
set -u
bin="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail=0
expect() {  # expect CODE PATTERN -- ARGS...
  local code="$1" pattern="$2"
  shift 3
  "$bin" "$@" >"$work/out" 2>"$work/err"
  local rc=$?
  if [ "$rc" -ne "$code" ] || ! grep -q -- "$pattern" "$work/err" "$work/out"; then
    echo "FAIL: deckland $* -> exit $rc (expected $code, '$pattern')"
    sed 's/^/  | /' "$work/err"
    fail=1
  else
    echo "ok: deckland $* -> $rc"
  fi
}
expect 2 "^error: .*" -- merge "$work/missing-dir" --out "$work/m"
expect 2 "^error: .*" -- simulate --no-such-option
expect 2 "^error: .*" -- bench mpc --passes 0
expect 2 "^error: .*" -- frobnicate
expect 2 "breaking limit H/L = 1/7" -- simulate "$src/scenarios/paper/drift-moderate.yaml" \
  --set sea.amplitude_m=4 --set sea.period_s=0.5 --out "$work/run"
[ -e "$work/run/run.json" ] && { echo "FAIL: the impossible sea was run"; fail=1; }
expect 2 "highest crest" -- simulate "$src/scenarios/paper/drift-moderate.yaml" \
  --set uav.start.altitude_m=1 --out "$work/run2"
expect 2 "cannot open" -- simulate "$work/none.yaml"
expect 0 "deckland" -- --version
exit $fail
