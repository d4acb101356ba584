#!/bin/bash
# xterm.sh BIN CASE: the out-the-window view as terminal graphics in a real terminal: sixel
# in xterm (-ti vt340, which draws sixel), kitty's graphics protocol in kitty (the kitty_
# cases: the same checks with --view kitty), on a virtual X server (Xvfb), keys typed through
# the X test extension (xdotool, as a keyboard's), the screen read back from window dumps
# (xwd, classified by xwd.py). Exit status 77 (ctest: skipped) where Xvfb, the terminal,
# xdotool or xwd is missing, the X server does not start, or kitty cannot open its window
# (it needs OpenGL 3.3: Mesa's software renderer, llvmpipe, gives it under Xvfb). Each case
# has its own X server, stopped at the end; every wait polls with a generous timeout (loaded
# machines). ML_XTERM_SHOTS=DIR keeps the screenshots there as PNG files, to look at.
#   sixel_keys, kitty_keys
#                 after v turns the graphics view on, keys are still taken: v again (full
#                 screen), Space (pause: the screen holds still), V (the chase camera: the
#                 picture changes, and V again brings the cockpit's back), Space (it runs
#                 again), v (view off: the map is back), q (exit status 0, the terminal closes)
#   hangup, kitty_hangup
#                 the terminal's window is killed while a lesson's second flight flies in the
#                 graphics view:
#                 the program ends within seconds with status 129 (SIGHUP), the first
#                 flight's lesson result is in the lesson store and the second flight's
#                 recording is complete, no temporary file left
#   hangup_no_signal, kitty_hangup_no_signal  the same with the program in a session of its own (setsid), where
#                 no SIGHUP reaches it: its terminal's input hanging up ends it the same way
# (Before the fix, the loop took keys only while waiting for the next frame, which a sixel
# frame, slower than the frame period, never left: no key was handled, and a closed xterm
# left the program running, drawing into nothing.)
set -u
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
case_name=$2
here=$(cd "$(dirname "$0")" && pwd)
terminal=xterm view=sixel body=$case_name
case $case_name in kitty_*) terminal=kitty view=kitty body=${case_name#kitty_} ;; esac
[ "$body" = sixel_keys ] && body=keys
for p in Xvfb $terminal xdotool xwd python3; do
  command -v $p >/dev/null || { echo "SKIP $case_name: $p is not installed (scripts/install-deps.sh)"; exit 77; }
done
work=$(mktemp -d)
xpid=""
cleanup() {
  if [ -n "${prog:-}" ] && kill -0 "$prog" 2>/dev/null; then
    kill "$prog"
    for _ in $(seq 1 100); do kill -0 "$prog" 2>/dev/null || break; sleep 0.1; done
  fi
  [ -n "${term_pid:-}" ] && kill -0 "$term_pid" 2>/dev/null && kill "$term_pid"
  [ -n "$xpid" ] && kill "$xpid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL $case_name: $*" >&2
  [ -s "$work/err" ] && { echo "--- the program's stderr:" >&2; cat "$work/err" >&2; }
  [ -n "${ML_XTERM_SHOTS:-}" ] && echo "screenshots in $ML_XTERM_SHOTS" >&2
  exit 1
}
# the X server on a free display (it writes the number once it takes connections), kept
# as it is when a client leaves (-noreset: a server that resets refuses connections a while)
Xvfb -displayfd 3 -noreset -screen 0 1280x1024x24 -nolisten tcp 3>"$work/display" 2>"$work/xvfb.log" &
xpid=$!
for _ in $(seq 1 100); do [ -s "$work/display" ] && break; kill -0 $xpid 2>/dev/null || break; sleep 0.1; done
[ -s "$work/display" ] || { echo "SKIP $case_name: Xvfb did not start: $(tail -1 "$work/xvfb.log")"; exit 77; }
export DISPLAY=:$(cat "$work/display")
# and a client reaches it before the terminal tries (once, under ASan on a loaded machine,
# xterm could not open the display just after the number was written)
for _ in $(seq 1 100); do
  xdotool getdisplaygeometry >/dev/null 2>&1 && break
  kill -0 $xpid 2>/dev/null || break
  sleep 0.1
done
xdotool getdisplaygeometry >/dev/null 2>&1 ||
  { echo "SKIP $case_name: Xvfb on $DISPLAY takes no client: $(tail -2 "$work/xvfb.log")"; exit 77; }
COLS=120 ROWS=40
san="ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}:log_path=$work/asan UBSAN_OPTIONS=print_stacktrace=1:log_path=$work/ubsan LSAN_OPTIONS=suppressions=$here/lsan.supp:print_suppressions=0"
shots=${ML_XTERM_SHOTS:-}
[ -n "$shots" ] && mkdir -p "$shots"
n_shot=0
# open_terminal ARGS...: the terminal running ARGS, COLS x ROWS cells of a 10-point font, black on
# white, in the background (its own output to $work/term.log); xterm: no internal border;
# kitty: no padding, no configuration but these options, OpenGL from Mesa's software renderer
# (Xvfb has no other), configuration and cache folders of its own; sets term_pid
open_terminal() {
  if [ $terminal = xterm ]; then
    xterm -ti vt340 -b 0 -geometry ${COLS}x$ROWS -fa Monospace -fs 10 -e "$@" 2>"$work/term.log" &
  else
    XDG_CONFIG_HOME="$work/cfg" XDG_CACHE_HOME="$work/cache" LIBGL_ALWAYS_SOFTWARE=1 \
      kitty --config NONE --class mlkitty -o linux_display_server=x11 -o remember_window_size=no \
      -o initial_window_width=${COLS}c -o initial_window_height=${ROWS}c -o font_size=10 \
      -o "font_family=DejaVu Sans Mono" -o window_padding_width=0 -o placement_strategy=top-left \
      -o background=white -o foreground=black -o shell_integration=disabled \
      -o confirm_os_window_close=0 -o enable_audio_bell=no "$@" >"$work/term.log" 2>&1 &
  fi
  term_pid=$!
}
# start [setsid] ARGS...: the terminal running the flight with ARGS and --view as the terminal
# draws; its stderr to $work/err, its exit status to $work/rc (the shell around it ignores
# SIGHUP so as to write it); sets term_pid, win (the terminal's text window) and prog (the
# flight's PID)
start() {
  local pre="" term_name=xterm-256color
  [ "$1" = setsid ] && { pre="setsid -w"; shift; }
  [ $terminal = kitty ] && term_name=xterm-kitty
  cat >"$work/run.sh" <<EOF
trap '' HUP
echo \$\$ > '$work/sh.pid'
env TERM=$term_name LANG=C.UTF-8 XDG_DATA_HOME='$work/xdg' $san $pre '$bin' fly "\$@" --view $view 2>'$work/err'
echo \$? > '$work/rc'
EOF
  open_terminal bash "$work/run.sh" "$@"
  win=""
  for _ in $(seq 1 600); do # kitty takes seconds to start on the software renderer
    if [ $terminal = xterm ]; then
      win=$(xdotool search --pid $term_pid --class xterm 2>/dev/null | head -1)
    else # kitty's mapped window (it makes an unmapped one first)
      win=$(xdotool search --onlyvisible --pid $term_pid --class mlkitty 2>/dev/null | head -1)
    fi
    [ -n "$win" ] && [ -s "$work/sh.pid" ] && break
    kill -0 $term_pid 2>/dev/null || break
    sleep 0.1
  done
  if [ -z "$win" ] && [ $terminal = kitty ] && ! kill -0 $term_pid 2>/dev/null; then
    echo "SKIP $case_name: kitty cannot run here: $(tail -3 "$work/term.log")"
    exit 77
  fi
  [ -n "$win" ] || fail "no $terminal window: $(cat "$work/term.log")"
  prog=""
  for _ in $(seq 1 300); do
    prog=$(pgrep -P "$(cat "$work/sh.pid")" | head -1)
    [ -n "$prog" ] && break
    sleep 0.1
  done
  [ -n "$prog" ] || fail "the flight did not start"
  # the keyboard's focus on the terminal (no window manager here to give it)
  xdotool windowfocus --sync "$win" 2>/dev/null
}
# shot NAME: a dump of the terminal's window as $work/NAME.xwd (and a PNG in $shots)
shot() {
  xwd -id "$win" -nobdrs -silent >"$work/$1.xwd" 2>/dev/null || return 1
  n_shot=$((n_shot + 1))
  [ -n "$shots" ] && python3 "$here/xwd.py" png "$work/$1.xwd" "$shots/$case_name-$(printf %02d $n_shot)-$1.png"
  return 0
}
# fracs KIND NAME X0 Y0 X1 Y1 [...]: the fraction of KIND pixels (sky, ground, dark, white) in
# each of those cell rectangles of shot NAME, one a line
fracs() {
  local k=$1 name=$2
  shift 2
  python3 "$here/xwd.py" cells "$work/$name.xwd" $COLS $ROWS "$@" |
    awk -v k="$k" '{ for (i = 1; i < NF; i++) if ($i == k) print $(i + 1) }'
}
# until SECONDS NAME TEST...: shoot NAME until the shell test TEST... holds
until_shot() {
  local deadline=$((SECONDS + $1)) name=$2
  shift 2
  while [ $SECONDS -lt $deadline ]; do
    shot "$name" && "$@" && return 0
    sleep 0.3
  done
  return 1
}
ge() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a >= b) }'; }
key() { xdotool key --clearmodifiers "$@"; }
# the screen, in cells of 120 x 40 (the layout of tui_draw, as view.sh has it): the status bar
# on row 0; in panel mode the view is the box x 28..91, y 2..35 between the attitude (x 1..26)
# and microlift columns; full screen, rows 1..38 of every column
instruments_up() { ge "$(fracs dark s 0 0 $COLS 1)" 0.5; }
# in panel mode: sky in the top of the view box, none in its bottom, none over the attitude,
# and the terminal's background nowhere in the box (the picture is opaque: before, GL's
# alpha let it show through along the horizon, 1 % of the box)
view_panel() {
  fracs sky s 30 3 90 10 30 28 90 35 1 3 26 10 >"$work/f"
  fracs white s 28 2 92 36 >>"$work/f"
  awk 'NR == 1 { ok = $1 >= 0.8 } NR == 2 || NR == 3 { ok = ok && $1 < 0.05 } NR == 4 { ok = ok && $1 < 0.0005 }
       END { exit !ok }' "$work/f"
}
view_full() { fracs sky s 1 3 26 10 30 3 90 10 | awk '$1 < 0.8 { bad = 1 } END { exit bad }'; }
view_off() { ! ge "$(fracs sky s 1 2 119 38)" 0.02; }
# differ A B [Y0 Y1]: the fraction of pixels that differ between shots A and B (the whole
# window, or rows Y0..Y1-1)
differ() { python3 "$here/xwd.py" diff "$work/$1.xwd" "$work/$2.xwd" $COLS $ROWS 0 "${3:-0}" $COLS "${4:-$ROWS}"; }
# moves: a shot within 30 s differs from this one (the flight runs: a sanitized build on a
# loaded machine may take seconds a frame); holds: two shots a second apart are the same
moves() { shot m1 && until_shot 30 m2 eval 'ge "$(differ m1 m2)" 0.0005'; }
holds() { shot h1 && sleep 1 && shot h2 && ! ge "$(differ h1 h2)" 0.0005; }
# ends SECONDS: the flight's process is gone within SECONDS
ends() {
  local deadline=$((SECONDS + $1))
  while [ $SECONDS -lt $deadline ]; do kill -0 "$prog" 2>/dev/null || return 0; sleep 0.1; done
  return 1
}
sanitizers_quiet() {
  if ls "$work"/asan* "$work"/ubsan* >/dev/null 2>&1; then
    echo "FAIL $case_name: the sanitizers reported:" >&2
    cat "$work"/asan* "$work"/ubsan* >&2
    exit 1
  fi
}

