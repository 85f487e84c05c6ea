#!/usr/bin/env python3
"""layers.py - the architecture, checked on the objects themselves.

Every object file of the library and the program is put in one layer; the
symbols each one needs (nm -u) are resolved to the object that defines them
(nm --defined-only), which gives the file-level dependency graph.  Two
properties are asserted, as docs/architecture.md states them:

  - every dependency points to the same layer or one below it (a command may
    call the session layer, the session layer never a command or a view);
  - the graph has no cycle (two files that call each other are one concept
    split in two, or a layer upside down).

Usage: layers.py BUILD_DIR.  Prints "ok - ..." / "not ok - ..." lines."""
import glob
import os
import re
import subprocess
import sys

# lowest first; a file may depend on its own layer and the ones before it
LAYERS = [
    ("core", r"gs|strutil|units|lexer"),
    ("numerics and drivers", r"gear|stiffness|dynamics|integrate|integrate_events|integrate_gsl|integrate_radau|integrate_sample|analysis|ordertrack|workpool|peaks|aafilter|signals|sigset|labels|gnuplot|bearing|tacho|tsa|indicators|filter|envelope|kurtogram|freqint|cepstrum|fitcore"),
    ("model adapter", r"params|gearbox"),
    ("session layer", r"session|session_ops|session_model|session_sets|session_fit|import|import_\w+|export_\w+|views|view_ops|view_\w+|csv|sweep|sweep_\w+"),
    ("commands", r"cmd_\w+|cmdtable|exec|opts|viewtable"),
    ("views", r"shell|tui|tui_\w+|main"),
]


def layer_of(name):
    for i, (_, pattern) in enumerate(LAYERS):
        if re.fullmatch(pattern, name):
            return i
    return None


def nm(args, path):
    out = subprocess.run(["nm"] + args + [path], capture_output=True, text=True, check=True).stdout
    return [line.split()[-1] for line in out.splitlines() if line.strip()]


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    objs = sorted(glob.glob(os.path.join(build, "*.o")))
    names = [os.path.basename(o)[:-2] for o in objs]
    failures = 0

    unclassified = [n for n in names if layer_of(n) is None]
    print(("ok" if not unclassified else "not ok") + " - every object file has a layer")
    if unclassified:
        print("#   no layer for: " + " ".join(unclassified) + " (add it to LAYERS in tests/layers.py)")
        failures += 1

    defined, is_function = {}, set()
    for o, n in zip(objs, names):
        out = subprocess.run(["nm", "--defined-only", o], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            parts = line.split()
            if len(parts) == 3 and parts[1] in "TDBRC":   # global text, data, bss, rodata, common
                defined[parts[2]] = n
                if parts[1] == "T":
                    is_function.add(parts[2])
    # refs: any use of another file's symbol; calls: of its functions.  The
    # command table lists the commands (data) and help reads the table
    # (data): a registry, not two files calling each other, so cycles are
    # looked for in the calls, upward steps in every reference.
    refs = {n: set() for n in names}
    calls = {n: set() for n in names}
    for o, n in zip(objs, names):
        for sym in nm(["-u"], o):
            dst = defined.get(sym)
            if dst and dst != n:
                refs[n].add(dst)
                if sym in is_function:
                    calls[n].add(dst)
    edges = calls

    upward = []
    for src in names:
        for dst in sorted(refs[src]):
            ls, ld = layer_of(src), layer_of(dst)
            if ls is not None and ld is not None and ld > ls:
                upward.append(f"{src} ({LAYERS[ls][0]}) -> {dst} ({LAYERS[ld][0]})")
    print(("ok" if not upward else "not ok") + " - no file calls up into a higher layer")
    for u in upward:
        print("#   " + u)
    failures += bool(upward)

    # Tarjan's strongly connected components
    index, low, stack, on, sccs, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                sccs.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in names:
        if v not in index:
            visit(v)
    print(("ok" if not sccs else "not ok") + " - the file dependency graph has no cycle")
    for c in sccs:
        print("#   cycle: " + " <-> ".join(c))
    failures += bool(sccs)

    # below the commands nothing prints or exits: no standard streams (files
    # they are handed, and documents in memory, are theirs to write)
    quiet = {"printf", "vprintf", "puts", "putchar", "perror", "exit", "stdout", "stderr",
             "__printf_chk", "__vprintf_chk"}
    loud = []
    for o, n in zip(objs, names):
        if layer_of(n) is not None and layer_of(n) <= 3:
            used = quiet.intersection(nm(["-u"], o))
            if used:
                loud.append(f"{n}: {' '.join(sorted(used))}")
    print(("ok" if not loud else "not ok") + " - below the commands no file prints to a standard stream or exits")
    for l in loud:
        print("#   " + l)
    failures += bool(loud)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
