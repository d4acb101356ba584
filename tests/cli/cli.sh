#!/usr/bin/env bash
# Command-line tests of microlift: cli.sh BINARY CASE. Each case says what a failure means.
set -u
bin="$1"
case_name="$2"
. "$(dirname "$0")/../lib.sh"

case "$case_name" in
help_and_version)
  # --help and --version work and list the commands: a user's first contact
  run "$bin" --help; expect_rc 0
  echo "$out" | grep -q "sim" || fail "help lists no sim command"
  run "$bin" --version; expect_rc 0
  echo "$out" | grep -qE "^microlift [0-9]+\.[0-9]+" || fail "bad version line: $out"
  run "$bin" sim --help; expect_rc 0
  echo "$out" | grep -q -- "--controls" || fail "sim --help lacks --controls"
  run "$bin" frobnicate; expect_rc 2; expect_err "unknown command"
  ;;
scenarios_and_show)
  # every built-in scenario is listed and loads (none "broken"); show prints the file
  run "$bin" scenarios; expect_rc 0
  for s in gust-practice calm-glide paper-case1 paper-case2 paper-case3 lateral-gradient \
           sharp-gust thermal; do
    echo "$out" | grep -q "^$s " || fail "scenario $s not listed"
  done
  echo "$out" | grep -q "broken" && fail "a built-in scenario is broken: $out"
  run "$bin" show paper-case2; expect_rc 0
  echo "$out" | grep -q "^\[goal\]" || fail "show does not print the scenario file"
  ;;
sim_csv_columns)
  # the trajectory CSV has the columns of the product's file format and one row per 0.05 s
  run "$bin" sim calm-glide --duration 2 --csv "$work/t.csv"; expect_rc 0
  # a comment line names the scenario and the apparent-mass model, then the header row
  head -1 "$work/t.csv" | grep -q "^# microlift trajectory: scenario calm-glide, apparent_mass_model = translational" \
    || fail "CSV comment line lacks the scenario or the apparent-mass model"
  sed -n 2p "$work/t.csv" | tr ',' '\n' > "$work/cols"
  for c in t_s x_m y_m h_m V_mps alpha_deg beta_deg phi_deg theta_deg psi_deg p_dps q_dps \
           r_dps de_deg da_deg dr_deg updraft_mps dUdx_1ps dUdy_1ps CL CD CLm Fm_N nz ht_m \
           sink_mps out_of_table P_aero_W P_microlift_W P_apparent_W P_moment_W E_flow_J \
           te_vario_mps netto_mps ml_vario_mps; do
    grep -qx "$c" "$work/cols" || fail "CSV lacks column $c"
  done
  rows=$(($(wc -l < "$work/t.csv") - 2))
  [ "$rows" -eq 41 ] || fail "expected 41 rows (0..2 s every 0.05 s), got $rows"
  ls "$work" | grep -q "tmp" && fail "temporary file left behind"
  true
  ;;
sim_bit_identical)
  # the same scenario twice gives byte-identical CSV (determinism of the fixed step)
  run "$bin" sim gust-practice --duration 30 --csv "$work/a.csv"; expect_rc 0
  run "$bin" sim gust-practice --duration 30 --csv "$work/b.csv"; expect_rc 0
  cmp -s "$work/a.csv" "$work/b.csv" || fail "two runs differ"
  ;;
sim_set_override)
  # --set changes the flight (M33 = 0 removes microlift), and is checked like the file
  run "$bin" sim paper-case2 --set aircraft.M33_kg=0 --csv "$work/m0.csv"; expect_rc 0
  awk -F, 'NR > 2 && $23 != 0 { bad = 1 } END { exit bad }' "$work/m0.csv" \
    || fail "F_m not zero with M33 = 0"
  run "$bin" sim paper-case2 --csv "$work/m1.csv"; expect_rc 0
  awk -F, 'NR > 2 && $23 > 1 { seen = 1 } END { exit !seen }' "$work/m1.csv" \
    || fail "no microlift with M33/m = 1 in the gust"
  run "$bin" sim paper-case2 --set aircraft.M33_kg=abc; expect_rc 2
  expect_err "--set aircraft.M33_kg=abc.*expected a number"
  run "$bin" sim paper-case2 --set nosuch; expect_rc 2; expect_err "SECTION.KEY=VALUE"
  ;;
