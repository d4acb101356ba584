#!/usr/bin/env bash
# Command-line tests of the audio vario in recordings: audio.sh BINARY CASE. Each case says
# what a failure means.
set -u
bin="$1"
case_name="$2"
. "$(dirname "$0")/../lib.sh" # $work, fail, run, expect_rc, expect_err
keys=tests/tui/golden/gust-practice.keys

# wav_info FILE: "RATE SAMPLES" of a WAV file (Python's wave module: a reader not ours)
wav_info() {
  python3 -c 'import sys, wave
w = wave.open(sys.argv[1])
assert w.getnchannels() == 1 and w.getsampwidth() == 2, "not mono 16-bit"
print(w.getframerate(), w.getnframes())' "$1"
}
# wav_span FILE T0 T1: "NONZERO MAXABS" of the samples in [T0, T1) s
wav_span() {
  python3 -c 'import sys, wave, array
w = wave.open(sys.argv[1]); r = w.getframerate()
a = array.array("h", w.readframes(w.getnframes()))
s = a[int(float(sys.argv[2]) * r):int(float(sys.argv[3]) * r)]
print(sum(1 for x in s if x), max((abs(x) for x in s), default=0))' "$@"
}
# wav_first_diff A B: the time (s) of the first sample where two WAV files differ, or "same"
wav_first_diff() {
  python3 -c 'import sys, wave, array
ws = [wave.open(p) for p in sys.argv[1:3]]
a, b = (array.array("h", w.readframes(w.getnframes())) for w in ws)
d = next((i for i in range(min(len(a), len(b))) if a[i] != b[i]), None)
print("same" if d is None and len(a) == len(b) else "%.6f" % ((d if d is not None else min(len(a), len(b))) / 48000))' "$@"
}

case "$case_name" in
wav_twice)
  # The same scenario and key script give the same WAV file, byte for byte (the tone is a
  # function of the flight over simulated time only: the script's x4 time scale changes
  # nothing); it holds exactly the flight's time at 48 kHz and has sound in it. A failure:
  # lost determinism (wall time or an uninitialised state in the tone), or a sample count off
  # the flight's time.
  for i in 1 2; do
    run "$bin" replay gust-practice --keys "$keys" --duration 40 --audio "$work/run$i.wav"
    expect_rc 0
    expect_err "recorded 1 WAV file, the last $work/run$i.wav"
  done
  cmp "$work/run1.wav" "$work/run2.wav" || fail "two replays of one flight gave different WAVs"
  read -r rate n < <(wav_info "$work/run1.wav")
  [ "$rate" = 48000 ] && [ "$n" = $((40 * 48000)) ] || fail "WAV of $rate Hz, $n samples"
  read -r loud peak < <(wav_span "$work/run1.wav" 0 40)
  [ "$loud" -gt 48000 ] && [ "$peak" -gt 10000 ] || fail "hardly any sound: $loud samples, peak $peak"
  if ls -A "$work" | grep -q tmp; then fail "a temporary file was left: $(ls -A "$work")"; fi
  ;;
wav_keys)
  # Key a mutes the tone and A changes its source, in the WAV as they would live: the
  # samples before the key are those of the run without it (bit for bit), and they differ
  # within the span that follows; after a mute (ramp 4 ms) everything is silent until a
  # unmutes. A failure: a key that does not reach the tone, or reaches it at another time.
  run "$bin" replay gust-practice --keys "$keys" --duration 40 --audio "$work/base.wav"
  expect_rc 0
  { cat "$keys"; echo "16.5 a"; echo "19.0 a"; } | sort -s -n -k1,1 >"$work/mute.keys"
  run "$bin" replay gust-practice --keys "$work/mute.keys" --duration 40 --audio "$work/mute.wav"
  expect_rc 0
  d=$(wav_first_diff "$work/base.wav" "$work/mute.wav")
  python3 -c "import sys; sys.exit(not 16.49 <= float('$d') <= 19.0)" ||
    fail "the mute at 16.5 s changed the WAV from $d s"
  read -r loud peak < <(wav_span "$work/mute.wav" 16.52 19.0)
  [ "$loud" -eq 0 ] || fail "$loud samples sound while muted"
  read -r loud peak < <(wav_span "$work/base.wav" 16.52 19.0)
  [ "$loud" -gt 0 ] || fail "the base flight is silent from 16.5 to 19 s: the mute shows nothing"
  { cat "$keys"; echo "17.0 A"; } | sort -s -n -k1,1 >"$work/src.keys"
  run "$bin" replay gust-practice --keys "$work/src.keys" --duration 40 --audio "$work/src.wav"
  expect_rc 0
  d=$(wav_first_diff "$work/base.wav" "$work/src.wav")
  python3 -c "import sys; sys.exit(not 16.99 <= float('$d') <= 19.0)" ||
    fail "the source change at 17 s changed the WAV from $d s"
  run "$bin" replay gust-practice --keys "$keys" --duration 40 --audio "$work/netto.wav" \
    --audio-source netto
  expect_rc 0
  if [ "$(wav_first_diff "$work/base.wav" "$work/netto.wav")" = same ]; then
    fail "--audio-source netto gave the total-energy tone"
  fi
  ;;
