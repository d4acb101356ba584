#!/bin/bash
# replay.sh BIN CASE: microlift replay, headless, through the real binary.
#   golden        the same scenario and key script give byte-identical CSV and screen text
#                 and the same state bits, pinned by tests/tui/golden/gust-practice.sha256.
#                 A deliberate change of the physics or of the screen changes them; refresh
#                 with: ML_UPDATE_GOLDEN=1 bash tests/tui/replay.sh BUILD/src/app/microlift golden
#   bad_scripts   unknown keys, times out of order, bad counts: exit 2 naming file:line
#   usage         missing --keys, a missing file, a bad --screen-size: exit 2
#   no_terminal   fly without a terminal says how to fly headless and exits 2
#   stop_reasons  the summary says why a flight stopped: paused, quit, its end, an overspeed
set -u
bin=$1
case_name=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL $case_name: $*" >&2; exit 1; }
run() { out=$("$@" 2>"$work/err"); rc=$?; err=$(cat "$work/err"); }
expect_rc() { [ "$rc" -eq "$1" ] || fail "exit $rc, expected $1: $err"; }
expect_err() { echo "$err" | grep -qF -- "$1" || fail "stderr lacks '$1': $err"; }

golden=tests/tui/golden
case $case_name in
golden)
  # a failure means the flight (or its screen) changed: a physics, stick or layout change,
  # or lost determinism (the two runs differ)
  for i in 1 2; do
    run "$bin" replay gust-practice --keys "$golden/gust-practice.keys" \
        --ghost "$golden/ghost-law.csv" --csv "$work/run$i.csv" --screen "$work/run$i.txt"
    expect_rc 0
    echo "$err" | grep "^state hash" > "$work/run$i.hash" || fail "no state hash: $err"
  done
  cmp -s "$work/run1.csv" "$work/run2.csv" || fail "two replays gave different CSV"
  cmp -s "$work/run1.txt" "$work/run2.txt" || fail "two replays gave different screens"
  cmp -s "$work/run1.hash" "$work/run2.hash" || fail "two replays gave different states"
  { sha256sum < "$work/run1.csv" | cut -d' ' -f1 | sed 's/^/csv /'
    sha256sum < "$work/run1.txt" | cut -d' ' -f1 | sed 's/^/screen /'
    cat "$work/run1.hash"; } > "$work/now.sha256"
  if [ "${ML_UPDATE_GOLDEN:-0}" = 1 ]; then
    cp "$work/now.sha256" "$golden/gust-practice.sha256"
    cp "$work/run1.txt" "$golden/gust-practice.screen.txt"
    echo "golden refreshed: $golden/gust-practice.sha256"
  fi
  if ! cmp -s "$work/now.sha256" "$golden/gust-practice.sha256"; then
    diff "$golden/gust-practice.sha256" "$work/now.sha256" >&2
    diff "$golden/gust-practice.screen.txt" "$work/run1.txt" >&2
    fail "replay differs from the golden (refresh: ML_UPDATE_GOLDEN=1 bash tests/tui/replay.sh BIN golden)"
  fi
  ;;
bad_scripts)
  # a script the parser let through would replay a flight nobody asked for
  printf '1.0 Up\n2.0 Sideways\n' > "$work/k1"
  run "$bin" replay gust-practice --keys "$work/k1"; expect_rc 2; expect_err "$work/k1:2:"
  expect_err "Sideways"
  printf '# c\n2.0 Up\n1.0 Down\n' > "$work/k2"
  run "$bin" replay gust-practice --keys "$work/k2"; expect_rc 2; expect_err "$work/k2:3: time"
  printf '1.0 Up x0\n' > "$work/k3"
  run "$bin" replay gust-practice --keys "$work/k3"; expect_rc 2; expect_err "$work/k3:1: count"
  printf '1.0 Up xlots\n' > "$work/k4"
  run "$bin" replay gust-practice --keys "$work/k4"; expect_rc 2; expect_err "$work/k4:1: count"
  printf 'soon Up\n' > "$work/k5"
  run "$bin" replay gust-practice --keys "$work/k5"; expect_rc 2; expect_err "$work/k5:1: time"
  [ -e "$work/out.csv" ] && fail "a CSV was written for a bad script"
  # the bad-key message points at fly --help, which must list the keys
  run "$bin" replay gust-practice --keys "$work/k1"; expect_err "microlift fly --help"
  run "$bin" fly --help; expect_rc 0
  for k in Down Up Left Right Space Enter Esc '+ =' 'h ?' mouse; do
    echo "$out" | grep -qE -- "^  $(printf '%s' "$k" | sed 's/[+?]/\\&/g') +[a-z]" || fail "fly --help lacks the key '$k'"
  done
  # a UTF-8 byte-order mark at the start is skipped, as editors write it; an unprintable
  # byte elsewhere is named in the message, not shown as nothing
  printf '\357\273\2771.0 Up\n' > "$work/k6"
  run "$bin" replay gust-practice --keys "$work/k6" --duration 1.5; expect_rc 0
  printf '1.0 Up\n\357\273\2772.0 Up\n' > "$work/k7"
  run "$bin" replay gust-practice --keys "$work/k7"; expect_rc 2; expect_err "$work/k7:2: time"
  expect_err '\xef\xbb\xbf2.0'
  printf '1.0 \001Up\n' > "$work/k8"
  run "$bin" replay gust-practice --keys "$work/k8"; expect_rc 2; expect_err '\x01Up'
  ;;
