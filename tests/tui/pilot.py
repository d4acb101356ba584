#!/usr/bin/env python3
"""pilot.py [BIN] [OUT_DIR]: fly gust-practice in a real terminal (tmux, 80x24) the way a
pilot at the keyboard does: read the screen (capture-pane), press keys (send-keys). It holds
the pitch attitude near the trimmed glide the scenario starts in (its speed and attitude read
from the model: the first row of a one-step `microlift sim`), with pitch-rate damping (which
keeps the divergent phugoid down through the gust bands), and keeps the wings level. Writes a
capture of the screen every 30 s of simulated time to OUT_DIR/flight.txt and the result screen
to OUT_DIR/final.txt. Not part of ctest: it takes the scenario's 5 minutes of wall time.

    python3 tests/tui/pilot.py build/src/app/microlift /tmp/flight
"""
import os, re, subprocess, sys, time

BIN = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "build/src/app/microlift")
OUT = sys.argv[2] if len(sys.argv) > 2 else "."
SOCK = "mltui-pilot-%d" % os.getpid()


def tmux(*args):
    return subprocess.run(["tmux", "-L", SOCK] + list(args), capture_output=True, text=True).stdout


def trimmed_start():
    """The trimmed glide bare microlift starts in: its default scenario (as --help names it),
    airspeed (m/s) and pitch attitude (deg) from the first row of a one-step flight's CSV."""
    usage = subprocess.run([BIN, "--help"], capture_output=True, text=True).stdout
    scenario = re.search(r"\(no command: \S+ (\S+)\)", usage).group(1)
    csv = subprocess.run([BIN, "sim", scenario, "--duration", "0.005", "--csv", "-"],
                         capture_output=True, text=True, check=True).stdout
    rows = [line.split(",") for line in csv.splitlines() if line and not line.startswith("#")]
    head, first = rows[0], rows[1]
    return float(first[head.index("V_mps")]), float(first[head.index("theta_deg")])


def main():
    V0, theta0 = trimmed_start()
    os.makedirs(OUT, exist_ok=True)
    tmux("-f", "/dev/null", "new-session", "-d", "-x", "80", "-y", "24",
         "env TERM=xterm-256color PS1='$ ' bash --norc --noprofile")
    # bare microlift: the terminal flight on the default scenario
    tmux("send-keys", "'%s'; echo EXIT=$?" % BIN, "Enter")
    log = open(os.path.join(OUT, "flight.txt"), "w")
    last_snap, tp, thp = -100.0, time.time(), None
    try:
        while True:
            p = tmux("capture-pane", "-p")
            if "FLIGHT OVER" in p or re.search(r"^EXIT=", p, re.M):
                break
            m = re.search(r"speed\s+([-\d.]+)", p)
            V = float(m.group(1)) if m else None
            m = re.search(r"pitch\s+([-+\d.]+)\s+bank\s+(\d+)([RL ]?)", p)
            th = float(m.group(1)) if m else None
            bank = (float(m.group(2)) * (-1 if m.group(3) == "L" else 1)) if m else 0.0
            m = re.search(r" t\s+([\d.]+) /", p)
            t = float(m.group(1)) if m else 0.0
            keys = []
            if V is not None and th is not None:
                now = time.time()
                q = (th - thp) / (now - tp) if thp is not None and 0 < now - tp < 1 else 0.0
                tp, thp = now, th
                # the trimmed attitude, nose down when fast (deg)
                target = max(-12.0, min(10.0, theta0 + 0.5 * (V - V0)))
                e = th - target + 1.0 * q
                n = int(max(-2, min(2, round(e / 2.0))))
                keys += ["Up"] * n if n > 0 else ["Down"] * (-n)
            if bank > 2:
                keys.append("Left")
            elif bank < -2:
                keys.append("Right")
            if keys:
                tmux("send-keys", *keys)
            if t - last_snap >= 30:
                log.write("=== t %.1f s\n%s\n" % (t, p))
                log.flush()
                last_snap = t
            time.sleep(0.12)
        p = tmux("capture-pane", "-p")
        open(os.path.join(OUT, "final.txt"), "w").write(p)
        print(p)
    finally:
        tmux("send-keys", "q")
        time.sleep(0.5)
        tmux("kill-server")


if __name__ == "__main__":
    main()
