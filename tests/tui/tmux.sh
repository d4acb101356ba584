#!/bin/bash
# tmux.sh BIN CASE: the real binary in a real pseudo-terminal (tmux), driven by send-keys and
# read back with capture-pane. Each case has its own tmux server (-L), killed at the end;
# every wait polls the pane with a generous timeout (no fixed sleeps), for loaded machines.
#   start_keys   it starts, and the instruments' numbers change as keys are sent
#   help         the help overlay opens and closes
#   quit         q quits, exit status 0, the terminal is restored (icanon, echo, icrnl)
#   too_small    a 60x20 terminal gets the too-small message; resized to 100x30, the panels
#   sigterm      SIGTERM ends it and restores the terminal
#   sigint       Ctrl-C (SIGINT) ends it and restores the terminal
#   mouse        xterm SGR mouse sequences (as a terminal sends them through tmux): a press
#                in the CONTROLS box and a drag move elevator and ailerons, which stay
#                after the release; a press outside the box does nothing
#   mouse_tmux_term  the same under TERM=tmux-256color (tmux's default)
#   lesson_kept_sighup, lesson_kept_sigterm, lesson_kept_pane_killed
#                a lesson flown to its end is in the results file at once (the result box
#                on the screen); a second flight stopped by SIGHUP, SIGTERM or the pane's
#                death (tmux kill-pane: the terminal hangs up) is kept too, as a flight
#   record_names_video  with --video and no --frames, R names the video it records to (and
#                the CSV), not a frames folder nothing is written to
#   lesson_copy_is_practice  a copy of a lesson with its mark moved to pass anything passes
#                on the screen, which says it is practice, and the results keep it as a
#                practice flight, not a pass; so does a flight with --set
set -u
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
case_name=$2
sock="mltui-$case_name-$$"
pidfile=$(mktemp)
trap 'tmux -L "$sock" kill-server 2>/dev/null; rm -f "$pidfile" "${TMUX_TMPDIR:-/tmp}/tmux-$(id -u)/$sock"' EXIT
. "$(dirname "$0")/tmux_lib.sh"
# a field of the screen: the first number after LABEL
field() { pane | grep -oE -- "$1 +[-+]?[0-9.]+" | head -1 | grep -oE -- "[-+]?[0-9.]+$"; }
term=xterm-256color
scenario=gust-practice
start() { # start W H: a shell in a WxH terminal ($term) running the flight, then its exit status
  tmux -L "$sock" -f /dev/null new-session -d -x "$1" -y "$2" "env PS1='$ ' TERM=$term bash --norc --noprofile" \
    || fail "tmux did not start"
  # sh writes its PID, then becomes the flight (exec keeps the PID): no pgrep needed
  tmux -L "$sock" send-keys "sh -c 'echo \$\$ > \"\$1\"; exec \"\$0\" fly $scenario' '$bin' '$pidfile'; echo EXIT=\$?" Enter
}
start_flying() { # start 100 30, and wait for the instruments
  start 100 30
  wait_for "ATTITUDE" || fail "no instruments"
}
tty_sane() { # the shell's terminal is back in cooked mode: icanon, echo, icrnl all on
  tmux -L "$sock" send-keys "stty -a | tr ' ;' '\n\n' | grep -cx -e icanon -e echo -e icrnl | sed 's/^/TTY=/'" Enter
  wait_for "^TTY=3" 20 || fail "terminal not restored"
}

case $case_name in
start_keys)
  start_flying
  wait_for "t +[0-9.]+ / 300 s" || fail "no time on the status line"
  t1=$(pane | grep -oE "t +[0-9.]+ / 300" | grep -oE "[0-9.]+" | head -1)
  e1=$(field "elev")
  # pull: the elevator goes trailing edge up at once, and simulated time runs on
  tmux -L "$sock" send-keys Down Down Down Down Down Down
  wait_for "elev +[-+]?[0-9.]+" || fail "no elevator readout"
  deadline=$((SECONDS + 30)); changed=0
  while [ $SECONDS -lt $deadline ]; do
    e2=$(field "elev")
    if [ -n "$e2" ] && awk -v a="$e1" -v b="$e2" 'BEGIN { exit !(b < a - 0.4) }'; then changed=1; break; fi
    tmux -L "$sock" send-keys Down
    sleep 0.2
  done
  [ $changed = 1 ] || fail "the elevator did not move on Down ($e1 -> ${e2:-})"
  deadline=$((SECONDS + 30))
  while [ $SECONDS -lt $deadline ]; do
    t2=$(pane | grep -oE "t +[0-9.]+ / 300" | grep -oE "[0-9.]+" | head -1)
    awk -v a="$t1" -v b="${t2:-0}" 'BEGIN { exit !(b > a + 0.5) }' && break
    sleep 0.2
  done
  awk -v a="$t1" -v b="${t2:-0}" 'BEGIN { exit !(b > a + 0.5) }' || fail "time did not run ($t1 -> $t2)"
  # pause stops the clock
  press Space "PAUSED" "no PAUSED"
  press q "^EXIT=0" "no clean exit"
  ;;
