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
  fm=$(csv_column "$work/m0.csv" Fm_N) || exit 1
  [ "$(echo "$fm" | wc -l)" -eq 201 ] || fail "expected 201 rows (10 s every 0.05 s)"
  echo "$fm" | awk '$1 != 0 { bad = 1 } END { exit bad }' || fail "F_m not zero with M33 = 0"
  run "$bin" sim paper-case2 --csv "$work/m1.csv"; expect_rc 0
  fm=$(csv_column "$work/m1.csv" Fm_N) || exit 1
  echo "$fm" | awk '$1 > 1 { seen = 1 } END { exit !seen }' \
    || fail "no microlift with M33/m = 1 in the gust"
  run "$bin" sim paper-case2 --set aircraft.M33_kg=abc; expect_rc 2
  expect_err "--set aircraft.M33_kg=abc.*expected a number"
  run "$bin" sim paper-case2 --set nosuch; expect_rc 2; expect_err "SECTION.KEY=VALUE"
  ;;
bad_scenario_file)
  # a malformed scenario names file:line:key, exits 2, and writes no CSV
  refused "$work/bad.ini" '[scenario]\nname = x\n[initial]\nh_m = 1000\nV_mps = ten\n' \
    "bad.ini:5: \[initial\] V_mps = ten: expected a number" "$bin" sim "$work/bad.ini" --csv "$work/out.csv"
  [ -e "$work/out.csv" ] && fail "a CSV was written for a bad scenario"
  refused "$work/bad2.ini" '[scenario]\nname = x\n[initial]\nh_m = 1000\nspeed = 3\n' \
    "bad2.ini:5:.*unknown key" "$bin" sim "$work/bad2.ini"
  refused "$work/bad3.ini" '[scenario]\nname = x\n' "missing section \[initial\]" "$bin" sim "$work/bad3.ini"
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
output_kinds)
  # what is at an output path decides how it is written (one writer for every output): a
  # symbolic link is followed and its target replaced, a FIFO or device is written through and
  # stays what it is, a folder is bad input. A failure means an output replaced a link, a
  # device or a FIFO with a file of its own, or left its reader with nothing.
  csv_rows() { grep -c '^[0-9.-]*,' "$1"; }
  mkdir "$work/real"
  ln -s real/target.csv "$work/link.csv"
  run "$bin" sim calm-glide --duration 1 --csv "$work/link.csv"; expect_rc 0
  [ -L "$work/link.csv" ] || fail "the symbolic link was replaced by a file"
  [ "$(csv_rows "$work/real/target.csv")" -eq 21 ] || fail "the link's target did not get the rows"
  ls "$work/real" | grep -q tmp && fail "a temporary file was left beside the target"
  mkfifo "$work/fifo"
  cat "$work/fifo" > "$work/from_fifo" &
  reader=$!
  run "$bin" sim calm-glide --duration 1 --csv "$work/fifo"; expect_rc 0
  wait "$reader"
  [ -p "$work/fifo" ] || fail "the FIFO was replaced"
  [ "$(csv_rows "$work/from_fifo")" -eq 21 ] || fail "the FIFO's reader got $(csv_rows "$work/from_fifo") rows, not 21"
  if [ "$(id -u)" -eq 0 ]; then # device nodes of our own, never the system's
    mknod "$work/null" c 1 3 && mknod "$work/full" c 1 7 || fail "mknod"
    run "$bin" sim calm-glide --duration 1 --csv "$work/null"; expect_rc 0
    [ -c "$work/null" ] || fail "the device node was replaced by a file"
    run "$bin" sim calm-glide --duration 1 --csv "$work/full"; expect_rc 1
    expect_err "full: write failed"
    [ -c "$work/full" ] || fail "the full device was replaced by a file"
  fi
  run "$bin" sim calm-glide --duration 1 --csv "$work/real"; expect_rc 2; expect_err "is a folder"
  echo keep > "$work/mine.csv"; chmod 640 "$work/mine.csv"
  run "$bin" sim calm-glide --duration 1 --csv "$work/mine.csv"; expect_rc 0
  [ "$(stat -c %a "$work/mine.csv")" = 640 ] || fail "a replaced file lost its permissions"
  # the other writers: the screen dump through a FIFO, a plot through a link
  printf '0 Enter\n' > "$work/k"
  cat "$work/fifo" > "$work/screen_fifo" &
  reader=$!
  run "$bin" replay calm-glide --keys "$work/k" --duration 1 --screen "$work/fifo"; expect_rc 0
  wait "$reader"
  grep -q "calm-glide" "$work/screen_fifo" || fail "the screen dump did not reach the FIFO"
  if "$bin" polar --help 2>&1 | grep -q -- "--plot"; then
    ln -s real/polar.png "$work/plot.png"
    run "$bin" polar --AR 10 --CLm 0 --plot "$work/plot.png"; expect_rc 0
    [ -L "$work/plot.png" ] && [ -s "$work/real/polar.png" ] || fail "the plot replaced its link"
  fi
  ;;