case $body in
keys)
  start gust-practice
  until_shot 60 s instruments_up || fail "no instruments on the screen"
  view_off || fail "sky on the screen before the view is on"
  key v
  until_shot 60 s view_panel || fail "v: no $view view in the panel (sky, sky, sky, white: $(tr '\n' ' ' <"$work/f"))"
  key v
  until_shot 30 s view_full || fail "v after the $view view came on: no full-screen view (the key was not taken)"
  moves || fail "the flight does not run (the screen holds still)"
  key space
  until_shot 30 s holds || fail "Space: the flight does not pause (the screen still moves)"
  cp "$work/h2.xwd" "$work/cockpit.xwd"
  key V
  until_shot 30 s eval 'ge "$(differ cockpit s 1 39)" 0.2' || fail "V: the picture did not change to the chase camera"
  holds || fail "paused in the chase camera, the screen moves"
  key V
  # the same picture as before, pixel for pixel but for a few (the sixel palette): nothing
  # of the chase picture left in it
  until_shot 30 s eval '! ge "$(differ cockpit s 1 39)" 0.002' ||
    fail "V again: not the cockpit's picture again ($(differ cockpit s 1 39) of the pixels differ)"
  key space
  moves || fail "Space again: the flight does not run on"
  key v
  until_shot 30 s view_off || fail "v a third time: the view is not off"
  key q
  ends 30 || fail "q: the flight did not end"
  for _ in $(seq 1 50); do [ -s "$work/rc" ] && break; sleep 0.1; done
  [ "$(cat "$work/rc" 2>/dev/null)" = 0 ] || fail "q: exit status $(cat "$work/rc" 2>/dev/null), expected 0"
  ;;