bad_scenario_file)
  # a malformed scenario names file:line:key, exits 2, and writes no CSV
  printf '[scenario]\nname = x\n[initial]\nh_m = 1000\nV_mps = ten\n' > "$work/bad.ini"
  run "$bin" sim "$work/bad.ini" --csv "$work/out.csv"; expect_rc 2
  expect_err "bad.ini:5: \[initial\] V_mps = ten: expected a number"
  [ -e "$work/out.csv" ] && fail "a CSV was written for a bad scenario"
  printf '[scenario]\nname = x\n[initial]\nh_m = 1000\nspeed = 3\n' > "$work/bad2.ini"
  run "$bin" sim "$work/bad2.ini"; expect_rc 2; expect_err "bad2.ini:5:.*unknown key"
  printf '[scenario]\nname = x\n' > "$work/bad3.ini"
  run "$bin" sim "$work/bad3.ini"; expect_rc 2; expect_err "missing section \[initial\]"
  run "$bin" sim no-such-scenario; expect_rc 2; expect_err "unknown scenario"
  run "$bin" sim "$work/missing.ini"; expect_rc 2; expect_err "missing.ini: cannot open"
  chmod 000 "$work/bad.ini"
  if [ "$(id -u)" -ne 0 ]; then
    run "$bin" sim "$work/bad.ini"; expect_rc 2; expect_err "cannot open"
  fi
  true
  ;;
bad_options)
  # usage errors exit 2 with a message naming the option
  run "$bin" sim calm-glide --frobnicate; expect_rc 2; expect_err "--frobnicate: unknown option"
  run "$bin" sim calm-glide --duration -3; expect_rc 2; expect_err "--duration"
  run "$bin" sim calm-glide --every 0.003; expect_rc 2; expect_err "--every"
  run "$bin" sim calm-glide --step 0.2; expect_rc 2; expect_err "--step"
  run "$bin" sim calm-glide --csv; expect_rc 2; expect_err "missing value"
  run "$bin" sim calm-glide --set initial.V_mps=3; expect_rc 2; expect_err "V = 3"
  ;;
unwritable_output)
  # an unwritable output path: exit 2, message, nothing left half-written
  run "$bin" sim calm-glide --csv /nonexistent-dir/out.csv; expect_rc 2
  expect_err "/nonexistent-dir/out.csv: cannot write"
  echo "keep" > "$work/existing.csv"
  printf '[scenario]\nname = x\n[initial]\nh_m = 1000\nV_mps = ten\n' > "$work/bad.ini"
  run "$bin" sim "$work/bad.ini" --csv "$work/existing.csv"; expect_rc 2
  [ "$(cat "$work/existing.csv")" = "keep" ] || fail "an existing file was damaged"
  ;;
controls_file)
  # a control law file drives the flight; a bad one names file:line
  printf 't_s,de_deg,da_deg,dr_deg\n0,0,0,0\n2,-5,0,0\n10,-5,0,0\n' > "$work/law.csv"
  run "$bin" sim calm-glide --duration 10 --controls "$work/law.csv" --csv "$work/c.csv"
  expect_rc 0
  awk -F, 'NR > 1 && $1 == 10 { if ($14 != -5) exit 1 }' "$work/c.csv" || fail "law not applied"
  printf 't_s,de_deg,da_deg,dr_deg\n0,0,0,0\n2,zz,0,0\n' > "$work/bad.csv"
  run "$bin" sim calm-glide --controls "$work/bad.csv"; expect_rc 2
  expect_err "bad.csv:3: de_deg: expected a number"
  ;;
ground_and_nonfinite)
  # ground contact ends the run cleanly; a diverging integration is a runtime failure (1):
  # here RK4 runs away within one step (to 4e11 m/s), caught as above the airframe's speed
  run "$bin" sim calm-glide --set initial.h_m=3 --csv "$work/g.csv"; expect_rc 0
  echo "$out" | grep -q "ground contact" || fail "no ground-contact report: $out"
  tail -1 "$work/g.csv" | awk -F, '{ exit !($4 <= 0) }' || fail "last row is not on the ground"
  run "$bin" sim sharp-gust --set aircraft.chi=100 --set scenario.step_s=0.05 \
      --set aircraft.M33_over_m=1 --csv "$work/nf.csv"
  expect_rc 1; expect_err "integration diverged"
  [ -e "$work/nf.csv" ] && fail "a CSV of a failed run was left"
  true
  ;;
