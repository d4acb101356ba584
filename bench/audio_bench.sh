#!/bin/bash
# audio_bench.sh BUILD [SECONDS]: bench_audio against a private PulseAudio server (a null sink
# at 48 kHz mono, its own runtime folder), started here and stopped at the end.
set -u
build=${1:-build}
dir=$(mktemp -d)
XDG_RUNTIME_DIR="$dir" HOME="$dir" pulseaudio -n --daemonize=no --exit-idle-time=-1 \
  --use-pid-file=no --disallow-exit \
  -L "module-null-sink sink_name=vario rate=48000 channels=1 format=s16le" \
  -L "module-native-protocol-unix socket=$dir/native auth-anonymous=1" >"$dir/log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null; rm -rf "$dir"' EXIT
export PULSE_SERVER="unix:$dir/native"
for _ in $(seq 100); do pactl info >/dev/null 2>&1 && break; sleep 0.1; done
"$build/bench/bench_audio" "${2:-10}"