usage)
  run "$bin" replay gust-practice; expect_rc 2; expect_err "--keys"
  run "$bin" replay gust-practice --keys "$work/none"; expect_rc 2; expect_err "$work/none"
  printf '1 q\n' > "$work/k"
  run "$bin" replay gust-practice --keys "$work/k" --screen-size 80; expect_rc 2
  expect_err "--screen-size"
  run "$bin" replay no-such-scenario --keys "$work/k"; expect_rc 2
  run "$bin" replay gust-practice --keys "$work/k" --every 0.0033; expect_rc 2; expect_err "--every"
  run "$bin" replay gust-practice --keys "$work/k" --screen "$work/s.txt" --screen-size 60x20
  expect_rc 0; grep -q "too small" "$work/s.txt" || fail "60x20 screen lacks the too-small message"
  # --csv - : the trajectory on standard output (header and a row every 0.05 s), the
  # summary on standard error
  printf '0.5 Down\n' > "$work/k1s"
  run "$bin" replay calm-glide --keys "$work/k1s" --duration 1 --csv -; expect_rc 0
  [ "$(echo "$out" | wc -l)" -eq 23 ] || fail "--csv - gave $(echo "$out" | wc -l) lines, not 23"
  echo "$out" | sed -n 2p | grep -q "^t_s," || fail "--csv - lacks the header"
  [ -e ./- ] && fail "--csv - wrote a file named -"
  run "$bin" fly --csv -; expect_rc 2; expect_err "--csv -"
  run "$bin" replay --help; expect_rc 0; echo "$out" | grep -q -- "--keys FILE" || fail "no help"
  # every option's description starts in the same column (the shared --frames lines too)
  cols=$(echo "$out" | grep -E '^  --' | awk '{ match($0, /^  --[^ ]+( [^ ]+)? +/); print RLENGTH }' | sort -u)
  [ "$(echo "$cols" | wc -l)" -eq 1 ] || fail "replay --help options in columns $(echo $cols)"
  echo "$out" | grep -q "microlift-SCENARIO-N.csv" || fail "replay --help does not say where R records"
  # outputs are checked before the flight: a bad --csv or --screen folder fails at once,
  # exit 2 naming the path, with no summary of a flight that was not flown
  printf '1 Up\n' > "$work/k"
  for opt in --csv --screen; do
    run "$bin" replay gust-practice --keys "$work/k" $opt /nonexistdir/x.out
    expect_rc 2; expect_err "$opt /nonexistdir/x.out: cannot write"
    echo "$err" | grep -q "t = " && fail "$opt: a summary of a flight not flown: $err"
  done
  # without --csv, R records into the current directory and says so
  printf '1 R\n' > "$work/k1r"
  abs_bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
  (cd "$work" && "$abs_bin" replay gust-practice --keys "$work/k1r" --duration 2 >/dev/null 2>"$work/err_r")
  grep -q "recorded ./microlift-gust-practice-1.csv" "$work/err_r" || fail "R: $(cat "$work/err_r")"
  [ -s "$work/microlift-gust-practice-1.csv" ] || fail "R wrote no CSV in the current directory"
  # a ghost law optimized for another scenario is flown, with a warning naming both
  printf '# microlift optimize paper-case2, run M (M33 = 1 kg): ok\nt_s,de_deg,da_deg,dr_deg\n0,1,0,0\n' > "$work/law.csv"
  run "$bin" replay calm-glide --keys "$work/k" --duration 2 --ghost "$work/law.csv"; expect_rc 0
  expect_err "optimized for paper-case2, not calm-glide"
  run "$bin" replay paper-case2 --keys "$work/k" --duration 2 --ghost "$work/law.csv"; expect_rc 0
  echo "$err" | grep -q "warning" && fail "a warning for a law of its own scenario: $err"
  run "$bin" fly --help; expect_rc 0; echo "$out" | grep -q -- "--ghost FILE" || fail "no help"
  ;;