hangup | hangup_no_signal)
  pre=""
  [ $body = hangup_no_signal ] && pre=setsid
  # a lesson of 20 s a flight: the first flies to its end at x8, the second (in real time,
  # as a new flight starts) is flying when the window goes
  start $pre lesson-3-square --duration 20 --csv "$work/flight.csv"
  until_shot 60 s instruments_up || fail "no lesson on the screen"
  key c # any key flies the lesson
  key v
  until_shot 60 s view_panel || fail "v: no $view view"
  key plus plus plus
  # at its end the flight's result takes the place of the view
  until_shot 120 s view_off || fail "the first flight did not end"
  key r c
  for _ in $(seq 1 300); do [ -s "$work/flight.csv" ] && break; sleep 0.1; done
  [ -s "$work/flight.csv" ] || fail "no recording of the first flight after the restart"
  for _ in $(seq 1 300); do ls "$work"/flight-2.csv.tmp.* >/dev/null 2>&1 && break; sleep 0.1; done
  ls "$work"/flight-2.csv.tmp.* >/dev/null 2>&1 || fail "the second flight does not record"
  until_shot 60 s view_panel || fail "no $view view in the second flight"
  moves || fail "the second flight does not run"
  kill -0 "$prog" 2>/dev/null || fail "the flight ended before the window was killed"
  t0=$SECONDS
  xdotool windowkill "$win"
  ends 20 || fail "the $terminal is gone, the flight still runs after 20 s"
  echo "the flight ended $((SECONDS - t0)) s after its window was killed"
  for _ in $(seq 1 50); do [ -s "$work/rc" ] && break; sleep 0.1; done
  [ "$(cat "$work/rc" 2>/dev/null)" = 129 ] || fail "exit status $(cat "$work/rc" 2>/dev/null), expected 129 (SIGHUP)"
  ls "$work"/flight*.tmp.* >/dev/null 2>&1 && fail "a temporary file is left: $(ls "$work")"
  [ -s "$work/flight-2.csv" ] || fail "the second flight's recording is not there"
  tail -1 "$work/flight-2.csv" | grep -qE '^[-0-9.e+]+(,[-+0-9.eainfINF]+)+$' ||
    fail "the second flight's recording does not end in a whole row: $(tail -c 200 "$work/flight-2.csv")"
  grep -q "lesson-3-square" "$work/xdg/microlift/lessons.txt" 2>/dev/null ||
    fail "the first flight's lesson result is not in the lesson store"
  ;;
*)
  fail "unknown case"
  ;;
esac
sanitizers_quiet
exit 0
