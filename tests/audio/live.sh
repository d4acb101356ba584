#!/bin/bash
# live.sh BIN CASE: the live tone, heard. A PulseAudio server is started for the test (a
# private one: its own runtime folder, a null sink, no autospawn); fly runs in tmux with
# --audio on; parec records the null sink's monitor; the recorded tone's pitch must be the
# mapping's at the flight's reading (from fly's own CSV of the same flight). Where no server
# can start (no pulseaudio, no tmux, a sandbox that refuses it), exit 77: ctest reports
# the test as skipped (SKIP_RETURN_CODE), never as passed.
#   sink_tone  a steady sink (-3 m/s of air): a continuous tone; its pitch from the period of
#              each recorded cycle (the median: a dropped or late block changes no period)
#   climb_beeps  a steady 3 m/s updraft, netto source: beeps at the netto's pitch and rate
#   no_server  --audio on with no server: a clear note, and the flight flies (exit 0)
#   fly_video  fly --video (no server needed): the video carries the tone, as long as the
#              flight (ffprobe)
set -u
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
case_name=$2
sock="mlaudio-$case_name-$$"
work=$(mktemp -d)
pa_pid=""
cleanup() {
  tmux -L "$sock" kill-server 2>/dev/null
  [ -n "$pa_pid" ] && kill "$pa_pid" 2>/dev/null && wait "$pa_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
. "$(dirname "$0")/../tui/tmux_lib.sh"
skip() { echo "SKIPPED $case_name: $*" >&2; exit 77; }

# start_server: a private PulseAudio on unix:$work/pa/native with sink "vario" (48 kHz mono)
start_server() {
  command -v pulseaudio >/dev/null || skip "no pulseaudio (Debian package pulseaudio)"
  command -v parec >/dev/null || skip "no parec (Debian package pulseaudio-utils)"
  mkdir -p "$work/pa"
  export PULSE_SERVER="unix:$work/pa/native"
  XDG_RUNTIME_DIR="$work/pa" HOME="$work/pa" pulseaudio -n --daemonize=no --exit-idle-time=-1 \
    --use-pid-file=no --disallow-exit --log-target=stderr \
    -L "module-null-sink sink_name=vario rate=48000 channels=1 format=s16le" \
    -L "module-native-protocol-unix socket=$work/pa/native auth-anonymous=1" \
    >"$work/pa.log" 2>&1 &
  pa_pid=$!
  local deadline=$((SECONDS + 20))
  until pactl info >/dev/null 2>&1; do
    kill -0 "$pa_pid" 2>/dev/null || skip "pulseaudio did not start: $(tail -2 "$work/pa.log")"
    [ $SECONDS -lt $deadline ] || skip "pulseaudio did not answer in 20 s"
    sleep 0.2
  done
}

# fly_tmux SERVER STATUS ARGS...: fly ARGS in tmux (with PULSE_SERVER=SERVER unless SERVER
# is empty), its stderr in $work/fly.err; STATUS (a regex; empty: none) must show on the
# screen, the flight fly to its end and q quit it with exit status 0
fly_tmux() {
  local server=$1 status=$2
  shift 2
  command -v tmux >/dev/null || skip "no tmux"
  tmux -L "$sock" -f /dev/null new-session -d -x 100 -y 30 \
    "env TERM=xterm-256color ${server:+PULSE_SERVER=$server} bash --norc --noprofile" ||
    fail "tmux did not start"
  tmux -L "$sock" send-keys "'$bin' fly $* 2>'$work/fly.err'; echo EXIT=\$?" Enter
  [ -z "$status" ] || wait_for "$status" 30 || fail "the status line does not show /$status/"
  wait_for "FLIGHT OVER" 120 || fail "the flight did not end"
  tmux -L "$sock" send-keys q
  wait_for "^EXIT=" 60 || fail "q did not quit"
  pane | grep -q "^EXIT=0" || fail "fly failed: $(cat "$work/fly.err")"
}

# fly_recorded ARGS...: fly in tmux with ARGS and --audio on, the sink's monitor recorded
# to $work/rec.raw from before the start to after the end
fly_recorded() {
  command -v tmux >/dev/null || skip "no tmux"
  parec --device=vario.monitor --raw --format=s16le --rate=48000 --channels=1 \
    --latency-msec=20 >"$work/rec.raw" 2>"$work/parec.log" &
  local rec_pid=$!
  fly_tmux "$PULSE_SERVER" "audio (te|netto|ml)" "$* --audio on --csv '$work/f.csv'"
  kill "$rec_pid"
  wait "$rec_pid" 2>/dev/null
}

# pitch.py MODE: reads rec.raw and f.csv, prints the measurement and exits 1 on a mismatch
measure() {
  python3 - "$work/rec.raw" "$work/f.csv" "$1" "$2" <<'PY'
import array, csv, statistics, sys
raw, csvp, mode, col = sys.argv[1:5]
a = array.array("h"); a.frombytes(open(raw, "rb").read())
rows = list(csv.DictReader(l for l in open(csvp) if not l.startswith("#")))
v = statistics.median(float(r[col]) for r in rows if float(r["t_s"]) > 1.0)
# the mapping of the README's table: pitch linear from 500 Hz at 0 to 1500 at +5 m/s and
# 200 at -5; beeps at 1.5 + 5.5 v / 5 a second
x = max(-1.0, min(1.0, v / 5.0))
want = 500 + 1000 * x if x >= 0 else 500 + 300 * x
rate = 48000
# upward zero crossings, interpolated; a period between neighbours is kept when both lie in
# sound (|x| > 1000 near them): the median of those is the pitch
ups = [i + (-a[i]) / (a[i + 1] - a[i]) for i in range(len(a) - 1) if a[i] < 0 <= a[i + 1]
       and max(abs(a[j]) for j in range(max(0, i - 40), i + 1)) > 1000]
periods = [q - p for p, q in zip(ups, ups[1:]) if q - p < rate / 150]
if len(periods) < 500:
    print("only %d cycles of sound recorded" % len(periods)); sys.exit(1)
f = rate / statistics.median(periods)
print("reading %s %.3f m/s: recorded %.2f Hz over %d cycles, mapping %.2f Hz" %
      (col, v, f, len(periods), want))
ok = abs(f - want) <= 0.01 * want
if mode == "beeps":
    # beep onsets: sound after >= 20 ms of near silence
    on, quiet, onsets = False, 10**9, []
    for i, s in enumerate(a):
        if abs(s) > 1000:
            if quiet >= 960: onsets.append(i)
            quiet = 0
        else:
            quiet += 1
    gaps = [q - p for p, q in zip(onsets, onsets[1:])]
    br = rate / statistics.median(gaps) if gaps else 0
    want_br = 1.5 + 5.5 * max(0.0, min(1.0, x))
    print("beeps: %d, %.3f a second (mapping %.3f)" % (len(onsets), br, want_br))
    ok = ok and len(onsets) > 10 and abs(br - want_br) <= 0.02 * want_br
sys.exit(0 if ok else 1)
PY
}

# a steady updraft of A m/s over the whole field (the sharp gust's step, moved behind the start)
steady() { echo "sharp-gust --set 'wind step.start_m=-100' --set 'wind step.amplitude_mps=$1' --duration 8"; }

case $case_name in
sink_tone)
  start_server
  fly_recorded "$(steady -3)"
  measure tone te_vario_mps || fail "the recorded pitch is not the mapping's"
  ;;
climb_beeps)
  start_server
  fly_recorded "$(steady 3) --audio-source netto"
  measure beeps netto_mps || fail "the recorded beeps are not the mapping's"
  ;;
no_server)
  # no server at this address: a note on standard error, the flight flies to its end
  fly_tmux "unix:$work/none" "no sound server answers" "sharp-gust --duration 2 --audio on"
  grep -q "audio: no sound server answers.*flew without the tone" "$work/fly.err" ||
    fail "no clear note: $(cat "$work/fly.err")"
  ;;
fly_video)
  fly_tmux "" "" "$(steady -3 | sed 's/--duration 8/--duration 4/') --video '$work/v.mp4' --csv '$work/v.csv' --size 160x90 --fps 10"
  a=$(ffprobe -v error -select_streams a -show_entries stream=codec_name,duration -of csv=p=0 "$work/v.mp4")
  echo "$a" | grep -q "^aac," || fail "no AAC sound track: '$a'"
  python3 -c "import sys; sys.exit(abs(float('${a#aac,}') - 4.0) > 0.05)" ||
    fail "a sound track of ${a#aac,} s for a 4 s flight"
  ;;
*)
  fail "unknown case"
  ;;
esac
