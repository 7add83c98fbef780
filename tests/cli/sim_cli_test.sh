#!/usr/bin/env bash
# suspension-sim as a user runs it: a run writes a JSON report with the
# stable field names and a CSV trace; `conflict` writes the passive curve;
# bad input exits 2 naming file, line and field, and writes no report.
#   sim_cli_test.sh SIM_BINARY DEPLOY_DIR
set -euo pipefail
sim=$1
deploy=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$sim" --config "$deploy/config/sedan.pb.txt" --scenario "$deploy/scenarios/fault_body_accel_offset.pb.txt" \
  --report "$out/run.json" --trace "$out/trace.csv" --trace-every 10 --quiet
for key in '"scenario": "fault_body_accel_offset"' '"seed": 1,' '"id": "RR"' '"comfort"' '"safety"' \
           '"travel_rms_m"' '"travel_max_m"' '"lift_off_s"' '"roll_rms_rad"' '"pitch_rms_rad"' \
           '"actuator_energy_j"' '"type": "BODY_ACCEL_OFFSET"' '"injected_at_s": 40'; do
  grep -qF "$key" "$out/run.json" || fail "report lacks $key"
done
rows=$(($(wc -l < "$out/trace.csv") - 1))
[ "$rows" -eq 5000 ] || fail "trace has $rows rows, expected 5000 (50 s every 10th sample)"
head -1 "$out/trace.csv" | grep -q "FL_meas_body_accel_mps2" || fail "trace header lacks sensor columns"

"$sim" conflict --config "$deploy/config/sedan.pb.txt" --scenario "$deploy/scenarios/iso_c_20mps.pb.txt" \
  --duration 5 --points 4 --report "$out/conflict.json" --quiet
[ "$(grep -c '"damping_nspm"' "$out/conflict.json")" -eq 4 ] || fail "conflict report lacks 4 passive points"
# The configured controller (ADAPTIVE_LQ) is placed on the curve.
for key in '"controlled": {' '"controller": "ADAPTIVE_LQ"' '"comfort_improvement_at_equal_safety"' \
           '"controller_settings"' '"sum_time_constant_s": 0.01' '"lq_gain"' '"limit_violations": 0'; do
  grep -qF "$key" "$out/conflict.json" || fail "conflict report lacks $key"
done
# --controller picks another law; --passive-curve reuses the curve measured above.
"$sim" conflict --config "$deploy/config/sedan.pb.txt" --scenario "$deploy/scenarios/iso_c_20mps.pb.txt" \
  --duration 5 --controller SKYHOOK --passive-curve "$out/conflict.json" --report "$out/sky.json" --quiet
grep -qF '"controller": "SKYHOOK"' "$out/sky.json" || fail "--controller SKYHOOK not used"
[ "$(grep -c '"damping_nspm"' "$out/sky.json")" -eq 4 ] || fail "--passive-curve did not carry the 4 points"
# An unknown controller is a bad override, exit 2, naming it.
set +e
"$sim" conflict --config "$deploy/config/sedan.pb.txt" --scenario "$deploy/scenarios/iso_c_20mps.pb.txt" \
  --controller FUZZY --report "$out/fuzzy.json" 2> "$out/err.txt"
code=$?
set -e
[ $code -eq 2 ] || fail "unknown controller exit $code"
grep -q "controller.kind" "$out/err.txt" || fail "controller error: $(cat "$out/err.txt")"
[ ! -e "$out/fuzzy.json" ] || fail "a report was written for an unknown controller"

# --set changes the vehicle; a bad value is rejected with its source.
if "$sim" --config "$deploy/config/sedan.pb.txt" --scenario "$deploy/scenarios/iso_c_20mps.pb.txt" \
     --set 'corner[FL].unsprung_mass_kg=-1' --report "$out/bad.json" 2> "$out/err.txt"; then
  fail "a negative mass was accepted"
else
  [ $? -eq 2 ] || fail "bad override did not exit 2"