wav_bad)
  # A WAV name that is not .wav, a folder that cannot take it, a source that does not exist:
  # exit 2 naming the option, and no file left.
  run "$bin" replay gust-practice --keys "$keys" --audio "$work/x.mp3"
  expect_rc 2
  expect_err "--audio .*x.mp3: expected a file name ending in .wav"
  run "$bin" replay gust-practice --keys "$keys" --audio "$work/no/such/x.wav"
  expect_rc 2
  expect_err "--audio .*no/such/x.wav: cannot write"
  run "$bin" replay gust-practice --keys "$keys" --audio "$work/y.wav" --audio-source up
  expect_rc 2
  expect_err "--audio-source up: expected te, netto or ml"
  [ -z "$(ls -A "$work" | grep -v '^out$' | grep -v '^err$')" ] || fail "files left: $(ls -A "$work")"
  ;;
video_track)
  # --video carries the flight's tone as an AAC track as long as the flight (ffprobe, a
  # reader not ours), beside the video stream; --no-audio leaves it out; the hidden WAV
  # made for the mux is gone. The same for render, which makes the tone from the CSV's
  # vario columns. A failure: no sound track, one of another length, or a file left behind.
  command -v ffprobe >/dev/null || fail "no ffprobe (Debian package ffmpeg)"
  small=(--size 160x90 --fps 10)
  run "$bin" replay gust-practice --keys "$keys" --duration 12 --video "$work/r.mp4" "${small[@]}"
  expect_rc 0
  run "$bin" replay gust-practice --keys "$keys" --duration 12 --video "$work/q.mp4" "${small[@]}" \
    --no-audio
  expect_rc 0
  run "$bin" sim gust-practice --duration 12 --every 0.005 --csv "$work/g.csv"
  expect_rc 0
  run "$bin" render "$work/g.csv" --scenario gust-practice --video "$work/g.mp4" "${small[@]}"
  expect_rc 0
  for v in r g; do
    a=$(ffprobe -v error -select_streams a -show_entries stream=codec_name,duration -of csv=p=0 "$work/$v.mp4")
    echo "$a" | grep -q "^aac," || fail "$v.mp4: no AAC sound track: '$a'"
    python3 -c "import sys; sys.exit(abs(float('${a#aac,}') - 12.0) > 0.05)" ||
      fail "$v.mp4: a sound track of ${a#aac,} s for a 12 s flight"
    d=$(ffprobe -v error -select_streams v -show_entries stream=duration -of csv=p=0 "$work/$v.mp4")
    python3 -c "import sys; sys.exit(abs(float('$d') - 12.0) > 0.15)" ||
      fail "$v.mp4: a video stream of $d s for a 12 s flight"
  done
  a=$(ffprobe -v error -select_streams a -show_entries stream=codec_name -of csv=p=0 "$work/q.mp4")
  [ -z "$a" ] || fail "--no-audio: the video has a sound track ($a)"
  if ls -A "$work" | grep -q '\.wav\|tmp'; then fail "files left: $(ls -A "$work")"; fi
  ;;
*)
  fail "unknown case $case_name"
  ;;
esac
