#!/usr/bin/env bash
# Every program's command line (issue 27): --version and --help (with the
# exit codes) exit 0; an unknown option or a bad value exits 2 with one line
# naming the program and the option; --opt=value is --opt value. Runs in a
# private namespace (the monitor looks for a vehicle on DDS and finds none).
#   programs_cli_test.sh BUILD_DIR DEPLOY_DIR
set -euo pipefail
build=$1 deploy=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
corner=$build/services/corner/suspension-corner
supervisor=$build/services/supervisor/suspension-supervisor
monitor=$build/tools/monitor/suspension-monitor
sim=$build/tools/sim/suspension-sim
record=$build/tools/record/suspension-record
replay=$build/tools/replay/suspension-replay
config=$deploy/config/sedan.pb.txt

# expect CODE NEEDLE PROGRAM ARGS...: exits CODE, its output holds NEEDLE.
expect() {
  local code=$1 needle=$2
  shift 2
  set +e
  "$@" > "$out/output.txt" 2>&1
  local got=$?
  set -e
  [ "$got" -eq "$code" ] || { cat "$out/output.txt"; fail "$* exited $got, expected $code"; }
  grep -qF -- "$needle" "$out/output.txt" || { cat "$out/output.txt"; fail "$*: no '$needle' in its output"; }
}

version=$(sed -n 's/^project(mechatronic_suspension VERSION \([0-9.]*\).*/\1/p' "$deploy/../CMakeLists.txt")
# The commit the sources are at, as --version names it (built at every
# build, cmake/WriteRevision.cmake; "-dirty" follows when tracked files
# differ). Outside a git checkout it is "unknown".
revision=$(git -C "$deploy/.." rev-parse --short HEAD 2>/dev/null || echo unknown)
for p in "$corner" "$supervisor" "$monitor" "$sim" "$record" "$replay"; do
  name=$(basename "$p")
  expect 0 "$name $version (git $revision" "$p" --version
  expect 0 "Exit codes:" "$p" --help
  expect 0 "  2  bad command line, configuration or scenario" "$p" --help
  expect 0 "--log-level" "$p" --help
  expect 2 "$name: " "$p" --no-such-option
  expect 2 "(run with --help for the options)" "$p" --no-such-option
  expect 2 "--log-level" "$p" --config "$config" --log-level=loud
done

# The services: required options, values checked, --opt=value.
expect 2 "--corner is required" "$corner" --config "$config"
expect 2 "suspension-corner: " "$corner" --corner=FL --config="$config" --snapshot-period=-1
expect 2 "--domain" "$corner" --corner=FL --config="$config" --domain=999
expect 2 "--clock" "$supervisor" --config="$config" --clock=sometimes
expect 2 "--rt-priority" "$supervisor" --config="$config" --rt-priority=100
# --config=FILE is read as the file: a missing one is the loader's error.
expect 2 "$out/missing.pb.txt" "$supervisor" --config="$out/missing.pb.txt"
expect 2 "no corner 'ZZ'" "$corner" --corner=ZZ --config="$config"
# The monitor: nothing on the bus, --once exits 3 within --timeout.
expect 3 "no suspension found" "$monitor" --once --timeout=0.5
# --clear takes a code or none, and --target only with --clear.
expect 3 "no service named RL found" "$monitor" --clear --target=RL --timeout=0.5
expect 3 "no service found" "$monitor" --clear=307 --timeout=0.5
expect 2 "--clear" "$monitor" --clear=abc
expect 2 "--target" "$monitor" --target=RL
expect 2 "--timeout" "$monitor" --once --timeout=0
# The simulator: the same options, --opt=value, its own checks.
"$sim" run --config="$config" --scenario="$deploy/scenarios/iso_b_10mps.pb.txt" --duration=1.5 \
  --report="$out/run.json" --quiet --log-level=warn
grep -qF '"duration_s": 1.5' "$out/run.json" || fail "--duration=1.5 not taken: $(head -c 300 "$out/run.json")"
expect 2 "--scenario is required" "$sim" --config="$config"
expect 2 "--duration" "$sim" --config="$config" --scenario="$deploy/scenarios/iso_b_10mps.pb.txt" --duration=-1
expect 2 "--lockstep-timeout-ms" "$sim" --config="$config" --scenario="$deploy/scenarios/iso_b_10mps.pb.txt" \
  --lockstep-timeout-ms=0
expect 2 "command" "$sim" simulate --config="$config" --scenario="$deploy/scenarios/iso_b_10mps.pb.txt"
expect 2 "--dds runs one scenario" "$sim" conflict --dds --config="$config" \
  --scenario="$deploy/scenarios/iso_b_10mps.pb.txt"
# The recorder and the replay (issue 26).
expect 2 "--out is required" "$record" --config="$config"
expect 2 "--split-size" "$record" --out="$out/x.mcap" --split-size=0
expect 2 "unknown topic 'nope'" "$record" --out="$out/x.mcap" --topics=nope
expect 2 "--rerun-corner needs --config" "$replay" "$out/run.json" --rerun-corner=FL
expect 2 "does not start with the MCAP magic" "$replay" "$out/run.json" --rerun-corner=FL --config="$config"
expect 2 "--report" "$replay" "$out/run.json" --report="$out/r.json"
expect 0 "  5  the re-run's commands differ" "$replay" --help
echo "PASS: --version, --help with exit codes, usage errors and --opt=value on all six programs"
