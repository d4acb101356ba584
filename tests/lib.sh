# tests/lib.sh: what the shell tests share. Source it after setting nothing; it makes a
# scratch folder $work (removed on exit) and defines:
#   fail MSG          print FAIL: MSG and exit 1
#   run CMD...        run CMD, setting $rc, $out (stdout) and $err (stderr)
#   expect_rc N       the last run exited N
#   expect_err REGEX  the last run's stderr matches REGEX
#   refused FILE TEXT REGEX CMD...  write TEXT (a printf format) to FILE, run CMD: exit 2,
#                     its stderr matching REGEX (bad input named as such)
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
refused() {
  local file=$1 text=$2 want=$3
  shift 3
  printf "$text" >"$file"
  run "$@"
  expect_rc 2
  expect_err "$want"
}
csv_column() {
  local vals
  vals=$(awk -F, -v want="$2" '/^#/ { next }
    !c { for (i = 1; i <= NF; i++) if ($i == want) c = i; if (!c) exit 3; next }
    { print $c }' "$1") || fail "$1 has no column $2"
  [ -n "$vals" ] || fail "$1 has no data rows"
  echo "$vals"
}
