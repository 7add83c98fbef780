#!/usr/bin/env bash
# The README's main command, end to end on a short scenario (8 s), with the
# programs of this build tree: the distributed real-time run, the passive
# and uncoordinated comparisons, the summary table and the plots; checked for
# content. Then Ctrl-C, and a crashed corner: everything stops, nothing is
# left running.
#   demo_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
scenario=$src/deploy/scenarios/demo_short.pb.txt
fail() { echo "FAIL: $*"; exit 1; }

# --- the whole demo --------------------------------------------------------
# Started from another folder with relative paths, as a user would, into a
# folder an earlier run left a (spoiled) snapshot in: everything lands in
# the caller's folder, and the run starts fresh.
caller=$work/caller
mkdir -p "$caller/run"
echo "an earlier run's snapshot" > "$caller/run/FR.snapshot"
rel_scenario=$(cd "$caller" && /usr/bin/python3 -c 'import os, sys; print(os.path.relpath(sys.argv[1]))' "$scenario")
rel_build=$(cd "$caller" && /usr/bin/python3 -c 'import os, sys; print(os.path.relpath(sys.argv[1]))' "$build")
(cd "$caller" && "$src/tools/demo" --bin "$rel_build" --scenario "$rel_scenario" --out run) > "$work/demo.out" 2>&1 || {
  cat "$work/demo.out"; fail "tools/demo exited $?"; }
cat "$work/demo.out"
out=$caller/run
[ -f "$out/report.json" ] || fail "the relative --out run was not written in the caller's folder"
[ ! -e "$src/run" ] || fail "the relative --out run was written into the source tree"
grep -q "demo: removed the previous run's" "$work/demo.out" || fail "the earlier run's files were not removed"
if grep -q "snapshot.*ignored\|estimator restored" "$out/corner_FR.log"; then
  cat "$out/corner_FR.log"; fail "FR met the earlier run's snapshot"
fi
grep -q "lower is better" "$work/demo.out" || fail "the summary does not say that lower is better"
# Every process of the run left the bus cleanly (here: this test's private
# /dev/shm, the run's namespace). One that crashed or was killed leaves its
# segment and its references on its peers' ports; tools/demo names a
# service that did not exit 0 and a monitor that failed.
segments=$(find /dev/shm -name 'fastrtps*' | wc -l)
[ "$segments" -eq 0 ] || { ls -la /dev/shm; ls "$out"; fail "the demo's DDS run left $segments shared-memory segments"; }
for table_line in "| comfort (RMS zB''/g) |" "| safety (RMS Fz,dyn/Fz,stat) |" "| roll peak |" "| pitch RMS |" \
                  "| FL |" "| FR |" "| RL |" "| RR |" "| FR SENSOR_STUCK | 5.0 s |" "loop (realtime over DDS)" \
                  "following the whole run" "FR SENSOR_STUCK (code "; do
  grep -qF -- "$table_line" "$work/demo.out" || fail "summary has no '$table_line'"
done
/usr/bin/python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
r = json.load(open(os.path.join(out, "report.json")))
assert r["loop"]["transport"] == "dds" and r["loop"]["clock"] == "realtime", r["loop"]
assert int(r["samples"]) == 8000, r["samples"]
# The loop was closed over DDS: commands came back for most samples (in time
# for most here: the 99.9 % real-time target is not met on this VM, docs/architecture.md).
assert int(r["loop"]["commands"]) > 0.5 * 4 * 8000, "commands came back: %s" % r["loop"]["commands"]
assert r["loop"]["latency_p50_us"] > 0
f = r["faults"][0]
assert f["corner"] == "FR" and f["type"] == "SENSOR_STUCK", f
assert "detected_at_s" in f and f["detected_at_s"] - f["injected_at_s"] < 0.5, "the stuck sensor was found: %s" % f
assert f.get("isolated_as") == "SENSOR_STUCK", f
for c in r["corners"]:
    assert "body_mass_kg" in c["estimate"], "%s has a body mass estimate" % c["id"]
    assert abs(c["estimate"]["body_mass_kg"] / c["truth"]["body_mass_kg"] - 1) < 0.25, c
