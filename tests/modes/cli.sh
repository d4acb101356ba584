#!/usr/bin/env bash
# Command-line tests of microlift modes: cli.sh BINARY CASE. Each case says what a failure
# means for a user.
set -u
bin="$1"
case_name="$2"
. "$(dirname "$0")/../lib.sh"
header="V_mps,h_m,M33_kg,mode,re_1ps,im_1ps,period_s,damping_ratio,t_half_s,t_double_s"

case "$case_name" in
help)
  # `modes --help` documents every option and the CSV columns; the top-level help lists the
  # command: otherwise a user cannot find or use it
  run "$bin" modes --help; expect_rc 0
  for k in "--V LIST" "--h M" "--M33-over-m R" "--set SEC.KEY=V" "--csv OUT" "--plot OUT.png" \
           "short_period" "lateral_real" "t_double"; do
    echo "$out" | grep -qF -- "$k" || fail "modes --help lacks '$k'"
  done
  echo "$out" | tr -d ' \n' | grep -qF "$(echo "$header" | tr -d ' ')" \
    || fail "modes --help does not give the CSV columns"
  run "$bin" --help; expect_rc 0
  echo "$out" | grep -qE "^  modes +linear modes" || fail "microlift --help does not list modes"
  ;;
csv_header)
  # the CSV: comment lines naming the scenario and apparent mass, then exactly the header;
  # one row per real root or complex pair: 19 roots at each speed = rows with im > 0 counted
  # twice; fields that do not apply are empty (a real root has no period, a decaying root no
  # doubling time), so a spreadsheet never reads a made-up number
  run "$bin" modes --V 10,20 --csv "$work/m.csv"; expect_rc 0
  first=$(grep -v '^#' "$work/m.csv" | head -1)
  [ "$first" = "$header" ] || fail "bad CSV header: $first"
  grep -q '^# .*M33 = 59.6' "$work/m.csv" || fail "the CSV comment does not give M33: $(head -3 "$work/m.csv")"
  grep -q '^# .*apparent-mass model translational' "$work/m.csv" \
    || fail "the CSV comment does not name the apparent-mass model: $(head -3 "$work/m.csv")"
  # the model a scenario (or --set) chooses is the one analysed and named: the paper model's
  # omega x (M v) slows the 10 m/s phugoid's growth
  run "$bin" modes --set aircraft.apparent_mass_model=paper --csv -; expect_rc 0
  echo "$out" | grep -q '^# .*apparent-mass model paper' || fail "paper model not named: $out"
  t_paper=$(echo "$out" | awk -F, '$4 == "phugoid" { print $10 }')
  run "$bin" modes --csv -; expect_rc 0
  t_transl=$(echo "$out" | awk -F, '$4 == "phugoid" { print $10 }')
  awk -v a="$t_paper" -v b="$t_transl" 'BEGIN { exit !(a > b * 1.2) }' \
    || fail "phugoid doubling: paper $t_paper s, translational $t_transl s: the model did not reach the analysis"
  for V in 10 20; do
    roots=$(awk -F, -v V=$V '!/^#/ && NR > 1 && $1 == V { n += ($6 > 0 ? 2 : 1) } END { print n }' "$work/m.csv")
    [ "$roots" = 19 ] || fail "V = $V: $roots roots in the CSV, expected 19"
  done
  awk -F, '!/^#/ && $1 != "V_mps" {
      if (NF != 10) { print "fields: " $0; bad = 1 }
      if ($4 !~ /^(short_period|phugoid|roll|spiral|dutch_roll|lateral_real|lag|zero)$/) { print "mode: " $0; bad = 1 }
      if ($6 == 0 && ($7 != "" || $8 != "")) { print "real root with a period: " $0; bad = 1 }
      if ($6 > 0 && ($7 == "" || $8 == "")) { print "pair without a period: " $0; bad = 1 }
      if ($5 < 0 && $10 != "") { print "decaying root with t_double: " $0; bad = 1 }
      if ($5 > 0 && $9 != "") { print "growing root with t_half: " $0; bad = 1 }
    } END { exit bad }' "$work/m.csv" || fail "malformed CSV rows"
  # the 10 m/s glide: phugoid (a growing pair) and spiral (a growing real root), 9 lags
  awk -F, '$1 == 10 && $4 == "phugoid" && $6 > 0 && $10 > 0 { p = 1 }
           $1 == 10 && $4 == "spiral" && $6 == 0 && $10 > 0 { s = 1 }
           $1 == 10 && $4 == "lag" { l++ }
           END { exit !(p && s && l == 9) }' "$work/m.csv" \
    || fail "at 10 m/s the CSV lacks the growing phugoid, the growing spiral or the 9 lags"
  # M33 from --M33-over-m, and to standard output (the table then goes to stderr)
  run "$bin" modes --M33-over-m 0 --csv -; expect_rc 0
  echo "$out" | grep -v '^#' | head -1 | grep -qx "$header" || fail "--csv - header: $out"
  echo "$out" | awk -F, '!/^#/ && $1 != "V_mps" && $3 != 0 { exit 1 }' || fail "M33 is not 0 with --M33-over-m 0"
  expect_err "short_period"
  ;;
