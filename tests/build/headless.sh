#!/usr/bin/env bash
# headless.sh SRC OUT FULL_BIN: configure and build microlift in OUT with ML_WITH_TUI,
# ML_WITH_RENDER and ML_WITH_PLOT off, then check that no front end is linked, that the
# headless commands run, and that `lessons` and a lesson's verdict work and agree with the
# full build's. A failure: a front-end type or call reached the library or the headless
# commands, or the lessons depend on the terminal.
. "$(dirname "$0")/../lib.sh"
src=$1 out=$2 full=$3
cmake -S "$src" -B "$out" -DML_WITH_TUI=OFF -DML_WITH_RENDER=OFF -DML_WITH_PLOT=OFF \
  -DML_WERROR=ON -DML_LTO=OFF >"$work/configure.log" 2>&1 ||
  fail "configure: $(tail -20 "$work/configure.log")"
cmake --build "$out" --target microlift -j2 >"$work/build.log" 2>&1 ||
  fail "build: $(grep -E 'error|warning' "$work/build.log" | head -20)"
bin=$out/src/app/microlift
libs=$(ldd "$bin")
for lib in ncurses chafa OSMesa png plplot; do
  echo "$libs" | grep -qi "$lib" && fail "$lib is linked into the headless build"
done
run "$bin" --help; expect_rc 0
echo "$out" | grep -qE "^  fly " && fail "fly is listed without the TUI"
echo "$out" | grep -qE "^  lessons " || fail "lessons is not listed: $out"
# the lessons, in course order, with their pass marks: as the full build lists them
export XDG_DATA_HOME=$work/data
run "$bin" lessons; expect_rc 0
n=$(echo "$out" | grep -cE '^[0-9]+\. lesson-')
[ "$n" -ge 6 ] || fail "lessons lists $n lessons: $out"
headless_list=$out
run "$full" lessons; expect_rc 0
[ "$out" = "$headless_list" ] || fail "lessons differ from the full build's"
# a lesson flown headless has its verdict, the same to the digit in both builds
for lesson in lesson-3-square lesson-6-ghost-case2; do
  run "$bin" sim "$lesson" --duration 30; expect_rc 0
  verdict=$(echo "$out" | grep -E '^  lesson [0-9]+ \(')
  [ -n "$verdict" ] || fail "$lesson: no lesson verdict: $out"
  run "$full" sim "$lesson" --duration 30; expect_rc 0
  [ "$(echo "$out" | grep -E '^  lesson [0-9]+ \(')" = "$verdict" ] ||
    fail "$lesson: the verdicts differ: $verdict"
done
run "$bin" trim --V 20; expect_rc 0
echo "headless build: lessons and verdicts as in the full build"
