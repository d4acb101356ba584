#!/usr/bin/env python3
"""The simulation library's layers, checked in its sources and in its object files.

src/sim is four folders, each a layer that may use only itself and the layers below it:
core < io < flight < analyses. This checks, for every file of a layer:

  includes  each #include "..." names a header of its own layer or a lower one (a public part
            header include/microlift/<layer>/*.h, or a private header of a layer's folder);
            the umbrella microlift.h is for the library's users, not for its own files;
  symbols   each symbol an object file needs from the library is defined by an object of its
            own layer or a lower one (nm's view, so a call through a prototype written by hand
            is caught as well as an include);
  headers   each function a public part header of a layer declares is defined in that layer;
  folders   every source file of the library lives in a layer's folder.

Usage: check_sim_layers.py SRC_SIM NM OBJECT...    (the objects of the mlsim target)
       check_sim_layers.py --self-test             (the checks catch planted violations)
Exits 0 when the layers hold, 1 with one line per violation otherwise.
"""
import os
import re
import subprocess
import sys
import tempfile

LAYERS = ["core", "io", "flight", "analyses"]
RANK = {name: k for k, name in enumerate(LAYERS)}
# private headers that are not named after their layer
PRIVATE = {"inifile.h": "io", "embedded.h": "io"}


def strip_comments(text):
    return re.sub(r"/\*.*?\*/", "", text, flags=re.S)


def header_layer(src, including_dir, name):
    """The layer of the header an #include "name" in including_dir reaches, or None."""
    m = re.match(r"microlift/(\w+)/[\w.]+\.h$", name)
    if m:
        return m.group(1) if m.group(1) in RANK else None
    if name in PRIVATE:
        return PRIVATE[name]
    m = re.match(r"internal_(\w+)\.h$", name)
    if m and m.group(1) in RANK:
        return m.group(1)
    if os.path.exists(os.path.join(including_dir, name)):
        return os.path.basename(including_dir)
    return None


def layer_files(src):
    """(layer, path) of every source and header of the library's layers."""
    for layer in LAYERS:
        for root in (os.path.join(src, layer), os.path.join(src, "include", "microlift", layer)):
            if not os.path.isdir(root):
                continue
            for f in sorted(os.listdir(root)):
                if f.endswith((".c", ".h")):
                    yield layer, os.path.join(root, f)


def check_includes(src):
    bad = []
    for layer, path in layer_files(src):
        rel = os.path.relpath(path, src)
        for n, line in enumerate(open(path, encoding="utf-8"), 1):
            m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
            if not m:
                continue
            name = m.group(1)
            if name == "microlift.h":
                bad.append(f"{rel}:{n}: includes the umbrella microlift.h (name the part headers)")
                continue
            target = header_layer(src, os.path.dirname(path), name)
            if target is None:
                bad.append(f"{rel}:{n}: includes {name}, which is no header of a layer")
            elif RANK[target] > RANK[layer]:
                bad.append(f"{rel}:{n}: {layer} includes {name} of the {target} layer above it")
    return bad


def check_folders(src):
    bad = []
    for f in sorted(os.listdir(src)):
        if f.endswith(".c"):
            bad.append(f"{f}: a source file outside the layers' folders")
    return bad


def object_layer(path):
    """The layer of an object file from its path (.../mlsim.dir/<layer>/x.c.o); the generated
    table of embedded files belongs to io."""
    parts = os.path.normpath(path).split(os.sep)
    for p in reversed(parts[:-1]):
        if p in RANK:
            return p
    if os.path.basename(path).startswith("embedded."):
        return "io"
    return None


def read_symbols(nm, objects):
    """{object: (defined set, undefined set)} from nm."""
    table = {}
    for o in objects:
        out = subprocess.run([nm, o], capture_output=True, text=True, check=True).stdout
        defined, undefined = set(), set()
        for line in out.splitlines():
            f = line.split()
            if len(f) == 2 and f[0] == "U":
                undefined.add(f[1])
            elif len(f) == 3 and f[1] in "TDRBCGSV":
                defined.add(f[2])
        table[o] = (defined, undefined)
    return table


