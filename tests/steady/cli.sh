#!/usr/bin/env bash
# Command-line tests of microlift trim and microlift polar: cli.sh BINARY CASE. Each case says
# what a failure means for a user.
set -u
bin="$1"
case_name="$2"
. "$(dirname "$0")/../lib.sh"
# a PNG of the given width: signature and IHDR
expect_png() {
  [ -s "$1" ] || fail "no plot at $1"
  [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "$1 is not a PNG"
  w=$(od -An -tu1 -j16 -N4 "$1" | awk '{print $1*16777216 + $2*65536 + $3*256 + $4}')
  [ "$w" -eq "$2" ] || fail "$1 is $w pixels wide, expected $2"
}

case "$case_name" in
trim_point)
  # one trim point prints every unknown and the six residuals, all tiny: what an engineer
  # reads to trust the point
  run "$bin" trim --V 10 --h 1000 --beta 5 --dUdy 0.3 --M33-over-m 0.5; expect_rc 0
  for k in "alpha" "flight path gamma" "bank phi" "elevator de" "aileron da" "rudder dr" \
           "sink rate" "efficiency E" "C_Lm" "residuals"; do
    echo "$out" | grep -q "$k" || fail "the single-point output lacks '$k'"
  done
  echo "$out" | grep -q "converged" || fail "the point did not converge: $out"
  res=$(echo "$out" | sed -n 's/.*max scaled residual \([^,]*\),.*/\1/p')
  awk -v r="$res" 'BEGIN { exit !(r < 1e-9) }' || fail "max residual $res is not below 1e-9"
  ;;
trim_sweep_csv)
  # the Fig. 5 sweep: exact header, 31 x 6 rows, all converged with residuals below 1e-9;
  # at dU/dy = 0 the curve is symmetric in beta (sink(-b) = sink(b)), with a gradient it is not
  run "$bin" trim --V 10 --h 1000 --beta -15:15:1 --dUdy 0:0.5:0.1 --M33-over-m 0.5 --csv "$work/f5.csv"
  expect_rc 0
  head -1 "$work/f5.csv" | grep -qx "V_mps,h_m,beta_deg,dUdx_1ps,dUdy_1ps,alpha_deg,gamma_deg,phi_deg,de_deg,da_deg,dr_deg,sink_mps,efficiency,CL,CD,CLm,converged,max_residual" \
    || fail "bad CSV header: $(head -1 "$work/f5.csv")"
  [ "$(tail -n +2 "$work/f5.csv" | wc -l)" -eq 186 ] || fail "expected 186 rows"
  awk -F, 'NR > 1 && ($17 != 1 || $18 + 0 >= 1e-9) { bad++ } END { exit bad > 0 }' "$work/f5.csv" \
    || fail "a Fig. 5 point did not converge below 1e-9"
  awk -F, 'NR > 1 && $5 == 0 { s[$3 + 0] = $12 } END {
      for (b = 1; b <= 15; b++) if ((s[b] - s[-b])^2 > 1e-20) exit 1 }' "$work/f5.csv" \
    || fail "the calm-gradient curve is not symmetric in beta"
  awk -F, 'NR > 1 && $5 == 0.5 { s[$3 + 0] = $12 } END { exit !(s[15] < s[-15] - 0.1) }' \
    "$work/f5.csv" || fail "a lateral gradient of 0.5 1/s does not favour positive sideslip"
  # CSV to standard output carries the same rows; the table then goes to stderr
  run "$bin" trim --V 10 --beta -2:2:2 --dUdy 0.2 --csv -; expect_rc 0
  [ "$(echo "$out" | wc -l)" -eq 4 ] || fail "--csv - wrote $(echo "$out" | wc -l) lines"
  expect_err "min sink"
  ;;
trim_out_of_data)
  # sideslip beyond the aerodynamic data is a row with converged = 0 and a warning, never a
  # silent number
  run "$bin" trim --V 10 --beta 10,20 --csv "$work/o.csv"; expect_rc 0
  expect_err "warning: .*outside the aerodynamic data"
  awk -F, 'NR == 2 && $17 != 1 { exit 1 } NR == 3 && $17 != 0 { exit 1 }' "$work/o.csv" \
    || fail "converged flags wrong: $(cat "$work/o.csv")"
  # a single point that cannot be trimmed is a runtime failure
  run "$bin" trim --V 10 --beta 30; expect_rc 1
  ;;
