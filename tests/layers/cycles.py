"""Prints the call cycles between object files: FILE -> FILE when the first
calls a function the second defines (nm: undefined in one, defined text in
the other), and every strongly connected group of more than one file.  With
--root DIR the same is done for the modules: an object in a folder under DIR
belongs to that folder's module (core/sim/, core/design/, ...), one at DIR's
top is a module of its own, so that a cycle through several files of two
modules is found even when no two files call each other in one.

Usage: python3 cycles.py [--root DIR] OBJECT...  Prints one line a cycle
("a.o b.o", or "modules: sim/ design/"); nothing when the calls form no
cycle.
"""
import os
import subprocess
import sys


def symbols(obj):
    out = subprocess.run(["nm", obj], capture_output=True, text=True,
                         check=True).stdout
    defined, used = set(), set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1] in "TW":
            defined.add(parts[2])
        elif len(parts) == 2 and parts[0] == "U":
            used.add(parts[1])
    return defined, used


def cycles(edges, nodes):
    """Tarjan's strongly connected components of more than one node."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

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
            group = []
            while True:
                w = stack.pop()
                on.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                out.append(sorted(group))

    for v in nodes:
        if v not in index:
            visit(v)
    return out


def module(obj, root):
    """The folder under root holding obj ("sim/"), or obj itself."""
    rel = os.path.relpath(obj, root)
    head = rel.split(os.sep)[0]
    return head + "/" if head != rel and head != ".." else obj


def main():
    args = sys.argv[1:]
    root = None
    if args[:1] == ["--root"]:
        root, args = args[1], args[2:]
    table = {o: symbols(o) for o in args}
    owner = {s: o for o, (defined, _) in table.items() for s in defined}
    edges = {o: sorted({owner[s] for s in used if s in owner and owner[s] != o})
             for o, (_, used) in table.items()}
    for group in cycles(edges, args):
        print(" ".join(group))
    if root is None:
        return
    of = {o: module(o, root) for o in args}
    modules = sorted(set(of.values()))
    medges = {m: set() for m in modules}
    for o, targets in edges.items():
        medges[of[o]].update(of[t] for t in targets if of[t] != of[o])
    for group in cycles({m: sorted(e) for m, e in medges.items()}, modules):
        print("modules: " + " ".join(group))


main()
