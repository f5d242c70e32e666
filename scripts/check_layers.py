#!/usr/bin/python3
"""The folder layering of cortexfold: kernels/ below host/, and inside host/ one library per
folder linked in the order CMakeLists.txt gives (core < mesh < io, gen < output < analysis <
sim < study < cli). Every `#include "kernels/..."` or `#include "host/<folder>/..."` of a
folder must name the folder itself or one its library links (directly or through others),
so the folder graph has no cycle and matches the link order.

  check_layers.py [SOURCE_DIR]     prints the folder graph; exit 0 ok, 1 violation
"""
import os
import re
import sys


def cmake_links(src):
    text = open(os.path.join(src, "CMakeLists.txt")).read()
    links = {}
    for m in re.finditer(r"cortexfold_add_library\(\s*cortexfold_(\w+)\s+(\S+)([^)]*)\)", text):
        name, folder, rest = m.group(1), m.group(2), m.group(3)
        links[folder] = {d for d in re.findall(r"cortexfold_(\w+)", rest)}
        links[folder] = {"name": name, "deps": links[folder]}
    exe = re.search(r"target_link_libraries\(cortexfold\s+PRIVATE([^)]*)\)", text)
    links["host/cli"] = {"name": "cli", "deps": set(re.findall(r"cortexfold_(\w+)", exe.group(1)))}
    by_name = {v["name"]: f for f, v in links.items()}
    graph = {f: {by_name[d] for d in v["deps"] if d in by_name} for f, v in links.items()}
    return graph


def closure(graph, f, seen=None):
    seen = set() if seen is None else seen
    for g in graph[f]:
        if g not in seen:
            seen.add(g)
            closure(graph, g, seen)
    return seen


def includes(src, folder):
    found = {}
    inc = re.compile(r'^\s*#\s*include\s+"((?:kernels)|(?:host/\w+))/')
    for root, _, files in os.walk(os.path.join(src, folder)):
        for fn in files:
            if not fn.endswith((".cpp", ".hpp", ".inl", ".h")):
                continue
            path = os.path.join(root, fn)
            for n, line in enumerate(open(path, encoding="utf-8", errors="replace"), 1):
                m = inc.match(line)
                if m and m.group(1) != folder:
                    found.setdefault(m.group(1), "%s:%d" % (os.path.relpath(path, src), n))
    return found


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    graph = cmake_links(src)
    bad = 0
    for f in sorted(graph):
        if f in closure(graph, f):
            print("check_layers: FAIL: CMakeLists.txt links %s back to itself" % f, file=sys.stderr)
            bad = 1
    for f in sorted(graph):
        allowed = closure(graph, f)
        used = includes(src, f)
        print("%-14s -> %s" % (f, " ".join(sorted(used)) or "-"))
        for g, where in sorted(used.items()):
            if g not in allowed:
                print("check_layers: FAIL: %s includes %s (%s), which its library does not link"
                      % (f, g, where), file=sys.stderr)
                bad = 1
    if not bad:
        print("check_layers: ok: %d folders, no cycle, includes follow the link order" % len(graph))
    sys.exit(bad)


if __name__ == "__main__":
    main()