p = json.load(open(os.path.join(out, "passive.json")))
assert p["controller"] == "PASSIVE" and p["vehicle"]["comfort"] > 0
conflict = json.load(open(os.path.join(out, "conflict.json")))
assert len(conflict["passive_curve"]) >= 8
for name in ("conflict", "ride", "estimates", "diagnosis"):
    png = os.path.join(out, name + ".png")
    data = open(png, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "%s is a PNG" % png
    assert len(data) > 20000, "%s has something drawn (%d bytes)" % (png, len(data))
monitor = open(os.path.join(out, "monitor.txt")).read()
assert "corner" in monitor and "FL" in monitor, "the monitor joined: %s" % monitor
# The monitor that followed the run heard the stuck FR sensor from FR, at
# or after its onset, and the vehicle's health change from the supervisor.
events = [json.loads(line) for line in open(os.path.join(out, "monitor.jsonl"))]
stuck = [e["t_s"] for e in events if e["event"] == "corner_fault" and e["corner"] == "FR"
         and any(a["type"] == "SENSOR_STUCK" and a["corner"] == "FR" for a in e["faults"])]
assert stuck and 5.0 <= min(stuck) < 5.5, "the following monitor heard FR SENSOR_STUCK after 5 s: %s" % stuck[:3]
assert any(e["event"] == "vehicle_fault_state" and e["health"] != "OK" and e["t_s"] >= 5.0 for e in events), \
    "the following monitor heard the vehicle's health change"
print("PASS: demo report, summary, plots and monitor")
PY
# The run's bus, as every MCAP reader reads it (tests/recording/check_mcap.mjs):
# finished, every message decoded, the corners' streams there.
node "$src/tests/recording/check_mcap.mjs" "$out/bus.mcap" > "$work/bus.check.json" || {
  cat "$work/bus.check.json"; fail "the demo's recording $out/bus.mcap has problems"; }
/usr/bin/python3 - "$work/bus.check.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["complete"], j
c = j["channels"]
# 8 s at 1 kHz, four corners; the recorder joins while the services discover.
assert c["suspension/sensor_sample"]["count"] > 0.8 * 4 * 8000, c["suspension/sensor_sample"]["count"]
assert c["suspension/damper_command"]["count"] > 0.5 * 4 * 8000, c["suspension/damper_command"]["count"]
assert c["suspension/corner_fault"]["count"] >= 4 and c["suspension/vehicle_fault_state"]["count"] >= 1, c
print("PASS: demo recording, %d messages" % j["messages"])
PY

# --- Ctrl-C and a crashed service: everything stops --------------------------
left_running() { pgrep -f -- "$1" || true; }
for case in interrupt crash; do
  out=$work/$case
  # Job control: the demo in its own process group, with SIGINT not ignored
  # (a non-interactive shell starts background jobs ignoring it).
  set -m
  # Its own namespace and /dev/shm, as when started from a terminal (not the
  # test's: then what it leaves in /dev/shm would show here).
  env -u SUSPENSION_IN_NETNS "$src/tools/demo" --bin "$build" --scenario "$scenario" --out "$out" \
    > "$work/$case.out" 2>&1 &
  demo=$!
  set +m
  # Until the FR corner runs (its command line names its snapshot).
  for _ in $(seq 100); do pgrep -f -- "$out/FR.snapshot" >/dev/null && break; sleep 0.1; done
  sleep 2
  if [ "$case" = interrupt ]; then
    kill -INT -- "-$demo"       # what Ctrl-C does: the whole process group
  else
    pkill -KILL -f -- "--corner FR .*$out/FR.snapshot" || fail "no FR corner to kill"
  fi
  rc=0
  for _ in $(seq 150); do kill -0 "$demo" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$demo" 2>/dev/null && { kill -KILL -- "-$demo"; fail "$case: the demo did not stop within 15 s"; }
  wait "$demo" || rc=$?
  [ "$rc" -ne 0 ] || fail "$case: the demo exited 0"
  sleep 0.5
  [ -z "$(left_running "$out")" ] || { ps -ef | grep -F -- "$out" | grep -v grep; fail "$case: processes left running"; }
  segments=$(find /dev/shm -name 'fastrtps*' | wc -l)
  [ "$segments" -eq 0 ] || { ls -la /dev/shm; fail "$case: $segments shared-memory segments left"; }
  [ "$case" = interrupt ] || grep -q "a service stopped" "$work/$case.out" || fail "crash: no message about the stopped service"
  [ "$case" = crash ] || [ "$rc" -eq 130 ] || fail "interrupt: exit $rc, not 130"
  echo "PASS: $case: the demo stopped (exit $rc), no process and no shared-memory segment left"
done
