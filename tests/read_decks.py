#!/usr/bin/env python3
"""Reads boximprint's VTK, Nastran and LS-DYNA decks back with parsers that are not ours
(meshio for VTK and Nastran; for LS-DYNA, which meshio does not read, the keyword rules
implemented here) and compares them with the mesh file. Exit 0 when they agree.

usage: read_decks.py MESH.json DECK.vtk DECK.nas DECK.k
"""
import json
import sys

import meshio
import numpy as np


def fail(msg):
    print(f"read_decks: {msg}", file=sys.stderr)
    sys.exit(1)


mesh_path, vtk_path, nas_path, k_path = sys.argv[1:5]
m = json.load(open(mesh_path))
nodes = np.array([[p[0], p[1], 0.0] for p in m["nodes"]])
quads = [e for e in m["elements"] if len(e) == 4]
trias = [e for e in m["elements"] if len(e) == 3]


def cells_of(mm, kind):
    return sum(len(b.data) for b in mm.cells if b.type == kind)


for path in (vtk_path, nas_path):
    mm = meshio.read(path)
    if mm.points.shape[0] != len(nodes):
        fail(f"{path}: {mm.points.shape[0]} points, expected {len(nodes)}")
    err = np.abs(mm.points[:, :3] - nodes).max()
    if err > 1e-9 * max(1.0, np.abs(nodes).max()):
        fail(f"{path}: coordinates differ by {err}")
    if cells_of(mm, "quad") != len(quads) or cells_of(mm, "triangle") != len(trias):
        fail(f"{path}: {cells_of(mm, 'quad')} quads and {cells_of(mm, 'triangle')} triangles, "
             f"expected {len(quads)} and {len(trias)}")
    # The connectivity itself, in order, for the first block of quads.
    first = next(b for b in mm.cells if b.type == "quad")
    got = first.data[0].tolist()
    if got != quads[0]:
        fail(f"{path}: first quad {got}, expected {quads[0]}")

# LS-DYNA keyword: cards start with '*', '$' lines are comments.
section = None
k_nodes, k_elems, parts = {}, [], []
for raw in open(k_path):
    line = raw.rstrip("\n")
    if line.startswith("$"):
        continue
    if line.startswith("*"):
        section = line.strip().upper()
        continue
    if section == "*NODE":
        f = line.split(",")
        k_nodes[int(f[0])] = [float(x) for x in f[1:4]]
    elif section == "*ELEMENT_SHELL":
        f = [int(line[i:i + 8]) for i in range(0, 48, 8)]
        k_elems.append(f)
    elif section == "*PART":
        parts.append(line)
if len(k_nodes) != len(nodes):
    fail(f"{k_path}: {len(k_nodes)} nodes, expected {len(nodes)}")
kn = np.array([k_nodes[i + 1] for i in range(len(nodes))])
if np.abs(kn - nodes).max() != 0.0:
    fail(f"{k_path}: node coordinates are not exact")
if len(k_elems) != len(m["elements"]):
    fail(f"{k_path}: {len(k_elems)} shells, expected {len(m['elements'])}")
for e, (k, ours) in enumerate(zip(k_elems, m["elements"])):
    want = [n + 1 for n in ours] + ([ours[2] + 1] if len(ours) == 3 else [])
    if k[2:6] != want:
        fail(f"{k_path}: shell {e + 1} has nodes {k[2:6]}, expected {want}")
print(f"read_decks: {len(nodes)} nodes, {len(quads)} quads, {len(trias)} triangles agree in VTK, Nastran and LS-DYNA")