fi
grep -q -- "--set: corner\[0\].unsprung_mass_kg: value -1 out of range" "$out/err.txt" || fail "override error: $(cat "$out/err.txt")"
[ ! -e "$out/bad.json" ] || fail "a report was written for bad input"

# A malformed scenario names file:line:col and field.
printf 'name: "x"\nduration_s: 10\nspeed_mps: fast\n' > "$out/bad.pb.txt"
set +e
"$sim" --config "$deploy/config/sedan.pb.txt" --scenario "$out/bad.pb.txt" 2> "$out/err.txt"
code=$?
set -e
[ $code -eq 2 ] || fail "malformed scenario exit $code"
grep -q "bad.pb.txt:3:12: speed_mps:" "$out/err.txt" || fail "scenario error: $(cat "$out/err.txt")"

# Unknown corner in a fault.
printf 'name: "x"\nduration_s: 10\nfault { corner: "ZZ" type: BODY_ACCEL_GAIN start_s: 1 magnitude: 1.2 }\n' > "$out/bad2.pb.txt"
set +e
"$sim" --config "$deploy/config/sedan.pb.txt" --scenario "$out/bad2.pb.txt" 2> "$out/err.txt"
code=$?
set -e
[ $code -eq 2 ] || fail "unknown corner exit $code"
grep -q "fault\[0\].corner: unknown corner 'ZZ'" "$out/err.txt" || fail "corner error: $(cat "$out/err.txt")"
# Log level from the command line; errors are one log line each, at error level.
"$sim" --config "$deploy/config/sedan.pb.txt" --scenario "$deploy/scenarios/iso_b_10mps.pb.txt" --duration 2 \
  --report "$out/quiet.json" --quiet --log-level warn 2> "$out/log.txt"
[ ! -s "$out/log.txt" ] || fail "--log-level warn still logged: $(cat "$out/log.txt")"
"$sim" --config "$deploy/config/sedan.pb.txt" --scenario "$deploy/scenarios/iso_b_10mps.pb.txt" --duration 2 \
  --report "$out/info.json" --quiet 2> "$out/log.txt"
grep -q "info  \[sim\] run iso_b_10mps on sedan (4 corners)" "$out/log.txt" || fail "no info line: $(cat "$out/log.txt")"
if "$sim" --config "$deploy/config/sedan.pb.txt" --scenario x --log-level loud 2> "$out/err.txt"; then
  fail "an unknown log level was accepted"
fi
grep -q "unknown log level 'loud'" "$out/err.txt" || fail "log level error: $(cat "$out/err.txt")"
# Issue 22's file table: numbers outside their physical range are refused
# with a located error (exit 2, no report); a plant that turns non-finite
# stops naming the corner, the value and the time (exit 1, no report);
# outputs and inputs are regular files.
expect_refused() {  # expected-exit expected-text command...
  local want=$1 text=$2
  shift 2
  rm -f "$out/refused.json"
  set +e
  "$@" 2> "$out/err.txt"
  local code=$?
  set -e
  [ $code -eq "$want" ] || fail "exit $code (want $want) for: $* : $(cat "$out/err.txt")"
  grep -qF -- "$text" "$out/err.txt" || fail "no '$text' for: $* : $(cat "$out/err.txt")"
  [ ! -e "$out/refused.json" ] || fail "a report was written for: $*"
}
base=(--config "$deploy/config/sedan.pb.txt" --scenario "$deploy/scenarios/iso_b_10mps.pb.txt" --duration 2 --quiet
      --report "$out/refused.json")
# A run that ends inside the warm-up (iso_b: 1 s) would score nothing.
expect_refused 2 "--duration 0.5: warmup_s: the run would end inside the scenario's 1 s warm-up" "$sim" \
  --config "$deploy/config/sedan.pb.txt" --scenario "$deploy/scenarios/iso_b_10mps.pb.txt" --duration 0.5 \
  --report "$out/refused.json"
