#!/usr/bin/env python3
"""lessons.py BIN MODE: fly the built-in lessons in a real terminal (tmux, 80x24) as a pilot
at the keyboard does: read the screen (capture-pane), press keys (send-keys).

MODE pilot: the technique of each lesson, the same rules as tests/tui/test_lessons.c (bank
and heading by aileron, the slip ball by rudder, speed by elevator, or the ghost's stick),
from the readouts on the screen, about eight times a second; every lesson must end PASSED.
MODE hands-off: start each lesson, touch nothing (time x8), every lesson must end NOT PASSED.
Then `microlift lessons` must show the results (kept under XDG_DATA_HOME, a scratch folder).
Exit status 0 when all is as it must be. Wall time: about the lessons' simulated time.
"""
import csv, os, re, subprocess, sys, tempfile, time

BIN = os.path.abspath(sys.argv[1])
MODE = sys.argv[2]
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SOCK = "mltui-lessons-%s-%d" % (MODE, os.getpid())
XDG = tempfile.mkdtemp(prefix="mltui-xdg-")


def tmux(*args):
    return subprocess.run(["tmux", "-L", SOCK] + list(args), capture_output=True, text=True).stdout


def num(p, pattern, default=None):
    m = re.search(pattern, p)
    return float(m.group(1)) if m else default


def law_of(path):
    """the sampled rows of an optimize law file (t, de, da, dr), for linear interpolation"""
    rows, tables = [], 0
    for line in open(path):
        if line.startswith("t_s,"):
            tables += 1
            rows = []
            continue
        if line.startswith("#") or not line.strip():
            continue
        rows.append([float(x) for x in line.split(",")])
    return rows


def law_at(rows, t):
    if t <= rows[0][0]:
        return rows[0][1:]
    for a, b in zip(rows, rows[1:]):
        if a[0] <= t <= b[0]:
            w = (t - a[0]) / (b[0] - a[0]) if b[0] > a[0] else 0.0
            return [a[k] + w * (b[k] - a[k]) for k in (1, 2, 3)]
    return rows[-1][1:]


def keys_to(now, want, step, more, less):
    n = int(round((want - now) / step))
    return [more] * n if n > 0 else [less] * (-n)