def check_symbols(table):
    bad, where = [], {}
    for o, (defined, _) in table.items():
        for s in defined:
            where[s] = o
    for o, (_, undefined) in sorted(table.items()):
        lay = object_layer(o)
        if lay is None:
            bad.append(f"{o}: an object of no layer")
            continue
        for s in sorted(undefined):
            if s in where:
                target = object_layer(where[s])
                if target and RANK[target] > RANK[lay]:
                    bad.append(f"{os.path.basename(o)} ({lay}) uses {s} of "
                               f"{os.path.basename(where[s])} ({target}), a layer above it")
    return bad, where


def check_headers(src, where):
    bad = []
    decl = re.compile(r"^[A-Za-z][^;(]*?\b((?:ml|mlu)_\w+)\s*\(", re.M)
    for layer in LAYERS:
        root = os.path.join(src, "include", "microlift", layer)
        if not os.path.isdir(root):
            continue
        for f in sorted(os.listdir(root)):
            text = strip_comments(open(os.path.join(root, f), encoding="utf-8").read())
            for m in decl.finditer(text):
                name = m.group(1)
                line = text[: m.start()].count("\n") + 1
                if line and text.splitlines()[line - 1].lstrip().startswith(("typedef", "static")):
                    continue
                if name in where:
                    target = object_layer(where[name])
                    if target != layer:
                        bad.append(f"include/microlift/{layer}/{f}: declares {name}, defined in "
                                   f"{os.path.basename(where[name])} of the {target} layer")
    return bad


def run(src, nm, objects):
    bad = check_folders(src) + check_includes(src)
    table = read_symbols(nm, objects)
    sym_bad, where = check_symbols(table)
    bad += sym_bad + check_headers(src, where)
    return bad


def self_test():
    """Plant one violation of each kind in a small tree and check that each is reported: a
    checker that passes everything would pass here too, so this is what shows it can fail."""
    with tempfile.TemporaryDirectory() as d:
        src = os.path.join(d, "sim")
        for layer in LAYERS:
            os.makedirs(os.path.join(src, layer))
            os.makedirs(os.path.join(src, "include", "microlift", layer))
        w = lambda p, t: open(os.path.join(src, p), "w").write(t)
        w("include/microlift/core/a.h", "int ml_a(void);\nint ml_b(void);\n")
        w("include/microlift/io/b.h", "int ml_io(void);\n")
        w("core/a.c", '#include "microlift/core/a.h"\nint ml_a(void) { return 0; }\n')
        w("core/bad.c", '#include "microlift/io/b.h"\n#include "microlift.h"\n')
        w("stray.c", "")
        # objects: core/a.o uses io's ml_io; io/b.o defines ml_io and ml_b (declared in core)
        objs = {}
        for name, code in [("core/a.c", "extern int ml_io(void);\nint ml_a(void){return ml_io();}\n"),
                           ("io/b.c", "int ml_io(void){return 1;}\nint ml_b(void){return 2;}\n")]:
            c = os.path.join(d, "obj", name)
            os.makedirs(os.path.dirname(c), exist_ok=True)
            open(c, "w").write(code)
            subprocess.run(["cc", "-c", c, "-o", c + ".o"], check=True)
            objs[name] = c + ".o"
        bad = run(src, "nm", list(objs.values()))
        want = ["stray.c: a source file outside",
                "core/bad.c:1: core includes microlift/io/b.h",
                "core/bad.c:2: includes the umbrella",
                "a.c.o (core) uses ml_io of b.c.o (io)",
                "declares ml_b, defined in b.c.o of the io layer"]
        missing = [x for x in want if not any(x in b for b in bad)]
        for x in missing:
            print(f"self-test: the violation '{x}' was not reported", file=sys.stderr)
        if len(bad) != len(want):
            print(f"self-test: {len(bad)} reports for {len(want)} planted:\n  " + "\n  ".join(bad),
                  file=sys.stderr)
            return 1
        return 1 if missing else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    bad = run(argv[1], argv[2], argv[3:])
    for b in bad:
        print(b)
    if not bad:
        print(f"layers hold: {len(argv) - 3} objects, layers {' < '.join(LAYERS)}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
