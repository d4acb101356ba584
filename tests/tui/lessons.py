#!/usr/bin/env python3
"""lessons.py BIN MODE: fly the built-in lessons in a real terminal (tmux, 80x24) as a pilot
at the keyboard does: read the screen (capture-pane), press keys (send-keys).

MODE pilot: the technique of each lesson, the same rules as tests/tui/test_lessons.c (bank
and heading by aileron, the slip ball by rudder, speed by elevator, or the ghost's stick),
from the readouts on the screen, about eight times a second; every lesson must end PASSED.
MODE hands-off: start each lesson, touch nothing (time x8), every lesson must end NOT PASSED.
MODE newcomer: lessons 1-3 flown by the Newcomer's rules below (a careful first-timer: late,
coarse, one press at a time, as an instructor teaches), each must end PASSED.
Then `microlift lessons` must show the results (kept under XDG_DATA_HOME, a scratch folder).
Exit status 0 when all is as it must be. Wall time: about the lessons' simulated time.
"""
import csv, os, re, subprocess, sys, tempfile, time

BIN = os.path.abspath(sys.argv[1])
MODE = sys.argv[2]
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SOCK = "mltui-lessons-%s-%d" % (MODE, os.getpid())
XDG = tempfile.mkdtemp(prefix="mltui-xdg-")
# trying the newcomer's rules out: ML_NEWCOMER_FAST=N flies at time x2^N, ML_NEWCOMER_LESSONS
# the lessons flown (default 1,2,3)
FAST = int(os.environ.get("ML_NEWCOMER_FAST", "0"))
LOG = os.environ.get("ML_NEWCOMER_LOG")
LESSONS = [int(x) for x in os.environ.get("ML_NEWCOMER_LESSONS", "1,2,3").split(",")]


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
        s["beta"] = num(p, r"slip z\(.{9}\)x\s+([-+]?\d+(?:\.\d+)?)", 0.0)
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


