#!/bin/bash
# function_length.sh CHECK: the function-length check (scripts/check-function-length.sh) on
# files made to measure, in the code's style: it must pass a function of 80 lines (brace to
# brace) and refuse one of 81, whatever its signature's shape, and must not take an
# initializer, a type or a one-line function for a function. A failure means the check of
# the tree (style.function_length) could pass a function over the limit, or refuse good code.
# shellcheck source=../lib.sh
. "$(dirname "$0")/../lib.sh"
check=$1

# fn FILE NAME N SIGNATURE...: a function whose lines from its opening brace to its closing
# brace are N (N - 2 statements between them, one of them a block and a string with braces)
fn() {
  local file=$1 name=$2 n=$3
  shift 3
  {
    printf '%s\n' "$@"
    printf '  int x = 0;\n  if (x) {\n    puts("}\\n{");\n  }\n'
    for ((i = 0; i < n - 6; i++)); do printf '  x += %d;\n' "$i"; done
    printf '}\n'
  } >>"$file"
}

ok=$work/ok.c
printf '/* a file of good functions */\nstatic const int k[] = {\n    1,\n    2,\n};\n' >"$ok"
printf 'typedef struct big {\n  int a;\n} big;\n' >>"$ok"
printf 'static int one(void) { return 1; }\n' >>"$ok"
fn "$ok" a 80 'static void a(void) {'
fn "$ok" b 80 'static int b(const char *long_name, int another_long_name, double yet_another,' \
  '             int more) {'
fn "$ok" c 3 'int c(void) {'
# 200 lines that are no function: an initializer of that length
{ printf 'static const int table[] = {\n'; for ((i = 0; i < 200; i++)); do printf '    %d,\n' "$i"; done; printf '};\n'; } >>"$ok"
run bash "$check" "$ok"
expect_rc 0
[ -z "$out" ] || fail "functions of 80 lines or fewer refused: $out"

# 81 lines: refused, by name and line, one signature on a line or on two
bad=$work/bad.c
cp "$ok" "$bad"
fn "$bad" d 81 'static void d(void) {'
run bash "$check" "$bad"
expect_rc 1
start=$(grep -n '^static void d(void) {' "$bad" | cut -d: -f1)
[ "$out" = "$bad:$start: d: 81 lines (limit 80)" ] || fail "an 81-line function not named: $out"
bad2=$work/bad2.c
fn "$bad2" e 81 'ml_status e(const char *long_name, int another_long_name, double yet_another,' \
  '            int more) {'
run bash "$check" "$bad2"
expect_rc 1
[ "$out" = "$bad2:1: e: 81 lines (limit 80)" ] || fail "a two-line signature hides its function: $out"

# a folder is searched, and -n sets the limit
mkdir -p "$work/tree/sub" && cp "$ok" "$work/tree/sub/x.c"
run bash "$check" -n 79 "$work/tree"
expect_rc 1
[ "$(echo "$out" | wc -l)" -eq 2 ] || fail "-n 79 should refuse a and b: $out"
run bash "$check" -n x "$ok"
expect_rc 2
echo "ok"