class Pilot:
    def __init__(self, lesson, law):
        self.lesson, self.law = lesson, law
        self.last = None  # (wall time, bank, V)
        self.vint = 0.0
        self.pint = 0.0  # lesson 1: the pedal's sum of the slip
        self.lead = 0.25  # s: how far ahead of the screen's time to read the ghost's law

    def look(self, p):
        s = {}
        s["t"] = num(p, r" t\s+([\d.]+) /", 0.0)
        m = re.search(r"bank\s+(\d+)([RL ]?)", p)
        s["bank"] = float(m.group(1)) * (-1 if m and m.group(2) == "L" else 1) if m else 0.0
        s["pitch"] = num(p, r"pitch\s+([-+]?\d+(?:\.\d+)?)", 0.0)
        s["hdg"] = num(p, r"HDG (\d+)", 0.0)
        s["beta"] = num(p, r"slip \(.{11}\)\s+([-+]?\d+(?:\.\d+)?)", 0.0)
        s["turn"] = num(p, r"turn \[.{11}\]\s+([-+]?\d+(?:\.\d+)?)", 0.0)
        s["V"] = num(p, r"speed\s+([\d.]+)", 10.0)
        s["de"] = num(p, r"elev\s+([-+]?\d+(?:\.\d+)?)", 0.0)
        s["da"] = num(p, r"ail\s+([-+]?\d+(?:\.\d+)?)", 0.0)
        s["dr"] = num(p, r"rudder\s+([-+]?\d+(?:\.\d+)?)", 0.0)
        s["trim"] = num(p, r"trim ([-+]?\d+(?:\.\d+)?)", 0.0)
        return s

    def bank(self, s, phi_want, p_rate):
        want = max(-20, min(20, 0.8 * (phi_want - s["bank"]) - 0.4 * p_rate))
        return keys_to(-s["da"], want, 2.0, "Right", "Left")

    def heading(self, s, psi_want, k, p_rate, ball):
        e = (psi_want - s["hdg"] + 540.0) % 360.0 - 180.0
        keys = self.bank(s, max(-15, min(15, k * e - 1.2 * s["turn"])), p_rate)
        if ball:
            want = max(-25, min(25, 0.8 * (-s["da"]) + 1.5 * s["beta"]))
            keys += keys_to(-s["dr"], want, 2.5, "x", "z")
        return keys

    def speed(self, s, v_want, vdot):
        self.vint = max(-8, min(12, self.vint + 0.05 * (s["V"] - v_want)))
        want = max(-8, min(12, self.vint + 1.2 * (s["V"] - v_want) + 3.0 * vdot))
        return keys_to(s["trim"] - s["de"], want, 0.5, "Down", "Up")

    def step(self, p):
        s = self.look(p)
        now = time.time()
        p_rate, vdot = 0.0, 0.0
        if self.last and 0.02 < now - self.last[0] < 1.0:
            p_rate = (s["bank"] - self.last[1]) / (now - self.last[0])
            vdot = (s["V"] - self.last[2]) / (now - self.last[0])
        self.last = (now, s["bank"], s["V"])
        L = self.lesson
        if L == 1:  # bank 15 left, reverse to 15 right, level; the string centred by the feet
            want = -15.0 if s["t"] < 20 else 15.0 if s["t"] < 40 else 0.0
            ail = max(-20, min(20, 2.0 * (want - s["bank"]) - 1.2 * p_rate))
            keys = keys_to(-s["da"], ail, 2.0, "Right", "Left")
            self.pint = max(-25, min(25, self.pint + 4.0 * s["beta"] * 0.12))
            ped = max(-25, min(25, 2.0 * s["beta"] + self.pint))
            return keys + keys_to(-s["dr"], ped, 2.5, "x", "z") + self.speed(s, 12.0, vdot)
        if L in (2, 3):
            return self.heading(s, 0.0, 0.3, p_rate, True) + self.speed(s, 11.0, vdot)
        if L == 4:
            keys = ["z"] if -s["dr"] > -5.0 else []
            return keys + self.heading(s, 0.0, 0.5, p_rate, False)
        if L == 5:
            return self.speed(s, 10.0, vdot) + self.bank(s, 0.0, p_rate)
        de, da, dr = law_at(self.law, s["t"] + self.lead)  # the ghost's stick, a moment ahead
        keys = keys_to(s["trim"] - s["de"], s["trim"] - de, 0.5, "Down", "Up")
        keys += keys_to(-s["da"], -da, 2.0, "Right", "Left")
        keys += keys_to(-s["dr"], -dr, 2.5, "x", "z")
        return keys


def fly_stepped(pilot, steps=10):
    pilot.lead = 0.5 * steps * 0.005  # the stick set now holds over the next steps
    while True:
        p = tmux("capture-pane", "-p")
        if "FLIGHT OVER" in p:
            return
        t0 = pilot.look(p)["t"]
        keys = pilot.step(p)
        tmux("send-keys", *(keys + ["n"] * steps))
        deadline = time.time() + 20
        while time.time() < deadline:
            p = tmux("capture-pane", "-p")
            if "FLIGHT OVER" in p or num(p, r" t\s+([\d.]+) /", 0.0) >= t0 + steps * 0.005 - 1e-6:
                break
            time.sleep(0.02)