class Newcomer:
    """A careful newcomer, as a glider instructor teaches one (lessons 1-3): a bank target of
    15 deg in lesson 1's turns, at most 10 for a heading (lessons 2, 3), past 18 the stick
    full off-bank; the roll stopped early with opposite aileron, off-bank aileron held in a
    turn (a slow turn steepens by itself), gentle stick (12 deg) unless the bank will not
    come; the feet with the stick, into the turn, and on the string's head; the start's pitch
    attitude held (not the airspeed chased); each control put back as its cause goes away
    (the wanted stick, pedal and elevator are positions, not sums). Late and coarse: each decision
    reads the screen as it was DELAY simulated seconds before, one decision every EVERY s,
    one key press for the stick hand (an arrow) and one for the feet (z or x) at most. No sums
    over time: the stick stays where it was put, and the next press follows what the screen
    shows then. Lessons 2 and 3 cross the band at the start's speed, 1.3 V_S. The clock is the screen's simulated time, so the pilot's reactions keep their
    timing when a loaded machine slows the terminal down (they then only come later)."""

    DELAY, EVERY = 0.4, 0.25

    def __init__(self, lesson, look):
        self.lesson, self.look = lesson, look
        self.seen = []  # (t, state), in simulated time order
        self.next_t = self.next_pitch = 0.0
        self.pitch0 = self.elev0 = None  # the start's pitch attitude and elevator
        self.presses = 0
        self.worst_bank = 0.0

    def at(self, t):
        """the state the screen showed at simulated time t (the latest not after it)"""
        best = None
        for tt, s in self.seen:
            if tt <= t + 1e-9:
                best = s
            else:
                break
        return best

    def bank_target(self, s):
        t = s["t"]
        if self.lesson == 1:  # 16 left, reverse to 16 right, level
            return -15.0 if t < 20 else 15.0 if t < 40 else 0.0
        # heading 000: bank with the heading error, rolled out early (the heading the turn
        # will reach while the bank comes off), 15 deg at most
        hdg = s["hdg"] + s["turn"] * 5.0  # the roll-out takes some 5 s at this roll rate
        e = (0.0 - hdg + 540.0) % 360.0 - 180.0
        return max(-10.0, min(10.0, 0.2 * e))

    def step(self, p):
        s = self.look(p)
        if not self.seen or s["t"] > self.seen[-1][0]:
            self.seen.append((s["t"], s))
        now = s["t"]
        self.worst_bank = max(self.worst_bank, abs(s["bank"]))
        if now + 1e-9 < self.next_t:
            return []
        self.next_t = now + self.EVERY
        d = self.at(now - self.DELAY)  # what the pilot takes in now
        b = self.at(now - self.DELAY - 0.6)  # and what it was a moment before that
        if d is None or b is None or d["t"] - b["t"] < 0.3:
            return []
        dt = d["t"] - b["t"]
        p_rate = (d["bank"] - b["bank"]) / dt
        beta_rate = (d["beta"] - b["beta"]) / dt
        v_rate = (d["V"] - b["V"]) / dt
        pitch_rate = (d["pitch"] - b["pitch"]) / dt
        keys = []
        # the stick hand: the bank first. The stick wanted: towards the bank target, off
        # again while the roll still goes on (the roll stopped early), and in a turn a little
        # off-bank aileron for each degree of bank (a slow turn steepens by itself)
        target = self.bank_target(d)
        # where the hands and feet are the pilot knows now (the CONTROLS box of the last look)
        stick, pedal = -s["da"], -s["dr"]  # deg, right stick and right pedal positive
        want = 1.5 * (target - d["bank"]) - 1.5 * p_rate - 0.6 * d["bank"]
        # gently (12 deg of stick: adverse yaw grows with it, and the feet keep up); if the
        # bank will not come (5 deg or more to go, under 1 deg/s towards it): up to full
        err = target - d["bank"]
        stuck = abs(err) > 5.0 and p_rate * err < 1.0 * abs(err)
        lim_r = 20.0 if stuck and err > 0 else 12.0
        lim_l = 20.0 if stuck and err < 0 else 12.0
        want = max(-lim_l, min(lim_r, want))
        if abs(d["bank"]) > 18.0 and d["bank"] * p_rate >= 0:  # too steep: off-bank now
            want = -20.0 if d["bank"] > 0 else 20.0
        hand = None
        if want > stick + 1.5:
            hand = "Right"
        elif want < stick - 1.5:
            hand = "Left"
        if hand:
            keys.append(hand)
            stick += {"Right": 2.0, "Left": -2.0}.get(hand, 0.0)
            hand = None
        if now >= self.next_pitch:  # the pitch: the start's attitude held, the elevator
            # a little from its trimmed place for each degree off and for the nose's motion,
            # and back when the nose is back (chasing the airspeed feeds the phugoid); a
            # press every half second at most (a stick moves both ways at once: the arrows
            # for the bank and the pitch are two presses)
            if self.pitch0 is None:
                self.pitch0, self.elev0 = d["pitch"], d["de"]
            push = self.elev0 + 0.15 * (d["pitch"] - self.pitch0) + 0.15 * pitch_rate
            if push > s["de"] + 0.4:
                hand = "Up"
            elif push < s["de"] - 0.4:
                hand = "Down"
            if hand:
                self.next_pitch = now + 0.5
        if hand:
            keys.append(hand)
        # the feet: with the stick (adverse yaw: each degree of aileron wants about one of
        # rudder on its side), into the turn (a slow turn needs inside rudder held, about a
        # degree for each of bank), and on the string's head (beta > 0: air from the right,
        # its tail blown left: right pedal)
        beta_ahead = d["beta"] + beta_rate * 0.4
        want_pedal = max(-25.0, min(25.0, stick + d["bank"] + 1.5 * beta_ahead))
        if want_pedal > pedal + 2.0:
            keys.append("x")
        elif want_pedal < pedal - 2.0:
            keys.append("z")
        self.presses += len(keys)
        if LOG:
            print("   t %5.1f seen %5.1f bank %4.0f->%4.0f p %+5.1f beta %+5.1f V %4.1f pitch %+4.1f "
                  "hdg %3.0f ail %+5.1f rud %+5.1f elev %+4.1f %s" %
                  (now, d["t"], d["bank"], target, p_rate, d["beta"], d["V"], d["pitch"], d["hdg"],
                   d["da"], d["dr"], d["de"], " ".join(keys)))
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
    if MODE == "newcomer":
        pilot = Newcomer(order, pilot.look)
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
    if MODE == "newcomer" and FAST:
        tmux("send-keys", *["+"] * FAST)  # trying rules out: time x2 each (the pilot's clock
        # is the screen's simulated time)
    deadline = time.time() + 400
    while time.time() < deadline:
        p = tmux("capture-pane", "-p")
        if "FLIGHT OVER" in p:
            break
        if MODE in ("pilot", "newcomer"):
            keys = pilot.step(p)
            if keys:
                tmux("send-keys", *keys)
        time.sleep(0.04 if MODE == "newcomer" else 0.12)
    if MODE == "newcomer":
        print("  newcomer: %d presses, steepest bank seen %.0f deg" %
              (pilot.presses, pilot.worst_bank))
    time.sleep(1.0)  # the result box drawn whole (a loaded machine draws it slowly)
    p = tmux("capture-pane", "-p")
    # the verdict and its value, the box's rows joined (at 80 columns the line wraps)
    box = p
    rows = p.splitlines()
    for i, row in enumerate(rows):
        left = row.find("+ FLIGHT OVER")
        right = row.find("+", left + 1) if left >= 0 else -1
        if right > left >= 0:
            box = " ".join(r[left + 1:right].strip() for r in rows[i + 1:])
            break
    m = re.search(r"LESSON (PASSED|NOT PASSED): (.*?\))", box)
    tmux("send-keys", "q")
    deadline = time.time() + 20
    while not re.search(r"^EXIT=", tmux("capture-pane", "-p"), re.M) and time.time() < deadline:
        time.sleep(0.2)
    # the summary fly prints (the score's parts, time and energy outside the data)
    summary = " ".join(l.strip() for l in tmux("capture-pane", "-p").splitlines()
                       if l.startswith(("lesson ", "score ", "warning", " ")) or "outside" in l)
    if m and m.group(1) != ("NOT PASSED" if MODE == "hands-off" else "PASSED"):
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
        if MODE == "newcomer":  # the first three lessons: turns, crossing, square on
            names = [(o, n) for o, n in names if int(o) in LESSONS]
        for order, name in names:
            verdict, detail = fly(name, int(order))
            want = "NOT PASSED" if MODE == "hands-off" else "PASSED"
            print("%-22s %-9s %s: %s" % (name, MODE, verdict, detail[:70] if verdict else "?"))
            if verdict != want:
                ok = False
                if not verdict:
                    print(detail)
        out = subprocess.run([BIN, "lessons"], capture_output=True, text=True,
                             env=dict(os.environ, XDG_DATA_HOME=XDG)).stdout
        shown = len(re.findall(r"best: .* in 1 flight: %s" %
                               ("not passed yet" if MODE == "hands-off" else "PASSED"), out))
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