stale_and_killed_temporaries)
  # a run killed by SIGTERM or SIGINT removes its temporary file; a later run removes the ones
  # of processes that are gone. A failure means killed runs leave OUT.tmp.PID files behind.
  dead=$(sh -c 'echo $$')
  echo stale > "$work/o.csv.tmp.$dead"
  echo other > "$work/notes.tmp.x"
  run "$bin" sim calm-glide --duration 1 --csv "$work/o.csv"; expect_rc 0
  [ -e "$work/o.csv.tmp.$dead" ] && fail "the stale temporary file of process $dead was left"
  [ -e "$work/notes.tmp.x" ] || fail "a file that is no temporary of ours was removed"
  for sig in TERM INT; do
    # a background job of a script starts with SIGINT ignored: give it the default back
    env --default-signal=INT "$bin" sim calm-glide --step 1e-5 --duration 600 \
      --csv "$work/long.csv" 2>/dev/null &
    pid=$!
    while ! [ -s "$work/long.csv.tmp.$pid" ]; do
      kill -0 "$pid" 2>/dev/null || fail "the long run ended before writing"
      sleep 0.2
    done
    kill -s "$sig" "$pid"
    wait "$pid"
    [ -e "$work/long.csv.tmp.$pid" ] && fail "SIG$sig left long.csv.tmp.$pid"
    [ -e "$work/long.csv" ] && fail "SIG$sig left a long.csv"
  done
  true
  ;;
damping_off_is_said)
  # with rotary damping off the table's static moments do net work in still air: the run
  # says so at the start, beside the budget, and on the terminal's status line. A failure
  # means a budget that does not close is shown as if it did.
  run "$bin" sim calm-glide --duration 2 --set aircraft.damping=off; expect_rc 0
  expect_err "warning: rotary damping is off"
  echo "$out" | grep -q "warning: rotary damping is off" || fail "the summary does not say it: $out"
  run "$bin" sim calm-glide --duration 2; expect_rc 0
  grep -q "damping" "$work/err" "$work/out" && fail "a damping warning with damping on: $out $err"
  printf '0 Enter\n' > "$work/k"
  run "$bin" replay calm-glide --keys "$work/k" --duration 1 --set aircraft.damping=off \
    --screen "$work/s.txt"; expect_rc 0
  head -1 "$work/s.txt" | grep -q "NO DAMPING" || fail "the status line does not say it: $(head -1 "$work/s.txt")"
  [ "$(grep -c "warning: rotary damping is off" "$work/err")" -eq 2 ] \
    || fail "the replay does not say it at the start and in its report: $err"
  ;;
progress_on_a_terminal)
  # a long headless run (300000 steps) shows its progress when standard error is a terminal
  # (script gives it one), and prints none into a file. A failure means a long run is silent
  # for minutes on a terminal, or litters a log with carriage returns.
  script -qec "$bin sim calm-glide --step 1e-4 --duration 30" "$work/typescript" >/dev/null \
    || fail "the run under script failed"
  grep -q "microlift sim: t = 15.0 of 30 s (50%)" "$work/typescript" \
    || fail "no progress line on a terminal: $(tr '\r' '\n' < "$work/typescript" | head -5)"
  run "$bin" sim calm-glide --step 1e-4 --duration 30; expect_rc 0
  grep -q "%)" "$work/err" && fail "a progress line into a file: $err"
  true
  ;;
controls_file)
  # a control law file drives the flight; a bad one names file:line
  printf 't_s,de_deg,da_deg,dr_deg\n0,0,0,0\n2,-5,0,0\n10,-5,0,0\n' > "$work/law.csv"
  run "$bin" sim calm-glide --duration 10 --controls "$work/law.csv" --csv "$work/c.csv"
  expect_rc 0
  # the row at t = 10 s has the law's de (a missing row is a failure too)
  t=$(csv_column "$work/c.csv" t_s) || exit 1
  de=$(csv_column "$work/c.csv" de_deg) || exit 1
  paste -d' ' <(echo "$t") <(echo "$de") | awk '$1 == 10 { seen = 1; if ($2 != -5) exit 1 }
    END { exit !seen }' || fail "law not applied at t = 10 s"
  printf 't_s,de_deg,da_deg,dr_deg\n0,0,0,0\n2,zz,0,0\n' > "$work/bad.csv"
  run "$bin" sim calm-glide --controls "$work/bad.csv"; expect_rc 2
  expect_err "bad.csv:3: de_deg: expected a number"
  ;;
ground_and_nonfinite)
  # ground contact ends the run cleanly; a diverging integration is a runtime failure (1):
  # here RK4 runs away within one step (to 4e11 m/s), caught as above the airframe's speed
  run "$bin" sim calm-glide --set initial.h_m=3 --csv "$work/g.csv"; expect_rc 0
  echo "$out" | grep -q "ground contact" || fail "no ground-contact report: $out"
  h=$(csv_column "$work/g.csv" h_m) || exit 1
  echo "$h" | tail -1 | awk '{ exit !($1 <= 0) }' || fail "last row is not on the ground"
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