help)
  start_flying
  press h "HELP" "help did not open"
  wait_for "trim: hold present elevator" || fail "help lacks the trim key"
  press_gone h "HELP" "help did not close"
  press '?' "HELP" "? did not open help"
  press_gone Escape "HELP" "Esc did not close help"
  press q "^EXIT=0" "no clean exit"
  ;;
quit)
  start_flying
  press q "^EXIT=0" "q did not quit with status 0"
  wait_gone "ATTITUDE" || fail "the flight screen is still shown after quitting"
  pane | grep -q "gust-practice: t = " || fail "no summary after quitting"
  tty_sane
  ;;
too_small)
  start 60 20
  wait_for "too small" || fail "no too-small message at 60x20"
  tmux -L "$sock" resize-window -x 100 -y 30
  wait_for "ATTITUDE" || fail "no instruments after growing to 100x30"
  tmux -L "$sock" resize-window -x 70 -y 30
  wait_for "too small" || fail "no too-small message after shrinking to 70 columns"
  press q "^EXIT=0" "q did not quit from the too-small screen"
  tty_sane
  ;;
sigterm)
  start_flying
  pid=$(cat "$pidfile")
  [ -n "$pid" ] || fail "no PID of the flight"
  kill -TERM "$pid"
  wait_for "^EXIT=143" || fail "SIGTERM did not end the flight with status 143"
  tty_sane
  ;;
sigint)
  start_flying
  press C-c "^EXIT=130" "Ctrl-C did not end the flight with status 130"
  tty_sane
  ;;
lesson_kept_sighup | lesson_kept_sigterm | lesson_kept_pane_killed)
  # a failure means a lesson's result waited for a clean quit: a closed terminal lost it
  export XDG_DATA_HOME=$(mktemp -d)
  trap 'tmux -L "$sock" kill-server 2>/dev/null; rm -rf "$pidfile" "$XDG_DATA_HOME" "${TMUX_TMPDIR:-/tmp}/tmux-$(id -u)/$sock"' EXIT
  store="$XDG_DATA_HOME/microlift/lessons.txt"
  scenario=lesson-6-ghost-case2 # 10 s of flight
  start 100 30
  wait_for "LESSON 6" || fail "no lesson task"
  press Enter "ATTITUDE" "the task did not close"
  wait_for "FLIGHT OVER" 60 || fail "the flight did not end"
  # kept as it ended, the program still running: one flight of the lesson as built in
  grep -qE "^lesson-6-ghost-case2 [-+0-9.e]+ [01] 1 0 [0-9a-f]{16}$" "$store" 2>/dev/null \
    || fail "the ended flight is not in the results: $(cat "$store" 2>&1)"
  press r "LESSON 6" "r did not fly again"
  press Enter "ATTITUDE" "the task did not close"
  wait_for " t +[1-9][0-9.]* /" || fail "the second flight does not fly"
  pid=$(cat "$pidfile")
  [ -n "$pid" ] || fail "no PID of the flight"
  case $case_name in
  lesson_kept_sighup) kill -HUP "$pid" ;;
  lesson_kept_sigterm) kill -TERM "$pid" ;;
  *) tmux -L "$sock" kill-pane ;;
  esac
  deadline=$((SECONDS + 30))
  while [ $SECONDS -lt $deadline ] && kill -0 "$pid" 2>/dev/null; do sleep 0.2; done
  kill -0 "$pid" 2>/dev/null && fail "the flight outlived the signal"
  grep -qE "^lesson-6-ghost-case2 [-+0-9.e]+ [01] 2 0 [0-9a-f]{16}$" "$store" \
    || fail "the stopped flight is not in the results: $(cat "$store")"
  ;;
record_names_video)
  # a failure means R tells the pilot of a place the recording does not go: with --video
  # alone it named a microlift-SCENARIO-K-frames folder that is never made
  work=$(mktemp -d)
  trap 'tmux -L "$sock" kill-server 2>/dev/null; rm -rf "$work" "$pidfile" "${TMUX_TMPDIR:-/tmp}/tmux-$(id -u)/$sock"' EXIT
  scenario="gust-practice --video $work/v.mp4 --csv $work/t.csv"
  start_flying
  press Space "PAUSED" "no PAUSED"
  for state in off on; do # recording starts on with --video: R turns it off, then on again
    press R "recording $state: " "R did not say where the recording goes ($state)"
    pane | grep -q "recording $state: .*$work/v\.mp4" || fail "R ($state) does not name the video"
    pane | grep -q "recording $state: .*$work/t\.csv" || fail "R ($state) does not name the CSV"
    pane | grep -q -- "-frames" && fail "R ($state) names a frames folder, but no --frames was given"
  done
  press q "^EXIT=" "q did not quit"
  ;;