printf 'name: "x"\nduration_s: 10\nwarmup_s: 10\n' > "$out/warm.pb.txt"
expect_refused 2 "warm.pb.txt:3:" "$sim" --config "$deploy/config/sedan.pb.txt" --scenario "$out/warm.pb.txt" \
  --report "$out/refused.json"
for m in 1e308 -1e308; do
  printf 'name: "x"\nduration_s: 10\nfault { corner: "FL" type: DAMPING_CHANGE start_s: 1 magnitude: %s }\n' "$m" \
    > "$out/huge.pb.txt"
  expect_refused 2 "huge.pb.txt:3:" "$sim" --config "$deploy/config/sedan.pb.txt" --scenario "$out/huge.pb.txt" \
    --report "$out/refused.json"
done
printf 'name: "x"\nduration_s: 10\nfault { corner: "RR" type: BODY_MASS_CHANGE start_s: 1 magnitude: -900 ramp_s: 2 }\n' \
  > "$out/ramp.pb.txt"
expect_refused 2 "fault[0].magnitude: value -900 kg takes more than half of corner RR's share" \
  "$sim" --config "$deploy/config/sedan.pb.txt" --scenario "$out/ramp.pb.txt" --report "$out/refused.json"
expect_refused 2 "controller.lq_weight_body_accel: value 1e+300 out of range" "$sim" "${base[@]}" \
  --set controller.lq_weight_body_accel=1e300
expect_refused 2 "controller.lq_weight_force: value 1e-300 out of range" "$sim" "${base[@]}" \
  --set controller.lq_weight_force=1e-300
expect_refused 2 "duration_s: value 86401 out of range" "$sim" "${base[@]}" --duration 86401
# A wheel of 10 g on a 5 MN/m tyre rings at 3.5 kHz, above what 1 kHz can
# integrate: the run stops at the first non-finite value, naming it.
stiff=()
for c in 0 1 2 3; do stiff+=(--set "corner[$c].unsprung_mass_kg=0.01" --set "corner[$c].tyre.stiffness_npm=5e6"); done
expect_refused 1 "corner FL: body_velocity_mps became" "$sim" "${base[@]}" "${stiff[@]}"
# Outputs only to regular files: /dev/full stays a device.
expect_refused 2 "cannot write '/dev/full': it is a character device" "$sim" "${base[@]}" --report /dev/full
[ -c /dev/full ] || fail "/dev/full was replaced"
expect_refused 2 "is a directory" "$sim" "${base[@]}" --trace "$out"
# Inputs only from regular files of bounded size: /dev/zero and a FIFO fail at once.
expect_refused 2 "'/dev/zero' is a character device" timeout 10 "$sim" --config /dev/zero \
  --scenario "$deploy/scenarios/iso_b_10mps.pb.txt" --report "$out/refused.json"
mkfifo "$out/fifo"
expect_refused 2 "is a FIFO" timeout 10 "$sim" --config "$deploy/config/sedan.pb.txt" --scenario "$out/fifo" \
  --report "$out/refused.json"
# --duration cuts the run: what starts after the end is left out and said
# so (the demo's 30 s scenario has its fault at 15 s); a duration that is
# no number is a usage error naming the flag.
"$sim" --config "$deploy/config/sedan.pb.txt" --scenario "$deploy/scenarios/demo.pb.txt" --duration 5 --quiet \
  --report "$out/short.json" 2> "$out/log.txt" || fail "--duration 5 on the demo: $(cat "$out/log.txt")"
grep -qF -- "--duration 5: left out SENSOR_STUCK at FR from 15 s (after the end)" "$out/log.txt" \
  || fail "the left-out fault is not said: $(cat "$out/log.txt")"
grep -qF '"duration_s": 5' "$out/short.json" || fail "the cut run is not 5 s"
expect_refused 2 "--duration: needs seconds > 0, got 'abc'" "$sim" "${base[@]}" --duration abc
echo "sim CLI: ok"
