#!/usr/bin/env bash
# wmr-sim's shell: --help works, bad input exits 2 with a message naming the problem, a good
# scenario writes both files. Usage: cli_test.sh WMR_SIM SOURCE_DIR
set -u
sim=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$sim" --help | grep -q "SCENARIO" || fail "--help does not describe SCENARIO"

expect_error() {  # expect_error PATTERN ARGS...
  local pattern=$1; shift
  "$sim" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  [ "$rc" -eq 2 ] || fail "exit code $rc (want 2) for: $*"
  grep -q -- "$pattern" "$tmp/err" || fail "message '$(cat "$tmp/err")' lacks '$pattern' for: $*"
}
expect_error "cannot open the file" /nonexistent.yaml --out "$tmp/a"
printf 'name: [unclosed\n' >"$tmp/bad.yaml"
expect_error "not valid YAML" "$tmp/bad.yaml" --out "$tmp/a"
expect_error "unknown key(s): controler" "$src/scenarios/paper-controllable-sat.yaml" --out "$tmp/a" --set controler.law=x
expect_error "gains.k1: = '.nan': must be a finite number" "$src/scenarios/paper-controllable-sat.yaml" --out "$tmp/a" --set controller.gains.k1=.nan
[ ! -e "$tmp/a" ] || fail "a failed run created its output folder"

"$sim" "$src/scenarios/paper-controllable-sat.yaml" --out "$tmp/ok" --set duration_s=2 -q || fail "good run failed"
[ -s "$tmp/ok/samples.csv" ] && [ -s "$tmp/ok/summary.json" ] || fail "outputs missing"
[ "$(wc -l <"$tmp/ok/samples.csv")" -eq 202 ] || fail "2 s at 10 ms should give 201 rows + header"

# A second run into the same folder replaces both files (a shorter run leaves no old rows).
ln "$tmp/ok/samples.csv" "$tmp/old-samples.csv"
"$sim" "$src/scenarios/paper-controllable-sat.yaml" --out "$tmp/ok" --set duration_s=1 -q || fail "rerun failed"
[ "$(wc -l <"$tmp/ok/samples.csv")" -eq 102 ] || fail "a rerun of 1 s should leave 101 rows + header"
[ "$(wc -l <"$tmp/old-samples.csv")" -eq 202 ] || fail "the rerun wrote into the old file, not a new one"

# An output that cannot be written exits 1 naming the file and the reason.
mkdir -p "$tmp/blocked/samples.csv/x"
"$sim" "$src/scenarios/paper-controllable-sat.yaml" --out "$tmp/blocked" --set duration_s=1 -q \
  >"$tmp/out" 2>"$tmp/err"
rc=$?
[ "$rc" -eq 1 ] || fail "exit code $rc (want 1) when samples.csv cannot be replaced"
grep -q "blocked/samples.csv: Directory not empty" "$tmp/err" || fail "message '$(cat "$tmp/err")' does not name the file and reason"
echo "wmr-sim CLI: all checks passed"
