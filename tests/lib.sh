# tests/lib.sh: what the shell tests share. Source it after setting nothing; it makes a
# scratch folder $work (removed on exit) and defines:
#   fail MSG          print FAIL: MSG and exit 1
#   run CMD...        run CMD, setting $rc, $out (stdout) and $err (stderr)
#   expect_rc N       the last run exited N
#   expect_err REGEX  the last run's stderr matches REGEX
#   csv_column FILE NAME  the values of the trajectory CSV column NAME, one a line (found by
#                     its name in the header row, after the # comment lines); fails the test
#                     if FILE has no such column or no data row
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
run() {
  "$@" >"$work/out" 2>"$work/err"
  rc=$?
  out=$(cat "$work/out")
  err=$(cat "$work/err")
}
expect_rc() { [ "$rc" -eq "$1" ] || fail "expected exit $1, got $rc: $err"; }
expect_err() { grep -qE -- "$1" "$work/err" || fail "stderr does not match /$1/: $err"; }
csv_column() {
  local vals
  vals=$(awk -F, -v want="$2" '/^#/ { next }
    !c { for (i = 1; i <= NF; i++) if ($i == want) c = i; if (!c) exit 3; next }
    { print $c }' "$1") || fail "$1 has no column $2"
  [ -n "$vals" ] || fail "$1 has no data rows"
  echo "$vals"
}