table)
  # without arguments: the aircraft at 10 m/s and 1000 m, a table and the plain-words
  # summary; a scenario gives its own speed and altitude (gust-practice: 1.3 V_S, 600 m)
  run "$bin" modes; expect_rc 0
  echo "$out" | grep -q "^V = 10 m/s, h = 1000 m" || fail "default is not 10 m/s at 1000 m: $out"
  for k in short_period phugoid roll spiral "lag (x9)" "For the pilot" "Spiral: a bank"; do
    echo "$out" | grep -qF "$k" || fail "the table lacks '$k'"
  done
  # the handling summary: both speeds, the five figures with levels; --no-handling drops it
  for k in "Handling (MIL-F-8785C" "At 1.3 V_S" "At minimum sink" "spiral: " "Dutch roll: " \
           "roll: time constant" "phugoid: " "Level 1" "Roll reversal"; do
    echo "$out" | grep -qF "$k" || fail "the handling summary lacks '$k'"
  done
  run "$bin" modes --no-handling; expect_rc 0
  echo "$out" | grep -q "Handling" && fail "--no-handling printed the summary"
  run "$bin" modes gust-practice; expect_rc 0
  # its start, 1.3 times the stall speed the handling summary gives (V_S to 0.01 m/s)
  echo "$out" | awk '/^V = [0-9.]+ m\/s, h = 600 m/ { v = $3 }
                     !vs && match($0, /V_S = [0-9.]+ m\/s/) { vs = substr($0, RSTART + 6, RLENGTH - 10) }
                     END { d = v - 1.3 * vs; exit !(v > 0 && vs > 0 && d < 0.007 && d > -0.007) }' \
    || fail "gust-practice: not its 1.3 V_S at 600 m: $out"
  echo "$out" | grep -q "scenario gust-practice" || fail "the scenario is not named: $out"
  # --set reaches the model: without rotary damping the roll subsidence is far slower (the
  # fastest roll root; the model notes say a neutral roll root then appears too)
  fastest_roll='$4 == "roll" && (r == "" || $5 < r) { r = $5 } END { print r }'
  run "$bin" modes --set aircraft.damping=false --csv -; expect_rc 0
  roll_off=$(echo "$out" | awk -F, "$fastest_roll")
  run "$bin" modes --csv -; expect_rc 0
  roll_on=$(echo "$out" | awk -F, "$fastest_roll")
  awk -v a="$roll_off" -v b="$roll_on" 'BEGIN { exit !(a > b / 4) }' \
    || fail "--set aircraft.damping=false did not weaken the roll damping ($roll_off vs $roll_on)"
  # a sweep prints one table per speed; a speed that cannot be trimmed is a warning
  run "$bin" modes --V 4,10; expect_rc 0
  [ "$(echo "$out" | grep -c '^V = ')" -eq 1 ] || fail "expected one table"
  expect_err "warning: no wings-level glide to linearize at V = 4 m/s"
  run "$bin" modes --V 4; expect_rc 1
  ;;
bad_input)
  # bad input: exit 2 and a message naming the option or key, nothing written
  run "$bin" modes --V abc; expect_rc 2; expect_err "--V abc"
  run "$bin" modes --V 10:5:1; expect_rc 2; expect_err "--V"
  run "$bin" modes --h 20000; expect_rc 2; expect_err "--h 20000"
  run "$bin" modes --M33-over-m -1; expect_rc 2; expect_err "--M33-over-m -1"
  run "$bin" modes --M33-over-m; expect_rc 2; expect_err "--M33-over-m: missing value"
  run "$bin" modes --set aircraft.nonsense=1; expect_rc 2; expect_err "nonsense"
  run "$bin" modes --bogus; expect_rc 2; expect_err "--bogus: unknown option"
  run "$bin" modes no-such-scenario; expect_rc 2; expect_err "no-such-scenario"
  run "$bin" modes calm-glide extra; expect_rc 2; expect_err "extra: unexpected argument"
  run "$bin" modes --csv "$work/nodir/m.csv"; expect_rc 2; expect_err "nodir/m.csv"
  left=$(ls "$work" | grep -vx -e out -e err)
  [ -z "$left" ] || fail "bad input left files: $left"
  ;;
plot)
  # --plot writes a 2 x 2 figure (1400 px wide), replaced whole; into a missing folder it
  # fails with exit 1 and leaves nothing behind
  run "$bin" modes --V 8:30:1 --plot "$work/m.png"; expect_rc 0
  [ -s "$work/m.png" ] || fail "no plot"
  [ "$(head -c 8 "$work/m.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "not a PNG"
  w=$(od -An -tu1 -j16 -N4 "$work/m.png" | awk '{print $1*16777216 + $2*65536 + $3*256 + $4}')
  [ "$w" -eq 1400 ] || fail "the plot is $w pixels wide, expected 1400"
  run "$bin" modes --V 10 --plot "$work/m.png"; expect_rc 0
  run "$bin" modes --plot "$work/nodir/x.png"; expect_rc 2 # a bad output path is bad input
  ls "$work" | grep -q "tmp" && fail "a temporary file was left: $(ls "$work")"
  ;;
*)
  fail "unknown case $case_name"
  ;;
esac
exit 0
