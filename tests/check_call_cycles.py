#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Fails on any cycle in the file-level call graph of a set of object files.

An edge a.o -> b.o means a.o leaves undefined a symbol that b.o defines (a call, or a use of
its data). The graph is read from `nm` alone, so it sees what the linker sees, macros and
inline functions aside. With --layers A,B,C the objects' folders (src/A/...) are layers from
the bottom up, and a call from one layer to a later one fails too.
Usage: check_call_cycles.py [--nm NM] [--layers A,B,...] OBJECT...  (exit 1 on a failure).
"""
import argparse
import os
import subprocess
import sys


def symbols(nm, paths):
    """{path: (defined, undefined)} external symbol names of each object file (one nm run)."""
    out = subprocess.run([nm, "-P", "-A"] + list(paths), check=True, capture_output=True,
                         text=True).stdout
    found = {path: (set(), set()) for path in paths}
    for line in out.splitlines():
        path, _, rest = line.rpartition(": ")
        fields = rest.split()
        if path not in found or len(fields) < 2:
            continue
        name, kind = fields[0], fields[1]
        defined, undefined = found[path]
        if kind == "U":
            undefined.add(name)
        elif kind.isupper() or kind in ("i", "u"):  # global, GNU ifunc, unique global
            # A target_clones function's clones (name.avx2.0, name.default.1) and its resolver
            # are one function of one file.
            defined.add(name.split(".")[0])
    return found


def module_name(path):
    """src/measure/ssim.c.o -> measure/ssim.c (the object's source, for the messages)."""
    name = path[:-2] if path.endswith(".o") else path
    marker = ".dir/"
    at = name.find(marker)
    if at >= 0:
        name = name[at + len(marker):]
    return name


def graph(nm, objects):
    """The call graph: each module to the set of modules it takes a symbol from."""
    owner = {}
    wanted = {}
    for obj, (defined, undefined) in symbols(nm, objects).items():
        mod = module_name(obj)
        for name in defined:
            owner[name] = mod
        wanted[mod] = undefined
    edges = {mod: set() for mod in wanted}
    for mod, undefined in wanted.items():
        for name in undefined:
            target = owner.get(name.split(".")[0])
            if target is not None and target != mod:
                edges[mod].add(target)
    return edges


def layer_of(mod, order):
    """The rank of a module's folder (src/measure/ssim.c -> measure), None outside the layers."""
    parts = mod.split("/")
    return order.get(parts[1]) if len(parts) > 2 and parts[0] == "src" else None


def cycles(edges):
    """The strongly connected components of more than one module (Tarjan, iterative)."""
    index, low, on_stack, stack, found = {}, {}, set(), [], []
    counter = 0
    for root in sorted(edges):
        if root in index:
            continue
        work = [(root, iter(sorted(edges[root])))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            advanced = False
            for child in children:
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(edges[child]))))
                    advanced = True
                    break
                if child in on_stack:
                    low[node] = min(low[node], index[child])
            if advanced:
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--nm", default=os.environ.get("NM", "nm"))
    parser.add_argument("--graph", action="store_true", help="print every edge")
    parser.add_argument("--layers", help="folders from the bottom up, comma-separated")
    parser.add_argument("objects", nargs="+")
    args = parser.parse_args()
    edges = graph(args.nm, args.objects)
    if args.graph:
        for mod in sorted(edges):
            for target in sorted(edges[mod]):
                print(f"{mod} -> {target}")
    found = cycles(edges)
    for component in found:
        inside = set(component)
        print("call cycle among: " + ", ".join(component))
        for mod in component:
            for target in sorted(edges[mod] & inside):
                print(f"  {mod} -> {target}")
    inverted = []
    if args.layers:
        order = {name: rank for rank, name in enumerate(args.layers.split(","))}
        for mod in sorted(edges):
            for target in sorted(edges[mod]):
                low, high = layer_of(mod, order), layer_of(target, order)
                if low is not None and high is not None and high > low:
                    inverted.append(f"{mod} -> {target}")
        for edge in inverted:
            print("call to a later layer: " + edge)
    if found or inverted:
        return 1
    print(f"no call cycle among {len(edges)} object files" +
          (f", none to a later layer of {args.layers}" if args.layers else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
