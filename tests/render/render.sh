#!/usr/bin/env bash
# Command-line tests of microlift render: render.sh BINARY PNGCHECK CASE. Small frames
# (160x90) keep them fast. Each case says what a failure means.
set -u
bin="$1"
pngcheck="$2"
case_name="$3"
. "$(dirname "$0")/../lib.sh" # $work, fail, run, expect_rc, expect_err

# a recorded paper-case2 flight (10 s, a row every 0.05 s)
"$bin" sim paper-case2 --csv "$work/c2.csv" >/dev/null || fail "sim failed"

case "$case_name" in
render_command)
  # A recorded flight gives frame_000000.png ... at 10 fps of simulated time (10 s: 101
  # frames) and overview.png, every one decoding at the asked size; what an earlier sequence
  # left is replaced, a user's own file is left alone, and nothing else appears.
  mkdir "$work/f"
  : >"$work/f/frame_009999.png"
  echo keep >"$work/f/notes.txt"
  run "$bin" render "$work/c2.csv" --scenario paper-case2 --frames "$work/f" --fps 10 --size 160x90
  expect_rc 0
  n=$(ls "$work/f" | grep -c '^frame_[0-9]\{6\}\.png$')
  [ "$n" -eq 101 ] || fail "expected 101 frames, got $n"
  [ -f "$work/f/overview.png" ] || fail "no overview.png"
  [ -f "$work/f/frame_009999.png" ] && fail "a frame of the earlier sequence was left"
  [ -f "$work/f/notes.txt" ] || fail "a file that is not a frame was removed"
  others=$(ls -A "$work/f" | grep -v '^frame_[0-9]\{6\}\.png$' | grep -v '^overview.png$' | grep -v '^notes.txt$')
  [ -z "$others" ] || fail "other files left in the folder: $others"
  "$pngcheck" "$work"/f/*.png >"$work/sizes" || fail "a frame does not decode"
  bad=$(awk '$1 != "160x90"' "$work/sizes")
  [ -z "$bad" ] || fail "wrong frame size: $bad"
  for cam in overview top; do
    run "$bin" render "$work/c2.csv" --scenario paper-case2 --frames "$work/$cam" --fps 2 \
      --size 160x90 --camera "$cam"
    expect_rc 0
    "$pngcheck" "$work/$cam"/*.png >/dev/null || fail "camera $cam: a frame does not decode"
  done
  ;;
same_frames_two_processes)
  # Same input, same frames, to the bit, from two processes, and with llvmpipe on one thread
  # instead of one per core: a recorded video repeats exactly.
  for d in a b; do
    run "$bin" render "$work/c2.csv" --scenario paper-case2 --frames "$work/$d" --fps 5 --size 160x90
    expect_rc 0
  done
  LP_NUM_THREADS=1 "$bin" render "$work/c2.csv" --scenario paper-case2 --frames "$work/c" \
    --fps 5 --size 160x90 >/dev/null 2>&1 || fail "render with LP_NUM_THREADS=1 failed"
  for d in a b c; do (cd "$work/$d" && "$pngcheck" *.png) >"$work/hash_$d" || fail "decode $d"; done
  [ "$(wc -l <"$work/hash_a")" -eq 52 ] || fail "expected 51 frames and the overview"
  cmp -s "$work/hash_a" "$work/hash_b" || fail "two runs differ: $(diff "$work/hash_a" "$work/hash_b" | head -4)"
  cmp -s "$work/hash_a" "$work/hash_c" || fail "one-thread run differs: $(diff "$work/hash_a" "$work/hash_c" | head -4)"
  ;;
unwritable_folder)
  # A folder that cannot be made or written is bad input: exit 2, a message naming it, and
  # nothing written anywhere.
  : >"$work/file"
  run "$bin" render "$work/c2.csv" --scenario paper-case2 --frames "$work/file/frames" --size 160x90
  expect_rc 2; expect_err "$work/file/frames: cannot make the frames folder"
  run "$bin" render "$work/c2.csv" --scenario paper-case2 --frames "$work/file" --size 160x90
  expect_rc 2; expect_err "expected a folder"
  [ -s "$work/file" ] && fail "the file given as folder was written to"
  ls "$work" | grep -q png && fail "a PNG appeared"
  ;;
full_disk)
  # The disk filling mid-run (here: a file size limit smaller than a frame) is a runtime
  # failure: exit 1, a message, and no partial PNG or temporary file left behind.
  mkdir "$work/f"
  ( ulimit -f 64; trap '' XFSZ
    exec "$bin" render "$work/c2.csv" --scenario paper-case2 --frames "$work/f" --fps 5 \
      --size 1280x720 ) >"$work/out" 2>"$work/err"
  rc=$?; err=$(cat "$work/err")
  expect_rc 1; expect_err "write failed"
  left=$(ls -A "$work/f")
  for fn in $left; do
    case "$fn" in frame_*.png | overview.png) "$pngcheck" "$work/f/$fn" >/dev/null || fail "partial PNG $fn" ;;
    *) fail "left behind: $fn" ;; esac
  done
  ;;
killed_mid_run)
  # kill -9 in the middle of a sequence leaves only whole frames under the frame names (the
  # frame being written has a temporary name beside it, frame_N.png.tmp.PID, as every output
  # file has); a new run in the folder clears it. Whether a temporary is there depends on when
  # the kill lands, so both ways pass; what must not be there is anything else.
  mkdir "$work/f"
  "$bin" render "$work/c2.csv" --scenario paper-case2 --frames "$work/f" --fps 300 \
    --size 160x90 >/dev/null 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do
    n=$(ls "$work/f" | grep -c '^frame_')
    [ "$n" -ge 40 ] && break
    sleep 0.05
  done
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  n=$(ls "$work/f" | grep -c '^frame_')
  [ "$n" -ge 40 ] || fail "the run did not get going ($n frames)"
  [ "$n" -lt 3001 ] || fail "the run ended before the kill; nothing was tested"
  "$pngcheck" "$work"/f/frame_*.png >/dev/null || fail "a partial frame under a frame name"
  ls -A "$work/f" | grep -v '^frame_[0-9]\{6\}\.png$' \
    | grep -v "^frame_[0-9]\{6\}\.png\.tmp\.$pid\$" \
    | grep -q . && fail "unexpected files: $(ls -A "$work/f")"
  run "$bin" render "$work/c2.csv" --scenario paper-case2 --frames "$work/f" --fps 1 --size 160x90
  expect_rc 0
  [ "$(ls -A "$work/f" | wc -l)" -eq 12 ] || fail "after a new run: $(ls -A "$work/f")"
  ;;
missing_osmesa)
  # Without OSMesa at run time, asking for frames fails with a message that says what to
  # install (exit 1) and makes nothing on disk; everything else runs. The binary does not
  # link libOSMesa (it is opened when frames are asked for).
  ML_OSMESA_LIBRARY=libOSMesa-not-installed.so.8 \
    "$bin" render "$work/c2.csv" --scenario paper-case2 --frames "$work/f" --size 160x90 \
    >"$work/out" 2>"$work/err"
  rc=$?; err=$(cat "$work/err")
  expect_rc 1; expect_err "needs OSMesa.*libosmesa6"
  [ -e "$work/f" ] && fail "the frames folder was made without a renderer"
  ML_OSMESA_LIBRARY=libOSMesa-not-installed.so.8 "$bin" sim paper-case2 >/dev/null \
    || fail "sim does not run without OSMesa"
  if command -v ldd >/dev/null; then
    ldd "$bin" | grep -qi osmesa && fail "microlift links libOSMesa directly"
  fi
  ;;
bad_input)
  # Bad input is exit 2 with the file, line and field at fault.
  sed 's/psi_deg/heading/' "$work/c2.csv" >"$work/nocol.csv"
  run "$bin" render "$work/nocol.csv" --frames "$work/f"; expect_rc 2; expect_err "nocol.csv:2: psi_deg: column missing"
  sed '3s/^[^,]*,/x,/' "$work/c2.csv" >"$work/nan.csv"
  run "$bin" render "$work/nan.csv" --frames "$work/f"; expect_rc 2; expect_err "nan.csv:3:1: expected a number"
  run "$bin" render "$work/c2.csv" --frames "$work/f" --size 100; expect_rc 2; expect_err "--size"
  run "$bin" render "$work/c2.csv" --frames "$work/f" --camera side; expect_rc 2; expect_err "chase, cockpit, overview or top"
  run "$bin" render "$work/c2.csv"; expect_rc 2; expect_err "--frames"
  run "$bin" render "$work/missing.csv" --frames "$work/f"; expect_rc 2; expect_err "missing.csv: cannot open"
  [ -e "$work/f" ] && fail "a frames folder was made for bad input"
  # a denormal (strtod's ERANGE on underflow), as %.10g may print one, is a number
  sed '3s/,[^,]*$/,-8.458032985e-310/' "$work/c2.csv" >"$work/denormal.csv"
  run "$bin" render "$work/denormal.csv" --scenario paper-case2 --frames "$work/d" --fps 1 --size 160x90
  expect_rc 0
  ;;
replay_frames)
  # replay --frames records the key-script flight (10 s at 5 fps: 51 frames and the
  # overview), and only reads it: the final state hash is the same with and without frames.
  keys="$PWD/tests/render/paper-case2.keys"
  cd "$work" || fail "cd"
  run "$bin" replay paper-case2 --keys "$keys" --frames "$work/f" --fps 5 --size 160x90 \
    --camera chase
  expect_rc 0
  h1=$(grep -o 'state hash [0-9a-f]*' "$work/out" "$work/err" | head -1 | awk '{print $3}')
  [ "$(ls "$work/f" | grep -c '^frame_[0-9]\{6\}\.png$')" -eq 51 ] || fail "expected 51 frames: $(ls "$work/f" | wc -l)"
  [ -f "$work/f/overview.png" ] || fail "no overview.png"
  "$pngcheck" "$work"/f/*.png >/dev/null || fail "a frame does not decode"
  run "$bin" replay paper-case2 --keys "$keys"
  expect_rc 0
  h2=$(grep -o 'state hash [0-9a-f]*' "$work/out" "$work/err" | head -1 | awk '{print $3}')
  [ -n "$h1" ] && [ "$h1" = "$h2" ] || fail "recording frames changed the flight: $h1 vs $h2"
  ls "$work" | grep -q '^microlift-.*\.csv$' && fail "replay --frames wrote a CSV it was not asked for"
  run "$bin" replay paper-case2 --keys "$keys" --frames "$work/none/f"
  expect_rc 2; expect_err "cannot make the frames folder"
  ;;
video)
  # --video gives an H.264 (yuv420p) MP4 that ffprobe reads with as many frames as the
  # recording has at --fps (10 s at 10 fps: 101) and the asked size; with --frames too, the
  # PNGs are there as well (the same 101). No temporary file is left next to it.
  command -v ffprobe >/dev/null || fail "ffprobe missing (install ffmpeg: scripts/install-deps.sh)"
  probe() { ffprobe -v error -count_frames -select_streams v:0 \
    -show_entries stream=codec_name,pix_fmt,width,height,nb_read_frames -of csv=p=0 "$1"; }
  run "$bin" render "$work/c2.csv" --scenario paper-case2 --video "$work/v.mp4" --fps 10 \
    --size 160x90
  expect_rc 0
  [ "$(probe "$work/v.mp4")" = "h264,160,90,yuv420p,101" ] || fail "video: $(probe "$work/v.mp4")"
  run "$bin" render "$work/c2.csv" --scenario paper-case2 --video "$work/w.mp4" --frames "$work/f" \
    --fps 10 --size 192x108
  expect_rc 0
  [ "$(probe "$work/w.mp4")" = "h264,192,108,yuv420p,101" ] || fail "video with frames: $(probe "$work/w.mp4")"
  n=$(ls "$work/f" | grep -c '^frame_[0-9]\{6\}\.png$')
  [ "$n" -eq 101 ] || fail "--frames with --video: expected 101 frames, got $n"
  ls -A "$work" | grep -q '\.tmp$' && fail "a temporary file was left: $(ls -A "$work")"
  # replay --video: the key-script flight (10 s at 5 fps: 51 frames)
  keys="$PWD/tests/render/paper-case2.keys"
  run "$bin" replay paper-case2 --keys "$keys" --video "$work/r.mp4" --fps 5 --size 160x90
  expect_rc 0
  [ "$(probe "$work/r.mp4")" = "h264,160,90,yuv420p,51" ] || fail "replay video: $(probe "$work/r.mp4")"
  run "$bin" render "$work/c2.csv" --video "$work/v.avi"; expect_rc 2; expect_err "ending in .mp4"
  run "$bin" render "$work/c2.csv" --video "$work/none/v.mp4" --size 160x90
  expect_rc 2; expect_err "none/v.mp4: cannot write"
  ;;
video_no_ffmpeg)
  # Without ffmpeg, --video says what to install, exits 1 and makes no file (render, replay
  # and fly alike; fly before it takes the terminal); frames alone still work.
  mkdir "$work/bin"
  for c in "$bin" /bin/sh; do ln -s "$c" "$work/bin/"; done
  for cmd in "render $work/c2.csv --scenario paper-case2" "replay paper-case2 --keys $PWD/tests/render/paper-case2.keys" "fly paper-case2"; do
    # shellcheck disable=SC2086
    PATH="$work/bin" run "$bin" $cmd --video "$work/v.mp4" --size 160x90
    expect_rc 1; expect_err "needs ffmpeg.*install the package ffmpeg"
    ls -A "$work" | grep -q 'v\.mp4' && fail "$cmd: a video file was made without ffmpeg"
  done
  PATH="$work/bin" ML_FFMPEG="$work/bin/ffmpeg-missing" run "$bin" render "$work/c2.csv" --video "$work/v.mp4"
  expect_rc 1; expect_err "nor at ML_FFMPEG"
  PATH="$work/bin" run "$bin" render "$work/c2.csv" --scenario paper-case2 --frames "$work/f" \
    --fps 1 --size 160x90
  expect_rc 0
  ;;
video_killed)
  # kill -9 in the middle of a video leaves no file under its name (ffmpeg writes to a
  # temporary name, renamed only when it has finished); the next run into the folder removes
  # the temporary file the killed one left.
  "$bin" render "$work/c2.csv" --scenario paper-case2 --video "$work/v.mp4" --fps 300 \
    --size 160x90 >/dev/null 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do
    [ -s "$work/v.mp4.tmp.$pid" ] && break
    sleep 0.05
  done
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  [ -s "$work/v.mp4.tmp.$pid" ] || fail "the run did not get going"
  [ -e "$work/v.mp4" ] && fail "a killed run left a video under its name"
  # ffmpeg sees the end of its input and exits by itself
  for _ in $(seq 1 100); do pgrep -f "$work/v.mp4.tmp.$pid" >/dev/null || break; sleep 0.1; done
  pgrep -f "$work/v.mp4.tmp.$pid" >/dev/null && fail "ffmpeg kept running after the kill"
  run "$bin" sim paper-case2 --duration 1 --csv "$work/other.csv"; expect_rc 0
  [ -e "$work/v.mp4.tmp.$pid" ] && fail "the killed run's temporary video was not cleaned up"
  true
  ;;
compare)
  # --compare draws a second flight alongside: frames as for one flight (the longer of the
  # two sets the count: 10 s at 5 fps, 51), the two ribbons' colour families in the legend;
  # bad --labels and --labels alone are usage errors.
  "$bin" sim paper-case2 --set aircraft.M33_over_m=0 --csv "$work/m0.csv" >/dev/null || fail "sim M0"
  run "$bin" render "$work/m0.csv" --compare "$work/c2.csv" --labels "M = 0,M33 = m" \
    --scenario paper-case2 --frames "$work/f" --fps 5 --size 160x90
  expect_rc 0
  echo "$out" | grep -q "M = 0 vs M33 = m" || fail "labels not taken: $out"
  n=$(ls "$work/f" | grep -c '^frame_[0-9]\{6\}\.png$')
  [ "$n" -eq 51 ] || fail "expected 51 frames, got $n"
  "$pngcheck" "$work"/f/*.png >/dev/null || fail "a frame does not decode"
  run "$bin" render "$work/m0.csv" --compare "$work/c2.csv" --labels "one" --frames "$work/g"
  expect_rc 2; expect_err "--labels one: expected two names"
  run "$bin" render "$work/m0.csv" --labels "a,b" --frames "$work/g"
  expect_rc 2; expect_err "only with --compare"
  run "$bin" render "$work/m0.csv" --compare "$work/missing.csv" --frames "$work/g"
  expect_rc 2; expect_err "missing.csv: cannot open"
  [ -e "$work/g" ] && fail "a frames folder was made for bad input"
  ;;
force_arrow)
  # --force-arrow: render draws F_m from the CSV's body-axes columns Fm_x_N, Fm_y_N, Fm_z_N
  # (as the flight had it), whatever the apparent mass: frames for gust-practice and for a
  # glider with M11 as well; a CSV without those columns is a usage error (and no folder);
  # replay draws it from the flight. The arrow is there: the frames differ from the same
  # paper-case2's CSV with the force zeroed (its gust gives it a force to draw).
  "$bin" sim gust-practice --duration 2 --csv "$work/g.csv" >/dev/null || fail "sim"
  run "$bin" render "$work/g.csv" --scenario gust-practice --force-arrow --frames "$work/f" \
    --fps 2 --size 160x90
  expect_rc 0
  [ "$(ls "$work/f" | grep -c '^frame_[0-9]\{6\}\.png$')" -eq 5 ] || fail "expected 5 frames"
  cols=$(head -2 "$work/c2.csv" | tail -1 | tr ',' '\n' | grep -n '^Fm_[xyz]_N$' | cut -d: -f1 | tr '\n' ' ')
  [ "$(echo $cols | wc -w)" -eq 3 ] || fail "the CSV lacks the force's columns: $cols"
  awk -F, -v OFS=, -v c="$cols" 'BEGIN { n = split(c, k, " ") }
    /^#/ || !seen++ { print; next } { for (i = 1; i <= n; i++) $k[i] = 0; print }' \
    "$work/c2.csv" >"$work/c0.csv"
  for v in c0 c2; do
    run "$bin" render "$work/$v.csv" --scenario paper-case2 --force-arrow --frames "$work/f-$v" \
      --fps 2 --size 320x180 --camera chase
    expect_rc 0
  done
  differ=0
  for f in "$work"/f-c2/frame_*.png; do
    cmp -s "$f" "$work/f-c0/$(basename "$f")" || differ=$((differ + 1))
  done
  [ "$differ" -gt 0 ] || fail "the microlift force's arrow is not drawn from the CSV"
  # the same glider with an apparent mass along x as well (M11 = 3 kg): its own CSV
  sed -e 's|^\[aircraft\]$|[aircraft]\nM11_kg = 3|' \
    -e "s|^aero_table = .*|aero_table = $PWD/assets/aero/ash26e_table1.csv|" \
    assets/aircraft/ash26e.ini >"$work/m11.ini"
  sed -e 's|^model = ash26e$|model = m11.ini|' -e 's|^name = gust-practice$|name = m11|' \
    scenarios/gust-practice.ini >"$work/m11-scenario.ini"
  "$bin" sim "$work/m11-scenario.ini" --duration 2 --csv "$work/m11.csv" >/dev/null || fail "sim m11"
  run "$bin" render "$work/m11.csv" --scenario "$work/m11-scenario.ini" --force-arrow \
    --frames "$work/g" --fps 2 --size 160x90
  expect_rc 0
  cut -d, -f1-46 "$work/g.csv" >"$work/old.csv" # the columns before the force's
  run "$bin" render "$work/old.csv" --scenario gust-practice --force-arrow --frames "$work/o"
  expect_rc 2; expect_err "--force-arrow: .*old.csv has no Fm_x_N, Fm_y_N, Fm_z_N columns"
  [ -e "$work/o" ] && fail "a frames folder was made for a refused --force-arrow"
  run "$bin" replay gust-practice --keys /dev/null --duration 1 --force-arrow --frames "$work/h" \
    --fps 2 --size 160x90
  expect_rc 0
  ;;
hostile_csv)
  # What a trajectory CSV can ask of render is bounded: coordinates the scene can draw (1e18 m
  # never finished drawing its grid, 1e8 m crashed OSMesa), a time span's frames, huge or
  # non-finite values, a line's length: each is exit 2 at file:line:column, before any frame.
  # A failure here: render hangs, crashes or fills the disk on a hostile file.
  row() { sed -n 3p "$work/c2.csv"; } # the first data row
  hostile() { # NAME AWK-PROGRAM EXPECTED-MESSAGE
    { head -2 "$work/c2.csv"; row | awk -F, -v OFS=, "$2"; } >"$work/$1.csv"
    run "$bin" render "$work/$1.csv" --scenario paper-case2 --frames "$work/f-$1"
    expect_rc 2; expect_err "$3"
    [ -e "$work/f-$1" ] && fail "$1: a frames folder was made"
    true
  }
  hostile far '{ print; $2 = 1e18; $1 += 1; print }' "far.csv:4:2: x_m = 1e\+18: expected \|x_m\| <= 2e\+06 m"
  hostile crash '{ print; $3 = -1e8; $1 += 1; print }' "crash.csv:4:3: y_m = -1e\+08"
  hostile huge '{ print; $22 = 1e308; $1 += 1; print }' "huge.csv:4:22: CLm = 1e\+308"
  hostile early '{ $1 = -1e308; print }' "early.csv:3:1: t_s = -1e\+308"
  hostile span '{ print; $1 = 900000; print }' "span.csv:4:1: t_s 900000: the flight's time span asks for 27000000 frames"
  hostile inf '{ print; $4 = "inf"; $1 += 1; print }' "inf.csv:4:4: expected a number, found 'inf'"
  { head -2 "$work/c2.csv"; printf '0%.0s' $(seq 70000); echo; } >"$work/long.csv"
  run "$bin" render "$work/long.csv" --scenario paper-case2 --frames "$work/f-long"
  expect_rc 2; expect_err "long.csv:3: line longer than 65536 bytes"
  ;;
optimize_video)
  # optimize --video makes DIR/compare.mp4 of its two runs (ffprobe: the scenario's 10 s at
  # 30 fps, 301 frames, 1280x720).
  run "$bin" optimize paper-case2 --nodes 4 --no-search --max-evals 12 --out "$work/o" --quiet --video
  [ "$rc" -le 1 ] || fail "optimize --video: exit $rc: $err"
  got=$(ffprobe -v error -count_frames -select_streams v:0 \
    -show_entries stream=width,height,nb_read_frames -of csv=p=0 "$work/o/compare.mp4")
  [ "$got" = "1280,720,301" ] || fail "optimize --video: compare.mp4 is '$got': $err"
  ;;
*)
  fail "unknown case $case_name"
  ;;
esac
exit 0
