#!/usr/bin/env bash
# Command-line tests of microlift study: cli_study.sh BINARY CASE. The study is
# tests/study/small.ini (6 optimize points of under a second each). Each case says what a
# failure means.
set -u
bin="$1"
case_name="$2"
here="$(dirname "$0")"
. "$here/../lib.sh"
small="$here/small.ini"

# results.csv without the wall times (the last field of each row): what must be the same
# whichever way the points were run
strip() { awk 'NR <= 2 { print; next } { sub(/,[^,]*$/, ""); print }' "$1"; }
same_results() {
  diff <(strip "$1") <(strip "$2") >"$work/diff" || fail "results differ: $1 vs $2: $(cat "$work/diff")"
}
# the uninterrupted run on all cores, the reference of the other ways
reference() {
  run "$bin" study "$small" --out "$work/ref" --quiet
  expect_rc 0
  [ "$(grep -c '^[0-9]' "$work/ref/results.csv")" -eq 6 ] || fail "expected 6 rows: $(cat "$work/ref/results.csv")"
}

case "$case_name" in
definition)
  # a bad definition exits 2 naming the file, line and key, and writes nothing; a point's
  # row holds what `microlift optimize` prints for the same command line (the study runs the
  # optimizer in-process, so a failure means the two disagree)
  refused "$work/bad.ini" '[study]\nname = bad\ncommand = optimize\nfrobnicate = 1\n[axis a]\nparam = --nodes\nvalues = 3\n' \
    "bad.ini:4: \[study\] frobnicate: unknown key" "$bin" study "$work/bad.ini" --out "$work/bad"
  [ -e "$work/bad" ] && fail "a bad definition wrote its folder"
  refused "$work/bad2.ini" '[study]\nname = bad\ncommand = optimize\nscenario = paper-case2\n[axis a]\nparam = --nodes\nvalues = 2\n' \
    "point 0 \(a=2\)" "$bin" study "$work/bad2.ini" --out "$work/bad"
  run "$bin" study "$work/nothere.ini"; expect_rc 2
  expect_err "nothere.ini: cannot open: no such file \\(built-in study names: paper-claims, m33-sweep\\)"
  # the six points share one M = 0 problem: it is computed once, and the rows of two models
  # (at most one of which computed it) are still those of `microlift optimize` run alone (a
  # failure: the shared M = 0 optimum is not the one a point's own run finds)
  run "$bin" study "$small" --out "$work/s" --jobs 2; expect_rc 0
  expect_err "M = 0 optima: 1 computed, 5 shared"
  for pt in translational,0.5 paper,1; do
    run "$bin" optimize paper-case2 --nodes 3 --no-search --max-evals 8 --M33-over-m "${pt#*,}" \
        --set aircraft.apparent_mass_model="${pt%,*}" --out "$work/o" --quiet
    python3 - "$work/s/results.csv" "$work/o/summary.csv" "${pt%,*}" "${pt#*,}" <<'PY' || fail "study row $pt differs from optimize"
import csv, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith('#')))
row = [r for r in rows if r["model"] == sys.argv[3] and r["M33"] == sys.argv[4]][0]
runs = {r["run"]: r for r in csv.DictReader(open(sys.argv[2]))}
for mine, theirs in (("gain_M0_m", runs["M0"]["gain_m"]), ("gain_M_m", runs["M"]["gain_m"]),
                     ("ht_gain_M0_m", runs["M0"]["ht_gain_m"]), ("aero_M0_m", runs["M0"]["ht_aero_m"]),
                     ("microlift_m", runs["M"]["ht_microlift_m"])):
    if row[mine] != theirs:
        print(mine, row[mine], theirs); sys.exit(1)
PY
  done
  # a sim study: its row's final altitude is the last row of `microlift sim --csv`
  printf '[study]\nname = glide\ncommand = sim\nscenario = calm-glide\noptions = --duration 5\n[axis M33]\nparam = aircraft.M33_over_m\nvalues = 0, 1\n' >"$work/sim.ini"
  run "$bin" study "$work/sim.ini" --out "$work/g" --quiet; expect_rc 0
  run "$bin" sim calm-glide --duration 5 --set aircraft.M33_over_m=1 --csv "$work/g.csv"; expect_rc 0
  python3 - "$work/g/results.csv" "$work/g.csv" <<'PY' || fail "sim study row differs from sim"