def fly(name, order):
    tmux("send-keys", "clear; XDG_DATA_HOME='%s' '%s' fly %s; echo EXIT=$?" % (XDG, BIN, name),
         "Enter")
    deadline = time.time() + 30
    while "LESSON %d" % order not in tmux("capture-pane", "-p"):
        if time.time() > deadline:
            return None, "no lesson screen"
        time.sleep(0.2)
    law = None
    if order >= 6:
        law = law_of(os.path.join(ROOT, "assets", "ghosts", "%s.csv" % name))
    pilot = Pilot(order, law)
    if MODE == "pilot" and law:
        # the ghost starts at full deflections: pause at once, set the stick, fly on
        tmux("send-keys", "Enter", "Space")
        deadline = time.time() + 20
        while "PAUSED" not in tmux("capture-pane", "-p") and time.time() < deadline:
            time.sleep(0.05)
        keys = pilot.step(tmux("capture-pane", "-p"))
        if keys:
            tmux("send-keys", *keys)
        time.sleep(0.3)
        # following a fast law, a pilot at the keyboard is as good as his reaction; to make
        # the test independent of the machine's load, fly on paused, 10 steps (50 ms) at a
        # time with n, reading the screen and setting the stick between them
        fly_stepped(pilot)
    else:
        tmux("send-keys", "Enter")  # the task read: fly
    if MODE == "hands-off":
        tmux("send-keys", "+", "+", "+")
    deadline = time.time() + 200
    while time.time() < deadline:
        p = tmux("capture-pane", "-p")
        if "FLIGHT OVER" in p:
            break
        if MODE == "pilot":
            keys = pilot.step(p)
            if keys:
                tmux("send-keys", *keys)
        time.sleep(0.12)
    p = tmux("capture-pane", "-p")
    m = re.search(r"LESSON (PASSED|NOT PASSED): (.*?\))", p)
    tmux("send-keys", "q")
    deadline = time.time() + 20
    while not re.search(r"^EXIT=", tmux("capture-pane", "-p"), re.M) and time.time() < deadline:
        time.sleep(0.2)
    # the summary fly prints (the score's parts, time and energy outside the data)
    summary = " ".join(l.strip() for l in tmux("capture-pane", "-p").splitlines()
                       if l.startswith(("lesson ", "score ", "warning", " ")) or "outside" in l)
    if m and m.group(1) != ("PASSED" if MODE == "pilot" else "NOT PASSED"):
        print("  " + summary[:400])
    return (m.group(1), m.group(2).strip()) if m else (None, p)


def main():
    tmux("-f", "/dev/null", "new-session", "-d", "-x", "80", "-y", "24",
         "env TERM=xterm-256color PS1='$ ' bash --norc --noprofile")
    ok = True
    try:
        out = subprocess.run([BIN, "lessons"], capture_output=True, text=True,
                             env=dict(os.environ, XDG_DATA_HOME=XDG)).stdout
        names = re.findall(r"^(\d+)\. (\S+)", out, re.M)
        if len(names) < 7:
            print("FAIL: lessons lists %d lessons" % len(names))
            return 1
        for order, name in names:
            verdict, detail = fly(name, int(order))
            want = "PASSED" if MODE == "pilot" else "NOT PASSED"
            print("%-22s %-9s %s: %s" % (name, MODE, verdict, detail[:70] if verdict else "?"))
            if verdict != want:
                ok = False
                if not verdict:
                    print(detail)
        out = subprocess.run([BIN, "lessons"], capture_output=True, text=True,
                             env=dict(os.environ, XDG_DATA_HOME=XDG)).stdout
        shown = len(re.findall(r"best: .* in 1 flight: %s" % ("PASSED" if MODE == "pilot" else "not passed yet"), out))
        if shown != len(names):
            print("FAIL: microlift lessons shows %d results of %d:\n%s" % (shown, len(names), out))
            ok = False
    finally:
        tmux("kill-server")
        sock = os.path.join(os.environ.get("TMUX_TMPDIR", "/tmp"), "tmux-%d" % os.getuid(), SOCK)
        if os.path.exists(sock):
            os.remove(sock)
        subprocess.run(["rm", "-rf", XDG])
    print("ok" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