blow_up_caught)
  # the reported blow-up: M33 = 5000 kg with the paper model and square rudder inputs ran to
  # V = 2.7e107 m/s and exit 0; now it ends above the airframe's 80 m/s, a run-time failure
  # (exit 1) with its message and no CSV, as fly and replay end it. With the constant rotary
  # derivatives the report flew (the geometry's damp this flight).
  { echo "t_s,de_deg,da_deg,dr_deg"; echo "0,0,0,20"
    for k in $(seq 1 60); do d=$(( k % 2 ? 20 : -20 )); echo "$k,0,0,$(( -d ))"; echo "$k,0,0,$d"; done
  } > "$work/square.csv"
  run "$bin" sim calm-glide --set aircraft.M33_kg=5000 --set aircraft.apparent_mass_model=paper \
      --set aircraft.damping=constants --controls "$work/square.csv" --duration 60 --csv "$work/b.csv"
  expect_rc 1; expect_err "airframe overspeed at t = [0-9.]+ s: V = 8[0-9.]+ m/s"
  [ -e "$work/b.csv" ] && fail "a CSV of a failed run was left"
  run "$bin" sim calm-glide --set aircraft.M33_kg=5000 --set aircraft.apparent_mass_model=paper \
      --set aircraft.damping=constants --controls "$work/square.csv" --duration 60
  expect_rc 1; echo "$out" | grep -q "airframe overspeed at t = " || fail "summary: $out"
  true
  ;;
default_runs)
  # bare sim of the default scenario prints the summary table
  run "$bin" sim --duration 5; expect_rc 0
  echo "$out" | grep -q "gust-practice" || fail "default scenario is not gust-practice"
  echo "$out" | grep -q "h_t" || fail "no summary table"
  ;;
derivatives)
  # microlift derivatives: the table (21 alphas), its CSV by column name, the help from the
  # option table, and an aircraft without a tail refused (exit 2) with nothing written. A
  # failure means the command lost a column or a row, or accepts an aircraft it cannot serve.
  run "$bin" derivatives --help; expect_rc 0
  echo "$out" | grep -q -- "--csv" || fail "derivatives --help lacks --csv"
  run "$bin" derivatives calm-glide --csv "$work/d.csv"; expect_rc 0
  [ "$(wc -l <"$work/d.csv")" -eq 22 ] || fail "expected a header and 21 rows: $(wc -l <"$work/d.csv")"
  col() { head -1 "$work/d.csv" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
  for c in alpha_deg CL Clp Clr Cnp Cnr Cmq Cyp Cyr wing_Clp tail_Cmq tail_Cyr; do
    [ -n "$(col $c)" ] || fail "CSV lacks column $c"
  done
  # total = wing + tail in every row, and Clr grows with C_L (the lift-borne part)
  awk -F, -v a="$(col Clr)" -v w="$(col wing_Clr)" -v t="$(col tail_Clr)" -v cl="$(col CL)" \
    'NR > 1 { if ($a - $w - $t > 1e-9 || $w + $t - $a > 1e-9) bad = 1
              if (NR > 2 && ($cl - pcl) * ($a - pa) <= 0) bad = 1; pcl = $cl; pa = $a }
     END { exit bad }' "$work/d.csv" || fail "parts do not add up or Clr does not follow C_L"
  run "$bin" derivatives calm-glide --set aircraft.damping=constants; expect_rc 0
  echo "$out" | grep -q "flown: the constants" || fail "constants not said: $out"
  sed '/^\[tail\]/,/^fin_z_m/d; s/^source = geometry/source = constants/' \
    assets/aircraft/ash26e.ini > "$work/notail.ini"
  sed -i "s|= ../aero/|= $PWD/assets/aero/|" "$work/notail.ini"
  printf '[scenario]\nname = t\n[aircraft]\nmodel = %s\n[initial]\nh_m = 1000\nV_mps = 12\n' \
    "$work/notail.ini" > "$work/s.ini"
  run "$bin" derivatives "$work/s.ini" --csv "$work/n.csv"; expect_rc 2
  expect_err "no \[tail\]"
  [ -e "$work/n.csv" ] && fail "a CSV was written for an aircraft without a tail"
  sed -i 's/^source = constants/source = geometry/' "$work/notail.ini"
  run "$bin" derivatives "$work/s.ini"; expect_rc 2
  expect_err "notail.ini:[0-9]+: \[damping\] source = geometry: geometry needs the tail"
  ;;
*)
  fail "unknown case $case_name"
  ;;
esac
echo "ok $case_name"
