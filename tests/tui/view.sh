#!/bin/bash
# view.sh BIN CASE: the out-the-window view (key v) in a real terminal (tmux, so symbols
# mode; the plain and the sanitized build), read back with capture-pane -e and the cells' background colours classified as sky
# (blue above red) or ground. Each case has its own tmux server, killed at the end; every wait
# polls with a generous timeout (loaded machines).
#   level      level flight: sky cells above ground cells, the horizon level
#   bank       rolled into a bank, the horizon tilts (the ground higher on the lower wing)
#   modes      v cycles panel / full (HUD: V, h, vario, ML vario, C_Lm) / off (the map is
#              back), V switches cockpit / chase
#   resize     the terminal resized while the view is on: the view follows the new size
#   no_osmesa  without OSMesa, v says what to install and the flight goes on without the view
set -u
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
case_name=$2
sock="mlview-$case_name-$$"
san=$(mktemp -d)
trap 'tmux -L "$sock" kill-server 2>/dev/null; rm -rf "$san" "${TMUX_TMPDIR:-/tmp}/tmux-$(id -u)/$sock"' EXIT
here=$(cd "$(dirname "$0")" && pwd)
. "$here/tmux_lib.sh"
# (the HUD's "ML vario" follows its vario's m/s: "m/s +ML vario" is the HUD, not the
# microlift panel's line of the same name)
# TERM=tmux-256color (no back-colour erase): curses writes the view's coloured blanks as
# cells rather than erasing runs of them, so that capture-pane -N reads their colours back
# A sanitized binary (the ASan build's tests) writes its reports to files in $san rather than
# to the pane, which closes with the program; the end of every case looks for them. The leak
# checker is told of the libraries that keep their allocations to the end by design (ncurses,
# OSMesa: tests/tui/lsan.supp). An unsanitized binary ignores these variables.
start() { # start W H [ENV...]: the flight in a WxH terminal (256 colours, UTF-8)
  local w=$1 h=$2
  shift 2
  local sanenv="ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}:log_path=$san/asan UBSAN_OPTIONS=print_stacktrace=1:log_path=$san/ubsan LSAN_OPTIONS=suppressions=$here/lsan.supp:print_suppressions=0"
  tmux -L "$sock" -f /dev/null new-session -d -x "$w" -y "$h" \
    "env TERM=tmux-256color LANG=C.UTF-8 $sanenv $* '$bin' fly gust-practice" || fail "tmux did not start"
  wait_for "ATTITUDE" 60 || fail "no instruments"
}
# cells X0 Y0 W H: the view's cells as rows of S (sky), G (ground) or . (neither), from the
# 256-colour backgrounds tmux reports (SGR state carries over cells and lines)
cells() {
  tmux -L "$sock" capture-pane -e -p -N | python3 -c '
import re, sys
x0, y0, w, h = map(int, sys.argv[1:5])
def rgb(n):
    if n < 16:
        return [(0,0,0),(205,0,0),(0,205,0),(205,205,0),(0,0,238),(205,0,205),(0,205,205),(229,229,229),
                (127,127,127),(255,0,0),(0,255,0),(255,255,0),(92,92,255),(255,0,255),(0,255,255),(255,255,255)][n]
    if n < 232:
        n -= 16; l = [0, 95, 135, 175, 215, 255]; return (l[n // 36], l[(n // 6) % 6], l[n % 6])
    v = 8 + 10 * (n - 232); return (v, v, v)
bg = None
out = []
for line in sys.stdin.read().split("\n"):
    row, i = [], 0
    while i < len(line):
        m = re.match(r"\x1b\[([0-9;:]*)m", line[i:])
        if m:
            ps = [int(p) if p else 0 for p in re.split("[;:]", m.group(1))] if m.group(1) else [0]
            k = 0
            while k < len(ps):
                if ps[k] == 0 or ps[k] == 49: bg = None
                elif ps[k] == 48 and k + 2 < len(ps) and ps[k + 1] == 5: bg = rgb(ps[k + 2]); k += 2
                elif 40 <= ps[k] <= 47: bg = rgb(ps[k] - 40)
                elif ps[k] == 38 and k + 2 < len(ps) and ps[k + 1] == 5: k += 2
                k += 1
            i += m.end(); continue
        row.append(bg); i += 1
    out.append(row)
for y in range(y0, y0 + h):
    s = ""
    for x in range(x0, x0 + w):
        c = out[y][x] if y < len(out) and x < len(out[y]) else None
        if c is None: s += "."
        elif c[2] > c[0] + 25 and c[2] > 120: s += "S"
        elif (c[2] <= c[0] + 10 or c[2] <= c[1]) and sum(c) < 600: s += "G"
        else: s += "."
    print(s)
' "$@"
}
# horizon COLUMN: the first row (from the top) of the ground in that column of cells()
horizon() { awk -v c="$1" '{ if (substr($0, c + 1, 1) == "G") { print NR - 1; exit } } END { if (NR) print NR }' | head -1; }

case $case_name in
level)
  # full screen on a 100x40 terminal: the view is rows 1..38, all 100 columns
  start 100 40
  tmux -L "$sock" send-keys v v
  wait_for "m/s +ML vario" || fail "no HUD in full screen"
  sleep 1
  c=$(cells 0 1 100 38)
  top=$(echo "$c" | head -3 | tr -cd S | wc -c)
  bottom=$(echo "$c" | tail -3 | tr -cd G | wc -c)
  [ "$top" -ge 280 ] || fail "the top of the view is not sky ($top of 300 cells): $(echo "$c" | head -3)"
  [ "$bottom" -ge 280 ] || fail "the bottom of the view is not ground ($bottom of 300 cells)"
  hl=$(echo "$c" | horizon 5); hr=$(echo "$c" | horizon 94)
  [ "$hl" -gt 3 ] && [ "$hl" -lt 35 ] || fail "no horizon in the view (row $hl)"
  [ $((hl - hr)) -le 2 ] && [ $((hr - hl)) -le 2 ] || fail "the horizon is not level in level flight: rows $hl, $hr"
  ;;
bank)
  # a roll to the left; paused once the attitude panel (panel mode shows it) reads a bank of
  # 12..45 deg either way. The horizon must then be higher on the side of the lower wing:
  # banked left (the panel's L) the ground starts higher on the left than on the right.
  start 120 40
  tmux -L "$sock" send-keys v
  wait_for "VIEW cockpit" || fail "no view panel"
  tmux -L "$sock" send-keys Left Left Left
  deadline=$((SECONDS + 40)); bank=0; ok=0
  while [ $SECONDS -lt $deadline ]; do
    a=$(pane | grep -oE "bank +[0-9]+[LR]" | head -1 | grep -oE -- "[0-9]+")
    if [ "${a:-0}" -ge 12 ] && [ "${a:-0}" -le 45 ]; then
      tmux -L "$sock" send-keys Space # paused: the picture holds still for the capture
      ok=1
      break
    fi
    sleep 0.1
  done
  [ $ok = 1 ] || fail "the glider did not bank (bank ${a:-?})"
  wait_for "PAUSED" || fail "no pause"
  sleep 0.5
  bank=$(pane | grep -oE "bank +[0-9]+[LR]" | head -1 | grep -oE -- "[0-9]+[LR]") # 12L: left
  # the panel is the box between the attitude and microlift columns: x 28..91, y 2..35
  c=$(cells 28 2 64 34)
  hl=$(echo "$c" | horizon 2); hr=$(echo "$c" | horizon 61)
  case $bank in *L) tilt=$((hr - hl)) ;; *) tilt=$((hl - hr)) ;; esac
  [ "$tilt" -ge 4 ] || fail "banked $bank deg, the horizon does not tilt that way: rows $hl (left) $hr (right)"
  ;;
