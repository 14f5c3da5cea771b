#!/usr/bin/env python3
"""Import circles between the files of each crate: a file uses another when it names a path
(crate::a::b, super::x, self::x) that resolves to that file's module. Prints each strongly
connected component of more than one file and exits 1 when there is one.
Usage: scripts/circles.py SRC_DIR... (CI: src crates/*/src)"""
import os, re, sys
from collections import defaultdict

def modules(src):
    """module path tuple -> file"""
    out = {}
    for root, _, files in os.walk(src):
        for f in files:
            if not f.endswith('.rs'): continue
            p = os.path.join(root, f)
            rel = os.path.relpath(p, src)[:-3].split(os.sep)
            if rel[-1] in ('mod', 'lib', 'main'): rel = rel[:-1]
            out[tuple(rel)] = p
    return out

def resolve(mods, path):
    # longest prefix that is a module
    for n in range(len(path), -1, -1):
        if tuple(path[:n]) in mods: return tuple(path[:n])
    return None

def refs(text):
    text = re.sub(r'//.*', '', text)
    # expand simple use groups: crate::a::{b, c::d}
    out = []
    for m in re.finditer(r'\b(crate|super|self)((?:::\w+)+)(::\{([^{}]*)\})?', text):
        base = [m.group(1)] + m.group(2).strip(':').split('::')
        if m.group(4):
            for part in m.group(4).split(','):
                part = part.strip().split(' as ')[0]
                if part: out.append(base + part.split('::'))
        else:
            out.append(base)
    for m in re.finditer(r'\b(crate|super|self)::\{([^{}]*)\}', text):
        for part in m.group(2).split(','):
            part = part.strip().split(' as ')[0]
            if part: out.append([m.group(1)] + part.split('::'))
    return out

def crate_graph(src):
    mods = modules(src)
    g = defaultdict(set)
    for mod, f in mods.items():
        is_dir_mod = os.path.basename(f) in ('mod.rs', 'lib.rs', 'main.rs')
        text = open(f).read()
        for r in refs(text):
            if r[0] == 'crate': path = r[1:]
            else:
                here = list(mod)
                parent = here if is_dir_mod else here[:-1]
                if r[0] == 'self': path = (here if is_dir_mod else here) + r[1:]
                else:
                    rest = r[1:]
                    base = parent[:-1] if is_dir_mod else parent
                    while rest and rest[0] == 'super':
                        base = base[:-1]; rest = rest[1:]
                    path = base + rest
            t = resolve(mods, path)
            if t is not None and t != mod and mods[t] != f:
                # a parent module file (mod.rs) used by its child is the usual re-export; keep it
                g[f].add(mods[t])
    return g

def sccs(g):
    index, low, st, on, out, i = {}, {}, [], set(), [], [0]
    def visit(v):
        index[v] = low[v] = i[0]; i[0] += 1; st.append(v); on.add(v)
        for w in g.get(v, ()):
            if w not in index: visit(w); low[v] = min(low[v], low[w])
            elif w in on: low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            c = []
            while True:
                w = st.pop(); on.discard(w); c.append(w)
                if w == v: break
            if len(c) > 1: out.append(c)
    sys.setrecursionlimit(10000)
    for v in list(g): 
        if v not in index: visit(v)
    return out

found = 0
for src in sys.argv[1:]:
    g = crate_graph(src)
    for c in sccs(g):
        found += 1
        print(src, ':', ' <-> '.join(sorted(os.path.relpath(x, src) for x in c)))
print(f"{found} import circle(s) between files")
sys.exit(1 if found else 0)