lessons)
  # microlift lessons lists every lesson in order with its pass mark; a results file that
  # does not read back is named with its line and left as it is
  export XDG_DATA_HOME="$work/xdg"
  run "$bin" lessons; expect_rc 0
  for k in 1 2 3 4 5 6 7; do echo "$out" | grep -q "^$k\. lesson-$k-" || fail "lessons lacks lesson $k: $out"; done
  [ "$(echo "$out" | grep -c 'not flown yet')" -eq 7 ] || fail "a result before any flight: $out"
  mkdir -p "$XDG_DATA_HOME/microlift"
  printf '# microlift lesson results 1\nlesson-2-crossing 0.2 1 3\n' > "$XDG_DATA_HOME/microlift/lessons.txt"
  run "$bin" lessons; expect_rc 0
  echo "$out" | grep -q "best: +0.2 m/s in 3 flights: PASSED" || fail "the stored best is not shown: $out"
  printf '# microlift lesson results 1\nlesson-2-crossing 0.2 1 3\ngarbage here\n' > "$XDG_DATA_HOME/microlift/lessons.txt"
  cp "$XDG_DATA_HOME/microlift/lessons.txt" "$work/before"
  run "$bin" lessons; expect_rc 0; expect_err "lessons.txt:3: not a lesson results line"
  cmp -s "$work/before" "$XDG_DATA_HOME/microlift/lessons.txt" || fail "the corrupt file changed"
  # a line longer than any buffer is one line: padded past 512 bytes, its tail is no second
  # result (a failure means the tail of one line is read as a line of its own)
  { printf '# microlift lesson results 1\nlesson-1-crossing 0.2 1 3'
    printf '%600s' ''; printf 'lesson-2-square 0.5 1 2\n'; } > "$XDG_DATA_HOME/microlift/lessons.txt"
  run "$bin" lessons; expect_rc 0; expect_err "lessons.txt:2: not a lesson results line"
  echo "$out" | grep -q "best: +0.5" && fail "the tail of a long line was read as a result: $out"
  # a version 2 file: a best with its practice flights; a void-free fail is "not passed yet"
  printf '# microlift lesson results 2\nlesson-2-crossing 0.05 0 2 3 0123456789abcdef\n' > "$XDG_DATA_HOME/microlift/lessons.txt"
  run "$bin" lessons; expect_rc 0
  echo "$out" | grep -q "best: +0.05 m/s in 2 flights: not passed yet" || fail "a fail shown otherwise: $out"
  echo "$out" | grep -q "and 3 practice flights" || fail "the practice flights are not shown: $out"
  # --set lesson.KEY is checked by every command that reads the scenario, like every key:
  # a failure means a typo flew a lesson nobody asked for, or its mark silently unchanged
  for set in lesson.pass=banana lesson.banana=1 lesson.from_s=-3 lesson.measure=foo lesson.order=x; do
    for c in "replay lesson-2-crossing --keys /dev/null" "sim lesson-2-crossing" "modes lesson-2-crossing"; do
      run "$bin" $c --set "$set"; expect_rc 2; expect_err "--set $set:"
    done
  done
  run "$bin" sim calm-glide --set "lesson.pass=>= 1"; expect_rc 2
  expect_err "--set lesson.pass=>= 1: builtin:calm-glide has no [lesson] to change"
  # a lesson's replay reports its measure and verdict; hands-off fails lesson 2
  printf '0 Enter\n' > "$work/k"
  run "$bin" replay lesson-2-crossing --keys "$work/k"; expect_rc 0
  expect_err "lesson 2 (Cross the lines): peak microlift vario"; expect_err "not passed"
  ;;
no_terminal)
  run "$bin" fly gust-practice < /dev/null; expect_rc 2; expect_err "replay"
  ;;
stop_reasons)
  # a replay that stops short says why: paused or quit when the script ended (it printed
  # "t = 1.00 s:" with no reason); one flown to its end says that; a start above the
  # airframe's 80 m/s breaks it at the first step: a run-time failure with its message (exit 1)
  printf '1 Space\n' > "$work/pause"
  run "$bin" replay calm-glide --keys "$work/pause"; expect_rc 0
  expect_err "calm-glide: t = 1.00 s (paused when the key script ended)"
  printf '1 q\n' > "$work/quit"
  run "$bin" replay calm-glide --keys "$work/quit"; expect_rc 0
  expect_err "calm-glide: t = 1.00 s (quit by the key script)"
  run "$bin" replay calm-glide --keys /dev/null --duration 2; expect_rc 0
  expect_err "calm-glide: t = 2.00 s (end of scenario)"
  run "$bin" replay calm-glide --keys /dev/null --set initial.V_mps=90; expect_rc 1
  expect_err "(airframe overspeed)"; expect_err "microlift replay: builtin:calm-glide: airframe overspeed at t = "
  echo "$err" | grep -qiE "nan|inf" && fail "a start above the polar printed a non-number: $err"
  ;;
*)
  fail "unknown case $case_name"
  ;;
esac
echo "ok $case_name"
