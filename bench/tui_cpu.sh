#!/bin/bash
# tui_cpu.sh [BIN] [SECONDS] [WxH]: CPU use of the terminal flight at its 30 Hz frame rate.
# Runs `microlift fly gust-practice` in a tmux terminal of WxH (default 80x24) for SECONDS
# (default 20) of wall time, reads the process's utime + stime from /proc/PID/stat, and
# prints the share of one core. Target: <= 2 %.
#   bash bench/tui_cpu.sh build/src/app/microlift 20 80x24
set -u
bin=$(cd "$(dirname "${1:-build/src/app/microlift}")" && pwd)/$(basename "${1:-build/src/app/microlift}")
secs=${2:-20}
size=${3:-80x24}
w=${size%x*}
h=${size#*x}
sock="mltui-bench-$$"
tmux -L "$sock" -f /dev/null new-session -d -x "$w" -y "$h" "env TERM=xterm-256color bash --norc --noprofile"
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
ticks=$(getconf CLK_TCK)
cpu() { awk '{ print $14 + $15 }' "/proc/$pid/stat"; }
c0=$(cpu)
t0=$(date +%s.%N)
sleep "$secs"
c1=$(cpu)
t1=$(date +%s.%N)
tmux -L "$sock" send-keys q
awk -v c0="$c0" -v c1="$c1" -v t0="$t0" -v t1="$t1" -v hz="$ticks" -v size="$size" \
  'BEGIN { wall = t1 - t0; cpu = (c1 - c0) / hz;
           printf "TUI at 30 Hz, %s: %.2f s CPU in %.1f s wall = %.2f %% of a core\n", size, cpu, wall, 100 * cpu / wall }'