speed_polar)
  # the calm wings-level glide over a speed range gives the speed polar: best L/D and minimum
  # sink with their speeds, minimum sink below best-L/D speed
  run "$bin" trim --V 8:30:0.5 --beta 0; expect_rc 0
  line=$(echo "$out" | grep "min sink")
  [ -n "$line" ] || fail "no speed-polar summary: $out"
  vs=$(echo "$line" | sed -n 's/.*min sink [0-9.]* m\/s at V = \([0-9.]*\).*/\1/p')
  vb=$(echo "$line" | sed -n 's/.*best L\/D [0-9.]* at V = \([0-9.]*\).*/\1/p')
  [ -n "$vs" ] && [ -n "$vb" ] || fail "cannot read the polar summary: $line"
  awk -v a="$vs" -v b="$vb" 'BEGIN { exit !(a < b) }' || fail "min-sink speed $vs not below best-L/D speed $vb"
  ;;
trim_plot)
  # --plot writes a PNG (written under a temporary name, renamed); a plot into a missing
  # folder is bad input (exit 2, as for every output path) and leaves nothing behind
  run "$bin" trim --V 10 --beta -15:15:3 --dUdy 0:0.5:0.25 --plot "$work/fig5.png"; expect_rc 0
  expect_png "$work/fig5.png" 1400
  run "$bin" trim --V 8:20:2 --plot "$work/nodir/x.png"; expect_rc 2
  expect_err "nodir/x.png: cannot write"
  # over an existing plot, a new one replaces it whole, and no temporary file stays
  run "$bin" trim --V 8:20:2 --plot "$work/fig5.png"; expect_rc 0
  expect_png "$work/fig5.png" 1400
  ls "$work" | grep -q "tmp" && fail "a temporary file was left: $(ls "$work")"
  ;;
polar)
  # the polar table, exact CSV header, C_Lm = 0 rows at AR = 27.69 reproduce the table's
  # C_L and C_D (checked in test_steady); here: the gain column is 0 at C_Lm = 0, positive above
  run "$bin" polar --W 1000 --S 10 --AR 5,10,15 --CLm 0:0.5:0.1 --csv "$work/p.csv" --plot "$work/p.png"
  expect_rc 0
  echo "$out" | grep -q "Oswald factor" || fail "no Oswald factor printed"
  [ "$(echo "$out" | grep -cE '^ +(5|10|15) +0\.[0-9]{3} \|')" -eq 18 ] || fail "expected 18 table rows: $out"
  echo "$out" | grep -E '^ +(5|10|15) +0\.000 \|' | grep -q '+0.00 (+0.0%)' || fail "gain at C_Lm = 0 is not 0"
  head -1 "$work/p.csv" | grep -qx "AR,CLm,alpha_deg,CL,CD,efficiency,V_mps,sink_mps" || fail "bad polar CSV header"
  awk -F, 'NR > 1 && ($8 <= 0 || $7 <= 0) { exit 1 }' "$work/p.csv" || fail "a polar row has no glide"
  expect_png "$work/p.png" 1600
  ;;
bad_options)
  # bad usage exits 2 with a message naming the option: unknown flag, malformed range,
  # step 0, a step away from the stop, negative speed, non-numbers
  run "$bin" trim --frobnicate; expect_rc 2; expect_err "unknown option"
  run "$bin" trim --beta 1:2; expect_rc 2; expect_err "--beta"
  run "$bin" trim --beta 0:10:0; expect_rc 2; expect_err "step must not be 0"
  run "$bin" trim --beta 0:10:-1; expect_rc 2; expect_err "leads away"
  run "$bin" trim --V -5; expect_rc 2; expect_err "--V"
  run "$bin" trim --V 10,,12; expect_rc 2; expect_err "--V"
  run "$bin" trim --dUdy abc; expect_rc 2; expect_err "not a number"
  run "$bin" trim --h; expect_rc 2; expect_err "missing value"
  run "$bin" trim --M33 10 --M33-over-m 0.5; expect_rc 2; expect_err "one of them"
  run "$bin" trim --aircraft /nonexistent.ini; expect_rc 2
  run "$bin" polar --AR 0; expect_rc 2; expect_err "--AR"
  run "$bin" polar --CLm 0:1:-0.1; expect_rc 2; expect_err "leads away"
  run "$bin" polar --W -1000; expect_rc 2; expect_err "--W"
  run "$bin" polar --bogus; expect_rc 2; expect_err "unknown option"
  run "$bin" trim --help; expect_rc 0
  echo "$out" | grep -q -- "--dUdy" || fail "trim --help lacks --dUdy"
  run "$bin" polar --help; expect_rc 0
  echo "$out" | grep -q -- "--CLm" || fail "polar --help lacks --CLm"
  ;;
*)
  fail "unknown case $case_name"
  ;;
esac
exit 0
