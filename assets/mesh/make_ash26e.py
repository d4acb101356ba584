#!/usr/bin/env python3
"""Writes ash26e.obj: a low-poly ASH-26E-like sailplane (18 m tapered wing, ~7 m fuselage,
T-tail). Body axes: x forward, y right wing, z down, metres, origin at the c.g.

Each part is a loft of closed cross sections; faces are wound outward (checked against the
local axis of the loft), so the renderer can light them with one-sided normals.
Run: python3 assets/mesh/make_ash26e.py > assets/mesh/ash26e.obj
"""
import math

verts, faces = [], []  # faces: (material, [vertex indices])


def add_v(p):
    verts.append(p)
    return len(verts)


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def centroid(ps):
    return [sum(p[i] for p in ps) / len(ps) for i in range(3)]


def face(mat, ids, inside):
    """Add a face, wound so that its normal points away from the point inside."""
    ps = [verts[i - 1] for i in ids]
    n = cross(sub(ps[1], ps[0]), sub(ps[2], ps[0]))
    if dot(n, sub(centroid(ps), inside)) < 0:
        ids = ids[::-1]
    faces.append((mat, ids))


def loft(sections, mats, cap=True):
    """sections: list of rings (same point count); mats[i]: material between ring i and i+1."""
    rings = [[add_v(p) for p in ring] for ring in sections]
    cents = [centroid(r) for r in sections]
    n = len(sections[0])
    for s in range(len(sections) - 1):
        axis = centroid([cents[s], cents[s + 1]])
        for k in range(n):
            a, b = rings[s][k], rings[s][(k + 1) % n]
            c, d = rings[s + 1][(k + 1) % n], rings[s + 1][k]
            face(mats[s], [a, b, c, d], axis)
    if cap:
        for s, other in ((0, 1), (len(sections) - 1, len(sections) - 2)):
            face(mats[min(s, len(mats) - 1)], rings[s], cents[other])


def airfoil(x_le, chord, y, z, thick=0.13):
    """Hexagonal airfoil section at span station y: points in the x-z plane."""
    t = thick * chord
    return [[x_le, y, z], [x_le - 0.25 * chord, y, z - 0.55 * t],
            [x_le - 0.6 * chord, y, z - 0.35 * t], [x_le - chord, y, z],
            [x_le - 0.6 * chord, y, z + 0.2 * t], [x_le - 0.25 * chord, y, z + 0.35 * t]]


def fin_section(x_le, chord, z, thick=0.12):
    """Symmetric section of the fin at height z: points in the x-y plane."""
    t = thick * chord
    return [[x_le, 0, z], [x_le - 0.3 * chord, 0.5 * t, z], [x_le - chord, 0, z],
            [x_le - 0.3 * chord, -0.5 * t, z]]


# wing: double trapezoid, 18 m span, 3 deg dihedral, shoulder wing
dihedral = math.radians(3.0)
stations = [(0.0, 0.95, 0.28), (5.0, 0.78, 0.22), (8.4, 0.46, 0.11), (9.0, 0.32, 0.06)]
for side in (1, -1):
    secs = []
    for y, c, sweep in stations:
        secs.append(airfoil(0.28 - sweep * 0.2, c, side * y, -0.28 - y * math.tan(dihedral)))
    loft(secs, ["body", "body", "trim"])

# fuselage: a loft of octagons from the nose to the tail boom (~7 m)
fus = [(2.05, 0.02, 0.0), (1.85, 0.22, -0.02), (1.4, 0.33, -0.05), (0.6, 0.36, -0.05),
       (-0.4, 0.30, -0.08), (-1.6, 0.17, -0.14), (-3.4, 0.11, -0.2), (-4.95, 0.07, -0.24)]
rings = []
for x, r, zc in fus:
    ring = []
    for k in range(8):
        a = 2 * math.pi * (k + 0.5) / 8
        ring.append([x, r * math.sin(a), zc - 1.1 * r * math.cos(a)])
    rings.append(ring)
loft(rings, ["body"] * 7)

# canopy: a flat dark blister on the pod
can = []
for x, w, top in ((1.75, 0.10, 0.27), (1.25, 0.27, 0.44), (0.45, 0.26, 0.44), (-0.15, 0.08, 0.35)):
    can.append([[x, -w, -0.26], [x, -0.6 * w, -top], [x, 0.6 * w, -top], [x, w, -0.26]])
loft(can, ["canopy"] * 3)

# fin and rudder (T-tail): 1.25 m high, swept
loft([fin_section(-3.95, 1.0, -0.3), fin_section(-4.35, 0.72, -1.55)], ["body"])
# tailplane on top of the fin: 2.8 m span
for side in (1, -1):
    loft([airfoil(-4.30, 0.62, 0.0, -1.58, 0.10), airfoil(-4.45, 0.38, side * 1.4, -1.58, 0.10)],
         ["body"])
# red fin tip band
loft([fin_section(-4.27, 0.78, -1.35, 0.15), fin_section(-4.34, 0.73, -1.56, 0.15)], ["trim"])

print("# ash26e.obj: low-poly ASH-26E-like sailplane for the microlift renderer.")
print("# Body axes: x forward, y right wing, z down; metres; origin at the c.g.")
print("# Written by make_ash26e.py in this folder. Materials: body, trim, canopy.")
for v in verts:
    print("v %.4f %.4f %.4f" % tuple(v))
mat = None
for m, ids in faces:
    if m != mat:
        print("usemtl %s" % m)
        mat = m
    print("f " + " ".join(str(i) for i in ids))