import csv, sys
row = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith('#')) if r["M33"] == "1"][0]
last = list(csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith('#')))[-1]
if abs(float(row["hT_m"]) - float(last["h_m"])) > 1e-6:
    print(row["hT_m"], last["h_m"]); sys.exit(1)
PY
  grep -q "improvement_pct by model and M33" "$work/s/table.txt" || fail "table.txt: $(cat "$work/s/table.txt")"
  [ -s "$work/s/study.png" ] || fail "no study.png"
  ;;
list)
  # the built-in studies have the points the issue names (27 and 84) and the shards
  # partition them: a failure means a shard would run a point twice or never
  run "$bin" study paper-claims --list; expect_rc 0
  echo "$out" | grep -q "^27 points" || fail "paper-claims: $out"
  [ "$(echo "$out" | grep -c ': microlift optimize')" -eq 27 ] || fail "paper-claims lists: $out"
  echo "$out" | grep -q "case=paper-case2 model=translational M33=0.5: microlift optimize --set aircraft.apparent_mass_model=translational --M33-over-m 0.5 paper-case2" \
    || fail "paper-claims point: $out"
  run "$bin" study m33-sweep --list; expect_rc 0
  echo "$out" | grep -q "^84 points" || fail "m33-sweep: $out"
  for k in 1 2 3; do
    "$bin" study paper-claims --list --shard $k/3 | awk '/: microlift/ { print $1 }' >>"$work/ids"
  done
  [ "$(sort -n "$work/ids" | tr '\n' ' ')" = "$(seq 0 26 | tr '\n' ' ')" ] || fail "shards: $(sort -n "$work/ids" | tr '\n' ' ')"
  run "$bin" study paper-claims --list --shard 4/3; expect_rc 2
  SLURM_ARRAY_TASK_ID=7 SLURM_ARRAY_TASK_MIN=5 SLURM_ARRAY_TASK_COUNT=3 \
    "$bin" study paper-claims --list --shard slurm >"$work/sl" || fail "--shard slurm"
  diff <(grep ': microlift' "$work/sl") <("$bin" study paper-claims --list --shard 3/3 | grep ': microlift') \
    || fail "--shard slurm is not shard ID - MIN + 1"
  ;;
resume_after_kill)
  # kill -9 after some points, Ctrl-C after one more, the same command again: the results
  # equal an uninterrupted run (a failure: a point lost, half-written, run twice with a
  # different answer, or a finished one not skipped)
  reference
  # (killed once the first point is in: the points after it share its M = 0 run and go
  # fast, so waiting for more would leave a loaded machine's shell too little time to kill)
  "$bin" study "$small" --out "$work/k" --jobs 1 --quiet >/dev/null 2>&1 &
  pid=$!
  for _ in $(seq 1 1200); do
    [ "$(ls "$work/k/points" 2>/dev/null | grep -c '^[0-9]*\.csv$')" -ge 1 ] && break
    sleep 0.05
  done
  kill -9 $pid
  wait $pid 2>/dev/null
  n=$(ls "$work/k/points" | grep -c '^[0-9]*\.csv$')
  [ "$n" -ge 1 ] && [ "$n" -lt 5 ] || fail "killed with $n points of 6 finished"
  # then Ctrl-C (SIGINT) after one more point: exit 130, the finished points kept
  "$bin" study "$small" --out "$work/k" --jobs 1 --quiet >/dev/null 2>"$work/int.err" &
  pid=$!
  for _ in $(seq 1 1200); do
    [ "$(ls "$work/k/points" | grep -c '^[0-9]*\.csv$')" -gt "$n" ] && break
    sleep 0.05
  done
  kill -INT $pid
  wait $pid
  rc=$?
  [ $rc -eq 130 ] || fail "Ctrl-C: exit $rc, expected 130: $(cat "$work/int.err")"
  grep -q "interrupted: .* points done" "$work/int.err" || fail "Ctrl-C message: $(cat "$work/int.err")"
  n=$(ls "$work/k/points" | grep -c '^[0-9]*\.csv$')
  [ "$n" -lt 6 ] || fail "Ctrl-C came after every point"
  [ "$(grep -c '^[0-9]' "$work/k/results.csv")" -eq "$n" ] || fail "results.csv lacks finished points"
  run "$bin" study "$small" --out "$work/k" --jobs 2; expect_rc 0
  echo "$err" | grep -q "$((6 - n)) to run ($n already in" || fail "finished points not skipped: $err"
  same_results "$work/ref/results.csv" "$work/k/results.csv"
  ls "$work/k/points" | grep -q tmp && fail "temporary files left: $(ls "$work/k/points")"
  ;;
