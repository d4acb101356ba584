#!/bin/bash
# tui_cpu.sh [BIN] [SECONDS] [WxH] [VIEW]: CPU use of the terminal flight at its 30 Hz frame
# rate. Runs `microlift fly gust-practice` in a tmux terminal of WxH (default 80x24) for
# SECONDS (default 20) of wall time, reads the process's utime + stime (all its threads, so
# OSMesa's too) from /proc/PID/stat, and prints the share of one core. VIEW: off (default),
# panel or full: the out-the-window view switched on (key v) in symbols mode, 256 colours,
# UTF-8 block symbols, the chase camera. Targets: <= 2 % without the view; with it (full)
# <= 15 % at 120x40 and <= 25 % at 200x60 (measured: 5 to 7 % and 8 to 9 %).
#   bash bench/tui_cpu.sh build/src/app/microlift 20 80x24
#   bash bench/tui_cpu.sh build/src/app/microlift 20 120x40 full
set -u
bin=$(cd "$(dirname "${1:-build/src/app/microlift}")" && pwd)/$(basename "${1:-build/src/app/microlift}")
secs=${2:-20}
size=${3:-80x24}
view=${4:-off}
w=${size%x*}
h=${size#*x}
sock="mltui-bench-$$"
tmux -L "$sock" -f /dev/null new-session -d -x "$w" -y "$h" "env TERM=xterm-256color LANG=C.UTF-8 bash --norc --noprofile"
pidfile=$(mktemp)
trap 'tmux -L "$sock" kill-server 2>/dev/null; rm -f "$pidfile" "${TMUX_TMPDIR:-/tmp}/tmux-$(id -u)/$sock"' EXIT
# sh writes its PID, then becomes the flight (exec keeps the PID)
tmux -L "$sock" send-keys "sh -c 'echo \$\$ > \"\$1\"; exec \"\$0\" fly gust-practice' '$bin' '$pidfile'; exit" Enter
pid=""
for _ in $(seq 100); do
  pid=$(cat "$pidfile")
  [ -n "$pid" ] && tmux -L "$sock" capture-pane -p | grep -q ATTITUDE && break
  sleep 0.1
done
[ -n "$pid" ] || { echo "the flight did not start" >&2; exit 1; }
case $view in
off) ;;
panel) tmux -L "$sock" send-keys v V ;;
full) tmux -L "$sock" send-keys v v V ;;
*) echo "VIEW $view: expected off, panel or full" >&2; exit 2 ;;
esac
if [ "$view" != off ]; then
  for _ in $(seq 100); do
    tmux -L "$sock" capture-pane -p | grep -q "chase camera" && break
    sleep 0.1
  done
  sleep 2 # the scene is made once per flight (the wind field): not part of the rate
fi
ticks=$(getconf CLK_TCK)
cpu() { awk '{ print $14 + $15 }' "/proc/$pid/stat"; }
c0=$(cpu)
t0=$(date +%s.%N)
sleep "$secs"
c1=$(cpu)
t1=$(date +%s.%N)
tmux -L "$sock" send-keys q
awk -v c0="$c0" -v c1="$c1" -v t0="$t0" -v t1="$t1" -v hz="$ticks" -v size="$size" -v view="$view" \
  'BEGIN { wall = t1 - t0; cpu = (c1 - c0) / hz;
           printf "TUI at 30 Hz, %s, view %s: %.2f s CPU in %.1f s wall = %.2f %% of a core\n", size, view, cpu, wall, 100 * cpu / wall }'