lesson_copy_is_practice)
  # a failure means a moved mark or --set could record a lesson as passed
  export XDG_DATA_HOME=$(mktemp -d)
  trap 'tmux -L "$sock" kill-server 2>/dev/null; rm -rf "$pidfile" "$XDG_DATA_HOME" "${TMUX_TMPDIR:-/tmp}/tmux-$(id -u)/$sock"' EXIT
  store="$XDG_DATA_HOME/microlift/lessons.txt"
  sed 's/^pass = .*/pass = >= -1000/' scenarios/lesson-6-ghost-case2.ini > "$XDG_DATA_HOME/copy.ini"
  n=0
  for scenario in "$XDG_DATA_HOME/copy.ini" "lesson-6-ghost-case2 --set initial.V_mps=12"; do
    # a server of its own for each flight: a new server on the socket of one still shutting
    # down sometimes did not start ("tmux did not start", 1 run in 3)
    n=$((n + 1))
    sock="mltui-$case_name-$$-$n"
    start 100 30
    wait_for "LESSON 6" || fail "no lesson task ($scenario)"
    press Enter "ATTITUDE" "the task did not close"
    wait_for "FLIGHT OVER" 60 || fail "the flight did not end"
    wait_for "A practice flight" || fail "the result box does not say practice ($scenario)"
    case $scenario in *copy.ini) pane | grep -q "LESSON PASSED" || fail "the copy did not pass" ;; esac
    press q "^EXIT=0" "q did not quit"
    tmux -L "$sock" kill-server 2>/dev/null
    rm -f "${TMUX_TMPDIR:-/tmp}/tmux-$(id -u)/$sock"
  done
  grep -qx "lesson-6-ghost-case2 none 0 0 2 -" "$store" \
    || fail "not two practice flights and no pass: $(cat "$store")"
  "$bin" lessons | grep -q "and 2 practice flights" || fail "lessons does not list the practice"
  ;;
mouse | mouse_tmux_term)
  # tmux's own default TERM: its terminfo names the X10 mouse format (kmous=\E[M), so
  # curses leaves the SGR reports to us
  [ "$case_name" = mouse_tmux_term ] && term=tmux-256color
  start 100 30
  wait_for "CONTROLS" || fail "no instruments"
  press Space "PAUSED" "no PAUSED"
  # the box's top-left corner on the screen (0-based), from the pane itself
  row=$(pane | grep -n "+ CONTROLS" | head -1 | cut -d: -f1); row=$((row - 1))
  col=$(pane | grep "+ CONTROLS" | head -1 | awk '{ print index($0, "+ CONTROLS") - 1 }')
  e1=$(field "elev"); a1=$(field "ail")
  sgr() { tmux -L "$sock" send-keys -l "$(printf '\033[<%d;%d;%d%s' "$1" "$2" "$3" "$4")"; }
  # a press outside the box, dragged: must not move the stick
  sgr 0 3 3 M; sgr 32 9 9 M; sgr 0 9 9 m
  # SGR cells are 1-based: press 2 columns, 2 rows inside the corner, drag 3 right, 4 down
  x=$((col + 3)); y=$((row + 3))
  sgr 0 $x $y M; sgr 32 $((x + 1)) $((y + 2)) M; sgr 32 $((x + 3)) $((y + 4)) M
  sgr 0 $((x + 3)) $((y + 4)) m
  press_gone Space "PAUSED" "did not resume"
  deadline=$((SECONDS + 30)); ok=0
  while [ $SECONDS -lt $deadline ]; do
    e2=$(field "elev"); a2=$(field "ail")
    if awk -v a="$e1" -v b="$e2" -v c="$a2" 'BEGIN { exit !(b - a < -3.95 && b - a > -4.05 && c + 3.0 < 0.05 && c + 3.0 > -0.05) }'; then ok=1; break; fi
    sleep 0.2
  done
  [ $ok = 1 ] || fail "the drag did not move the stick 4 deg back and 3 deg right (elev $e1 -> $e2, ail $a1 -> $a2)"
  sleep 1.5 # released: the stay stick keeps it
  e3=$(field "elev")
  [ "$e3" = "$e2" ] || fail "the stick moved after the release ($e2 -> $e3)"
  press q "^EXIT=0" "no clean exit"
  tty_sane
  ;;
*)
  fail "unknown case $case_name"
  ;;
esac
tmux -L "$sock" kill-server 2>/dev/null
echo "ok $case_name"