changed_definition)
  # the same DIR with a changed definition is refused (exit 2, nothing lost) unless
  # --restart; a failure means points of one definition could be mixed into another's table
  reference
  sed 's/values = paper, translational/values = paper, kirchhoff/' "$small" >"$work/changed.ini"
  cp "$work/ref/results.csv" "$work/before.csv"
  run "$bin" study "$work/changed.ini" --out "$work/ref"; expect_rc 2
  expect_err "holds study test-small .* --restart"
  cmp -s "$work/before.csv" "$work/ref/results.csv" || fail "the refused run changed results.csv"
  run "$bin" study "$work/changed.ini" --out "$work/ref" --restart --quiet; expect_rc 0
  grep -q ",kirchhoff," "$work/ref/results.csv" || fail "restart did not run the new definition"
  grep -q ",translational," "$work/ref/results.csv" && fail "restart kept the old points"
  head -1 "$work/ref/results.csv" | grep -q "definition hash $(head -1 "$work/before.csv" | sed 's/.*hash \([0-9a-f]*\).*/\1/')" \
    && fail "the hash did not change with the definition"
  ;;
shards_merge)
  # two shards merged equal one run; a missing shard's points and a duplicate are named
  reference
  for k in 1 2; do
    run "$bin" study "$small" --shard $k/2 --out "$work/s$k" --quiet; expect_rc 0
  done
  [ "$(grep -c '^[0-9]' "$work/s1/results.csv")" -eq 3 ] || fail "shard 1 rows: $(cat "$work/s1/results.csv")"
  run "$bin" study merge "$work/s1" "$work/s2" --out "$work/m"; expect_rc 0
  same_results "$work/ref/results.csv" "$work/m/results.csv"
  run "$bin" study merge "$work/s1" --out "$work/m1"; expect_rc 1
  expect_err "missing point 1 \(model=paper M33=0.5\)"
  cp -r "$work/s2" "$work/s2copy"
  run "$bin" study merge "$work/s1" "$work/s2" "$work/s2copy" --out "$work/m2"; expect_rc 0
  expect_err "duplicate point 1 "
  same_results "$work/ref/results.csv" "$work/m2/results.csv"
  run "$bin" study merge "$work/s1" "$work/nothere" --out "$work/m3"; expect_rc 2
  ;;
parallel)
  # the shards through GNU parallel (here on this machine; over hosts with --sshlogin, see
  # the README) merged equal the local run. It prints how long it took (a line "timing:
  # study_cli.parallel ...", which .ci/run shows); each shard is bounded (--timeout), so a
  # shard stuck on a loaded machine fails the test with its name instead of the ctest timeout
  command -v parallel >/dev/null || { echo "timing: study_cli.parallel skipped in 0 s"; echo "SKIPPED: GNU parallel not installed"; exit 77; }
  t0=$SECONDS
  reference
  t1=$SECONDS
  parallel --will-cite --timeout 200 --joblog "$work/joblog" -j 3 \
    "$bin" study "$small" --shard {}/3 --out "$work/p{}" --quiet --jobs 1 ::: 1 2 3 \
    || fail "parallel failed: $(cat "$work/joblog")"
  t2=$SECONDS
  run "$bin" study merge "$work/p1" "$work/p2" "$work/p3" --out "$work/pm"; expect_rc 0
  same_results "$work/ref/results.csv" "$work/pm/results.csv"
  echo "timing: study_cli.parallel passed in $(( SECONDS - t0 )) s, local run $(( t1 - t0 )) s, 3 shards through GNU parallel $(( t2 - t1 )) s, merge $(( SECONDS - t2 )) s"
  ;;
