#!/bin/bash
# check-function-length.sh [-n MAX] FILE_OR_DIR...: every C function longer than MAX lines
# (default 80), counted from the line of its opening brace to its closing brace, as
# "file:line: name: N lines (limit MAX)"; exit 1 when there is one, 0 when there is none,
# 2 on a usage error.
#
# No parser: the code is formatted by the committed .clang-format, so a function definition
# is a signature starting at column 0 whose last line ends in ") {" (or ") const {" never
# occurs in C), and its body ends at the first "}" at column 0 after it. An initializer
# ("... = {") or a type ("struct x {") ends in no ")" and is not counted; a one-line
# function has its closing brace on its signature's line.
set -u
max=80
if [ "${1:-}" = "-n" ]; then
  max=${2:-}
  shift 2 || exit 2
fi
case "$max" in '' | *[!0-9]*) echo "usage: $0 [-n MAX] FILE_OR_DIR..." >&2 && exit 2 ;; esac
[ $# -gt 0 ] || { echo "usage: $0 [-n MAX] FILE_OR_DIR..." >&2 && exit 2; }
files=$(find "$@" -type f \( -name '*.c' -o -name '*.h' \) | LC_ALL=C sort) || exit 2
[ -n "$files" ] || { echo "$0: no C files in $*" >&2 && exit 2; }
# shellcheck disable=SC2086 # the list is one path a line, none with blanks in this tree
awk -v max="$max" '
  FNR == 1 { sig = ""; body = 0 }
  body {
    if ($0 ~ /^}/) {
      n = FNR - start + 1
      if (n > max) { printf "%s:%d: %s: %d lines (limit %d)\n", FILENAME, from, name, n, max; bad++ }
      body = 0
    }
    next
  }
  sig == "" && /^[A-Za-z_]/ { sig = $0; start = FNR }
  sig == "" { next }
  sig != $0 { sig = sig " " $0 }
  /^[ \t]*$/ || /;[ \t]*$/ || /^#/ { sig = ""; next }
  /\)[ \t]*\{[ \t]*$/ {
    name = sig
    sub(/\(.*/, "", name)
    sub(/.*[ *]/, "", name)
    from = start
    start = FNR
    body = 1
    sig = ""
    next
  }
  /\{/ { sig = "" }
  END { exit bad ? 1 : 0 }
' $files
