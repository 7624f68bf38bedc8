"""Second-order quads for a real FE client: `aniquad mesh --order 2` on closed surfaces, read by
dolfinx 0.5 (Debian's python3-dolfinx) as degree-2 geometry with its tag grids.

  dolfinx_order2.py ANIQUAD WORKDIR

For a sphere, a torus and a capped cylinder at h = 0.1: dolfinx's area within 1e-5 relative of
the exact one (the bilinear quads of the same run: more than 1e-3 short); every node on the exact
surface; the "curves" facet tags all read (3-node edges); and, computed here in numpy from the
file with the exact surface normals, the Jacobian of every 9-node quad positive at its 3x3 Gauss
points. Prints PASS on success."""
import math
import os
import subprocess
import sys

import h5py
import numpy as np
import ufl
from dolfinx import fem, io
from mpi4py import MPI

ANIQUAD, WORK = os.path.abspath(sys.argv[1]), sys.argv[2]
os.makedirs(WORK, exist_ok=True)
os.chdir(WORK)


def torus_normal(x, R=2.0):
    c = x.copy()
    c[:, 2] = 0.0
    c *= R / np.linalg.norm(c, axis=1)[:, None]
    return x - c


def cylinder_normal(x, r=0.5, h=2.0):
    n = np.zeros_like(x)
    side = (x[:, 2] > 1e-9) & (x[:, 2] < h - 1e-9)
    n[side, :2] = x[side, :2]
    n[~side & (x[:, 2] <= 1e-9), 2] = -1.0
    n[~side & (x[:, 2] >= h - 1e-9), 2] = 1.0
    return n


CASES = {  # name: (OpenCASCADE .geo body, exact area, distance to the surface, outward normal)
    "sphere": ("Sphere(1) = {0, 0, 0, 1};", 4 * math.pi,
               lambda x: np.abs(np.linalg.norm(x, axis=1) - 1.0), lambda x: x),
    "torus": ("Torus(1) = {0, 0, 0, 2, 0.5};", 4 * math.pi**2 * 2 * 0.5,
              lambda x: np.abs(np.linalg.norm(torus_normal(x), axis=1) - 0.5), torus_normal),
    "cylinder": ("Cylinder(1) = {0, 0, 0, 0, 0, 2, 0.5};", 2 * math.pi * 0.5 * 2 + 2 * math.pi * 0.25,
                 lambda x: np.minimum(np.abs(np.hypot(x[:, 0], x[:, 1]) - 0.5),
                                      np.minimum(np.abs(x[:, 2]), np.abs(x[:, 2] - 2.0))), cylinder_normal),
}


def lag(k, s):
    return [2 * (s - .5) * (s - 1), -4 * s * (s - 1), 2 * s * (s - .5)][k]


def dlag(k, s):
    return [4 * s - 3, 4 - 8 * s, 4 * s - 1][k]


A, B = [0, 2, 2, 0, 1, 2, 1, 0, 1], [0, 0, 2, 2, 0, 1, 2, 1, 1]
G = [0.5 - 0.5 * math.sqrt(0.6), 0.5, 0.5 + 0.5 * math.sqrt(0.6)]


def min_gauss_jacobian(x, q, normal):
    worst = np.inf
    X = x[q]  # [NQ, 9, 3]
    for s in G:
        for t in G:
            Ns = np.array([dlag(A[i], s) * lag(B[i], t) for i in range(9)])
            Nt = np.array([lag(A[i], s) * dlag(B[i], t) for i in range(9)])
            N = np.array([lag(A[i], s) * lag(B[i], t) for i in range(9)])
            xs, xt, p = (np.einsum("i,qij->qj", w, X) for w in (Ns, Nt, N))
            n = normal(p)
            j = np.einsum("qj,qj->q", np.cross(xs, xt), n) / np.linalg.norm(n, axis=1)
            worst = min(worst, float(j.min()))
    return worst


def area(xdmf):
    with io.XDMFFile(MPI.COMM_WORLD, xdmf, "r") as f:
        mesh = f.read_mesh(name="mesh")
        patches = f.read_meshtags(mesh, name="patches")
        mesh.topology.create_connectivity(1, 2)
        curves = f.read_meshtags(mesh, name="curves")
    a = fem.assemble_scalar(fem.form(1.0 * ufl.dx(domain=mesh, metadata={"quadrature_degree": 8})))
    return a, mesh.geometry.cmap.degree, len(patches.values), len(curves.values)


for name, (body, exact, dist, normal) in CASES.items():
    with open(name + ".geo", "w") as f:
        f.write('SetFactory("OpenCASCADE");\n' + body + "\n")
    res = {}
    for order in (1, 2):
        out = f"{name}_o{order}"
        r = subprocess.run([ANIQUAD, "-q", "mesh", name + ".geo", "--metric-iso", "0.1", "--order", str(order),
                            "-o", out + ".h5"], capture_output=True, text=True)
        assert r.returncode == 0, (name, order, r.returncode, r.stdout, r.stderr)
        res[order] = area(out + ".xdmf")
    a2, degree, n_cells, n_facets = res[2]
    with h5py.File(f"{name}_o2.h5", "r") as f:
        x, q, e = f["/Mesh/geometry"][:], f["/Mesh/topology"][:], f["/Boundary/edges"][:]
    assert degree == 2 and q.shape[1] == 9 and e.shape[1] == 3, (degree, q.shape, e.shape)
    assert n_cells == len(q) and n_facets == len(e), (n_cells, len(q), n_facets, len(e))
    err1, err2 = abs(res[1][0] - exact) / exact, abs(a2 - exact) / exact
    assert err2 < 1e-5, (name, err2)
    assert err1 > 1e-3, (name, err1)  # the contrast the second order buys
    d = float(dist(x).max())
    assert d < 1e-9, (name, d)
    used = np.zeros(len(x), bool)
    used[q.ravel()] = True
    assert used.all(), (name, int((~used).sum()), "unused nodes")
    j = min_gauss_jacobian(x, q, normal)
    assert j > 0.0, (name, j)
    print(f"{name}: {len(q)} quads, area error bilinear {err1:.2e}, order 2 {err2:.2e}; nodes off the surface "
          f"{d:.1e}; min Gauss-point Jacobian {j:.3e}")
print("PASS")
