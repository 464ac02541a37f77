# Hand-made cross-check meshes for the quality module: a jittered 8 x 6 grid at Eg = 5 with
# a few elements split into triangles and a few pushed past Table I limits.
import json, math, random
random.seed(12)
eg = 5.0
nx, ny = 8, 6
nodes = []
for j in range(ny + 1):
    for i in range(nx + 1):
        x, y = i * eg, j * eg
        if 0 < i < nx and 0 < j < ny:
            x += random.uniform(-1.2, 1.2); y += random.uniform(-1.2, 1.2)
        nodes.append([x, y])
def nid(i, j): return j * (nx + 1) + i
# pull a few interior nodes hard to make failing elements
nodes[nid(2, 2)] = [2 * eg + 3.4, 2 * eg + 3.1]
nodes[nid(6, 4)] = [6 * eg - 3.6, 4 * eg + 0.4]
els = []
for j in range(ny):
    for i in range(nx):
        a, b, c, d = nid(i, j), nid(i + 1, j), nid(i + 1, j + 1), nid(i, j + 1)
        if (i, j) in [(0, 0), (7, 5), (3, 4)]:
            els += [[a, b, c], [a, c, d]]
        elif (i, j) == (5, 1):
            els += [[a, b, d], [b, c, d]]
        else:
            els.append([a, b, c, d])
mesh2 = {"format": "boximprint-mesh/1", "name": "crosscheck_2d", "element_size": eg,
         "nodes": nodes, "elements": els}
json.dump(mesh2, open("crosscheck_2d.json", "w"), indent=None)
# 3D: the same mesh on a bent, twisted sheet
n3 = []
for x, y in nodes:
    n3.append([x, 12.0 * math.sin(y / 14.0), 12.0 * (1 - math.cos(y / 14.0)) + 0.02 * x * y])
mesh3 = dict(mesh2, name="crosscheck_3d", nodes=n3)
json.dump(mesh3, open("crosscheck_3d.json", "w"), indent=None)
print(len(nodes), len(els))
