#!/usr/bin/env bash
# Command-line tests of microlift optimize: cli_optimize.sh BINARY CASE. Each case says what a
# failure means.
set -u
bin="$1"
case_name="$2"
. "$(dirname "$0")/../lib.sh"

# the last row of a trajectory CSV, columns t_s..r_dps and ht_m, compared to 1e-9 (relative
# to max(1, |value|))
same_final() {
  python3 - "$1" "$2" <<'PY' || fail "final states differ: $1 vs $2"
import csv, sys
def last(p):
    rows = list(csv.DictReader(l for l in open(p) if not l.startswith('#')))
    return rows[-1]
a, b = last(sys.argv[1]), last(sys.argv[2])
keys = ["t_s", "x_m", "y_m", "h_m", "V_mps", "alpha_deg", "beta_deg", "phi_deg", "theta_deg",
        "psi_deg", "p_dps", "q_dps", "r_dps", "ht_m"]
for k in keys:
    x, y = float(a[k]), float(b[k])
    if abs(x - y) > 1e-9 * max(1.0, abs(x)):
        print(k, x, y)
        sys.exit(1)
PY
}

case "$case_name" in
round_trip)
  # optimize -> controls file -> sim --controls flies the same flight (the controls file is
  # a first-class law): a failure means a saved optimum cannot be replayed faithfully
  run "$bin" optimize paper-case2 --nodes 4 --no-search --max-evals 12 --out "$work/o" --quiet
  [ -f "$work/o/controls_M0.csv" ] || fail "no controls_M0.csv: $err"
  [ -f "$work/o/controls_M.csv" ] || fail "no controls_M.csv: $err"
  grep -q "^# law = spline-nodes" "$work/o/controls_M.csv" || fail "controls file not in node form"
  run "$bin" sim paper-case2 --controls "$work/o/controls_M.csv" --csv "$work/sim_M.csv"
  expect_rc 0
  same_final "$work/o/traj_M.csv" "$work/sim_M.csv"
  run "$bin" sim paper-case2 --controls "$work/o/controls_M0.csv" --csv "$work/sim_M0.csv" \
      --set aircraft.M33_over_m=0
  expect_rc 0
  same_final "$work/o/traj_M0.csv" "$work/sim_M0.csv"
  # and the two runs are different flights (the M33 setting matters)
  python3 - "$work/o/traj_M.csv" "$work/o/traj_M0.csv" <<'PY' && fail "M and M0 flights identical"
import csv, sys
a = list(csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith('#')))[-1]; b = list(csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith('#')))[-1]
sys.exit(0 if a["h_m"] == b["h_m"] else 1)
PY
  head -1 "$work/o/summary.csv" | grep -q "^run,M33_kg,h0_m,hT_m,gain_m,ht_gain_m,improvement_pct,max_residual,converged,evaluations,wall_s" \
    || fail "summary.csv header: $(head -1 "$work/o/summary.csv")"
  [ "$(wc -l < "$work/o/summary.csv")" -eq 3 ] || fail "summary.csv: expected 2 runs"
  ;;
infeasible_goal)
  # final V = 120 m/s after 10 s from 10 m/s cannot be met (|theta| <= 60 deg bounds the
  # acceleration by g sin 60 deg: V(T) < 95 m/s): exit 1, converged = 0 in the summary, a
  # message naming the problem, and the best attempt still written
  run "$bin" optimize paper-case1 --nodes 4 --max-evals 40 --no-compare --set goal.V_mps=120 \
      --out "$work/o" --quiet
  expect_rc 1
  echo "$err" | grep -q "not converged" || fail "no clear message: $err"
  [ -f "$work/o/controls_M.csv" ] && [ -f "$work/o/traj_M.csv" ] || fail "best attempt not saved"
  awk -F, 'NR == 2 { exit ($9 == 0 ? 0 : 1) }' "$work/o/summary.csv" \
    || fail "summary says converged: $(cat "$work/o/summary.csv")"
  ;;
fd_asked)
  # the gradients are exact by default, finite differences with --fd, and the summary says
  # which: a failure means --fd does not reach the optimizer (or the default is not exact)
  for fd in "" --fd; do
    run "$bin" optimize paper-case1 --nodes 4 --no-search --max-evals 6 --no-compare $fd \
        --out "$work/o$fd" --quiet
    [ "$rc" -le 1 ] || fail "optimize $fd: exit $rc: $err" # 1: not converged in 6 evaluations
    want="gradients: exact"
    [ -n "$fd" ] && want="gradients: finite differences (asked for)"
    echo "$out" | grep -q "$want" || fail "optimize $fd: no '$want' in: $out"
  done
  ;;
usage)
  # bad usage and input exit 2 with a message; --help documents the options
  run "$bin" optimize --help; expect_rc 0
  echo "$out" | grep -q -- "--restarts" || fail "help lacks --restarts"
  echo "$out" | grep -q -- "--fd" || fail "help lacks --fd"
  run "$bin" optimize calm-glide --out "$work/o"; expect_rc 2
  echo "$err" | grep -q "goal" || fail "no-goal message: $err"
  run "$bin" optimize paper-case1 --nodes 2; expect_rc 2
  run "$bin" optimize paper-case1 --frobnicate; expect_rc 2
  run "$bin" optimize; expect_rc 2
  ;;
*)
  fail "unknown case $case_name"
  ;;
esac
exit 0