modes)
  # a modes study over two axes (apparent-mass model x airspeed): each row holds, for each
  # rigid-body mode, the fields `microlift modes --csv` writes for the slowest root of that
  # kind (the same bytes), and the handling levels and stall speed that command prints, run
  # alone with the point's command line (a failure: the study's point is not the command)
  printf '[study]\nname = modes-small\ncommand = modes\nscenario = paper-case2\nrows = model\ncolumns = V\n[axis model]\nparam = aircraft.apparent_mass_model\nvalues = paper, translational\n[axis V]\nparam = --V\nvalues = 10, 14\n' >"$work/modes.ini"
  run "$bin" study "$work/modes.ini" --out "$work/ms" --quiet; expect_rc 0
  [ "$(grep -c '^[0-9]' "$work/ms/results.csv")" -eq 4 ] || fail "expected 4 rows: $(cat "$work/ms/results.csv")"
  for model in paper translational; do
    for V in 10 14; do
      run "$bin" modes paper-case2 --set aircraft.apparent_mass_model=$model --V $V --csv "$work/m.csv"
      expect_rc 0
      echo "$out" >"$work/m.txt"
      python3 - "$work/ms/results.csv" "$work/m.csv" "$work/m.txt" $model $V <<'PY' || fail "modes point $model V=$V differs from microlift modes"
import csv, re, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith('#')))
row = [r for r in rows if r["model"] == sys.argv[4] and r["V"] == sys.argv[5]][0]
assert row["status"] == "ok", row
roots = list(csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith('#')))
fields = {"re": "re_1ps", "im": "im_1ps", "period_s": "period_s", "damping": "damping_ratio",
          "t_half_s": "t_half_s", "t_double_s": "t_double_s"}
for kind in ("short_period", "phugoid", "roll", "spiral", "dutch_roll", "lateral_real"):
    mine = [r for r in roots if r["mode"] == kind]
    if not mine:
        assert all(row[kind + "_" + f] == "" for f in fields), (kind, row)
        continue
    slow = min(mine, key=lambda r: abs(float(r["re_1ps"])))
    for f, col in fields.items():
        assert row[kind + "_" + f] == slow[col], (kind, f, row[kind + "_" + f], slow[col])
text = open(sys.argv[3]).read()
vs = float(re.search(r"V_S = ([0-9.]+) m/s", text).group(1))
assert abs(float(row["V_S_mps"]) - vs) <= 0.006, (row["V_S_mps"], vs)
names = {"spiral": "spiral", "dutch_roll": "Dutch roll", "roll": "roll", "phugoid": "phugoid"}
blocks = {"13VS": text.split("At 1.3 V_S")[1].split("At minimum sink")[0],
          "minsink": text.split("At minimum sink")[1].split("Roll reversal")[0]}
for at, block in blocks.items():
    for q, name in names.items():
        line = [l for l in block.splitlines() if l.strip().startswith(name + ":")][0]
        lv = re.search(r"(worse than Level 3|Level \d)", line).group(1)
        lv = 4 if lv.startswith("worse") else int(lv[-1])
        assert int(row["level_%s_%s" % (q, at)]) == lv, (q, at, row["level_%s_%s" % (q, at)], line)
PY
    done
  done
  grep -q "spiral_t_double_s by model and V" "$work/ms/table.txt" || fail "table.txt: $(cat "$work/ms/table.txt")"
  ;;