modes)
  start 120 40
  tmux -L "$sock" send-keys v
  wait_for "VIEW cockpit" || fail "v: no view panel"
  pane | grep -q "ATTITUDE" || fail "panel mode hid the instruments"
  pane | grep -q "MAP" && fail "panel mode still draws the map"
  tmux -L "$sock" send-keys V
  wait_for "VIEW chase" || fail "V: no chase camera"
  tmux -L "$sock" send-keys v
  wait_for "m/s +ML vario" || fail "v again: no full-screen HUD"
  pane | grep -qE "V +[0-9.]+ m/s +h +[0-9.]+ m +vario +[-+][0-9.]+ m/s +ML vario +[-+][0-9.]+ m/s +C_Lm +[-+][0-9.]+" \
    || fail "the HUD does not read V, h, vario, ML vario, C_Lm: $(pane | tail -1)"
  pane | grep -q "ATTITUDE" && fail "full screen still draws the instruments"
  c=$(cells 0 1 120 38)
  [ "$(echo "$c" | tr -cd SG | wc -c)" -ge 3000 ] || fail "full screen: the view does not fill the screen"
  tmux -L "$sock" send-keys v
  wait_for "MAP" || fail "v a third time: the map is not back"
  sleep 0.5
  c=$(cells 28 2 64 20)
  [ "$(echo "$c" | tr -cd S | wc -c)" -le 20 ] || fail "view off: sky cells left on the map"
  ;;
resize)
  start 120 40
  tmux -L "$sock" send-keys v v
  wait_for "m/s +ML vario" || fail "no full-screen view"
  tmux -L "$sock" resize-window -x 90 -y 30
  sleep 1.5
  pane | tail -1 | grep -q "ML vario" || fail "after the resize the HUD is not on the last line"
  c=$(cells 0 1 90 28)
  [ "$(echo "$c" | tr -cd SG | wc -c)" -ge 2000 ] || fail "after the resize the view does not fill 90x28"
  tmux -L "$sock" resize-window -x 130 -y 45
  sleep 1.5
  c=$(cells 0 1 130 43)
  [ "$(echo "$c" | tr -cd SG | wc -c)" -ge 4500 ] || fail "after growing, the view does not fill 130x43"
  ;;
no_osmesa)
  start 100 30 ML_OSMESA_LIBRARY=libOSMesa-not-installed.so.8
  tmux -L "$sock" send-keys v
  wait_for "the view needs OSMesa: install libosmesa6" || fail "no message saying what to install"
  pane | grep -q "MAP" || fail "the map is gone"
  t1=$(pane | grep -oE "t +[0-9.]+ / 300" | grep -oE "[0-9.]+" | head -1)
  sleep 1.5
  t2=$(pane | grep -oE "t +[0-9.]+ / 300" | grep -oE "[0-9.]+" | head -1)
  awk -v a="$t1" -v b="$t2" 'BEGIN { exit !(b > a + 0.5) }' || fail "the flight stopped ($t1 -> $t2)"
  ;;
*)
  fail "unknown case"
  ;;
esac
# quit, and wait for the program to end (its pane closes with it): then any sanitizer report
# is complete
tmux -L "$sock" send-keys q
deadline=$((SECONDS + 60))
while [ $SECONDS -lt $deadline ] && tmux -L "$sock" has-session 2>/dev/null; do sleep 0.2; done
tmux -L "$sock" has-session 2>/dev/null && fail "q did not end the flight"
if ls "$san"/* >/dev/null 2>&1; then
  echo "FAIL $case_name: the sanitizers reported:" >&2
  cat "$san"/* >&2
  exit 1
fi
exit 0
