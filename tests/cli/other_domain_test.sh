#!/usr/bin/env bash
# Another vehicle domain plugs in through the installed package:
#  1. `cmake --install --strip` the build into a fresh prefix (the programs
#     without their debug information);
#  2. build deploy/examples/other-domain against it with find_package(SuspensionTopics);
#  3. run the installed supervisor and corners with a vehicle in real time
#     (a stuck sensor mid-run), then the example as a late joiner: it must
#     see the fault the vehicle's report says was detected, and its
#     VehicleMotion must reach the corners and the supervisor.
# Runs inside tools/netns-run (ctest does that).
#   other_domain_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" --strip > "$work/install.log"
for f in bin/suspension-corner bin/suspension-supervisor lib/cmake/SuspensionTopics/SuspensionTopicsConfig.cmake \
         include/suspension_dds/topic_catalog.h share/suspension/dds/ecus.xml lib/systemd/system/suspension-corner@.service; do
  [ -e "$prefix/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done
for p in suspension-corner suspension-supervisor suspension-sim suspension-monitor; do
  if readelf -S "$prefix/bin/$p" | grep -q '\.debug_info'; then echo "FAIL: $p installed with its debug information"; exit 1; fi
done
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
cmake -S "$src/deploy/examples/other-domain" -B "$work/example" "${generator[@]}" -DCMAKE_PREFIX_PATH="$prefix" \
  > "$work/example-configure.log" 2>&1 || { cat "$work/example-configure.log"; exit 1; }
cmake --build "$work/example" > "$work/example-build.log" 2>&1 || { cat "$work/example-build.log"; exit 1; }
example=$work/example/suspension-domain-example

config=$prefix/share/suspension/config/sedan.pb.txt
profile=$prefix/share/suspension/dds/local.xml
pids=()
stop() { [ ${#pids[@]} -eq 0 ] || { kill -TERM "${pids[@]}" 2>/dev/null || true; wait "${pids[@]}" 2>/dev/null || true; }; }
trap stop EXIT
"$prefix/bin/suspension-supervisor" --config "$config" --dds-profile "$profile" > "$work/supervisor.log" 2>&1 &
pids+=($!)
for c in FL FR RL RR; do
  "$prefix/bin/suspension-corner" --corner "$c" --config "$config" --dds-profile "$profile" > "$work/corner_$c.log" 2>&1 &
  pids+=($!)
done
"$prefix/bin/suspension-sim" --config "$config" --dds-profile "$profile" --dds --clock realtime \
  --scenario "$prefix/share/suspension/scenarios/distributed_check.pb.txt" --report "$work/report.json" --quiet \
  > "$work/sim.log" 2>&1 || { cat "$work/sim.log"; exit 1; }
"$example" --profile "$profile" --seconds 3 --publish-motion > "$work/example.out" 2>&1 || {
  echo "FAIL: the example exited $?"; cat "$work/example.out"; exit 1; }
cat "$work/example.out"

/usr/bin/python3 - "$work/report.json" "$work/example.out" <<'PY'
import json, sys
report = json.load(open(sys.argv[1]))
out = open(sys.argv[2]).read()
fault = report["faults"][0]
assert "detected_as" in fault, "the vehicle's report has the injected fault undetected: %s" % fault
want = " %s %s: " % (fault["corner"], fault["detected_as"])
assert want in out, "the example did not see fault '%s' the report says was detected" % want.strip()
health = [l for l in out.splitlines() if l.startswith("vehicle health ")]
assert health and not health[-1].startswith("vehicle health OK"), "vehicle health should not be OK: %s" % health[-1:]
assert "VehicleMotion reaches 5 suspension readers" in out, "VehicleMotion did not reach the four corners and the supervisor"
print("PASS: installed package builds another domain's code; it saw%s(%s) and reached 5 readers" % (want.rstrip(": "), health[-1]))
PY