trim)
  # a trim study over two axes (M33/m x airspeed) in an updraft gradient: each row's trim
  # columns are the bytes `microlift trim --csv` writes for the same point run alone (a
  # failure: the study's point is not the command); with the gradient the apparent mass
  # changes the trim (Eq. 21), so the two M33 rows must differ
  printf '[study]\nname = trim-small\ncommand = trim\noptions = --h 1000 --beta 5 --dUdy 0.3\nrows = M33\ncolumns = V\n[axis M33]\nparam = --M33-over-m\nvalues = 0, 0.5\n[axis V]\nparam = --V\nvalues = 9, 12\n' >"$work/trim.ini"
  run "$bin" study "$work/trim.ini" --out "$work/ts" --quiet; expect_rc 0
  [ "$(grep -c '^[0-9]' "$work/ts/results.csv")" -eq 4 ] || fail "expected 4 rows: $(cat "$work/ts/results.csv")"
  for r in 0 0.5; do
    for V in 9 12; do
      run "$bin" trim --V $V --h 1000 --beta 5 --dUdy 0.3 --M33-over-m $r --csv "$work/t.csv"
      expect_rc 0
      python3 - "$work/ts/results.csv" "$work/t.csv" $r $V <<'PY' || fail "trim point M33=$r V=$V differs from microlift trim"
import csv, sys
lines = [l for l in open(sys.argv[1]) if not l.startswith('#')]
head = lines[0].rstrip("\n").split(",")
row = [l.rstrip("\n").split(",") for l in lines[1:]]
row = [r for r in row if r[1] == sys.argv[3] and r[2] == sys.argv[4]][0]
theirs = open(sys.argv[2]).read().splitlines()
first = head.index("V_mps")
mine = ",".join(row[first:first + len(theirs[0].split(","))])
assert head[first:first + len(theirs[0].split(","))] == theirs[0].split(","), (head, theirs[0])
assert mine == theirs[1], (mine, theirs[1])
assert row[head.index("status")] == "converged", row
PY
    done
  done
  python3 - "$work/ts/results.csv" <<'PY' || fail "the apparent mass did not change the trim in the gradient"
import csv, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith('#')))
by = {(r["M33"], r["V"]): r for r in rows}
assert by[("0", "9")]["CLm"] != by[("0.5", "9")]["CLm"], (by[("0", "9")]["CLm"], by[("0.5", "9")]["CLm"])
PY
  # a point given a list where it takes one value is refused before anything runs
  printf '[study]\nname = trim-bad\ncommand = trim\noptions = --V 9,10\n[axis M33]\nparam = --M33-over-m\nvalues = 0\n' >"$work/trimbad.ini"
  run "$bin" study "$work/trimbad.ini" --out "$work/tb"; expect_rc 2
  expect_err "--V: a point takes one value"
  ;;
sim_together)
  # a sim study of one model flown from several starts and for several durations, and of a
  # second model (another M33): the points of a model are flown together (ml_fly_batch), and
  # each row is the bytes of the same point flown alone (one shard per point: a lone flight,
  # ml_fly); a failure means a flight flown together is not the flight flown alone, or the
  # points of different models were flown as one
  printf '[study]\nname = starts\ncommand = sim\nscenario = paper-case2\n[axis M33]\nparam = aircraft.M33_over_m\nvalues = 1, 0.4\n[axis T]\nparam = --duration\nvalues = 3, 7\n[axis psi]\nparam = initial.psi_deg\nvalues = 0, 40, 80\n[axis h]\nparam = initial.h_m\nvalues = 1000, 2\n' >"$work/starts.ini"
  run "$bin" study "$work/starts.ini" --out "$work/all" --jobs 1; expect_rc 0
  # 24 points: two models of 12 starts, each flown as one batch of 8 and one of 4
  expect_err "sim flights: 24 in 4 groups flown together, 0 alone"
  for k in $(seq 1 24); do
    run "$bin" study "$work/starts.ini" --out "$work/one-$k" --shard $k/24 --quiet; expect_rc 0
  done
  run "$bin" study merge $(for k in $(seq 1 24); do echo "$work/one-$k"; done) --out "$work/alone"
  expect_rc 0
  same_results "$work/all/results.csv" "$work/alone/results.csv"
  # starts 2 m up that do not meet the gust end on the ground: those ends were compared too
  [ "$(awk -F, '$5 == 2 && $10 <= 0' "$work/all/results.csv" | wc -l)" -ge 4 ] || fail "no landings: $(cat "$work/all/results.csv")"
  ;;
*)
  fail "unknown case $case_name"
  ;;
esac
exit 0
