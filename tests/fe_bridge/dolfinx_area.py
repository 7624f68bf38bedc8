"""A real FE client reads aniquad's surface meshes: dolfinx 0.5 (Debian's python3-dolfinx)
opens every .xdmf written with exit 0, has one cell per stored quad, and integrates the area.

  dolfinx_area.py ANIQUAD WORKDIR

Closed-surface families (.geo, OpenCASCADE) are compared with their exact area (bilinear quads
on chords: a few 1e-3 short at these sizes); OpenCASCADE's sample CAD files, like the families, with
the area of the file's own bilinear quads (Gauss quadrature in numpy; no dolfinx code). A run that ends
with exit 2 must name its bad faces and is not read. Prints PASS on success."""
import math
import os
import subprocess
import sys

import h5py
import numpy as np
import ufl
from dolfinx import fem, io
from mpi4py import MPI

ANIQUAD, WORK = sys.argv[1], sys.argv[2]
os.makedirs(WORK, exist_ok=True)
os.chdir(WORK)

FAMILIES = {  # name: (OpenCASCADE .geo body, exact area)
    "sphere": ("Sphere(1) = {0, 0, 0, 1};", 4 * math.pi),
    "torus": ("Torus(1) = {0, 0, 0, 2, 0.5};", 4 * math.pi**2 * 2 * 0.5),
    "capped_cylinder": ("Cylinder(1) = {0, 0, 0, 0, 0, 2, 0.5};", 2 * math.pi * 0.5 * 2 + 2 * math.pi * 0.25),
    "hemisphere": ("Sphere(1) = {0, 0, 0, 1, 0, Pi/2};", 2 * math.pi + math.pi),
    "cone": ("Cone(1) = {0, 0, 0, 0, 0, 1.5, 1, 0};", math.pi * (1 + math.hypot(1, 1.5))),
}
SAMPLES = [("occ/fuse.brep", "0.045"), ("occ/face.brep", "5"), ("occ/Pump_TopCover.brep", "4"),
           ("step/screw.step", "2"), ("occ/mal_ecrou.brep", "2")]
DATA = "/usr/share/opencascade/data/"


def quad_area(h5):
    """The area of the file's bilinear quads, by 4x4 Gauss quadrature of |x_s × x_t|."""
    with h5py.File(h5, "r") as f:
        x = f["/Mesh/geometry"][:]
        q = f["/Mesh/topology"][:]
    a, b, c, d = (x[q[:, i]] for i in range(4))
    g, w = np.polynomial.legendre.leggauss(4)
    g, w = 0.5 * (g + 1), 0.5 * w
    area = 0.0
    for s, ws in zip(g, w):
        for t, wt in zip(g, w):
            xs = (1 - t) * (b - a) + t * (c - d)
            xt = (1 - s) * (d - a) + s * (c - b)
            area += ws * wt * np.linalg.norm(np.cross(xs, xt), axis=1).sum()
    return float(area), len(q)


def dolfinx_area(xdmf):
    with io.XDMFFile(MPI.COMM_WORLD, xdmf, "r") as f:
        mesh = f.read_mesh(name="mesh")
    cells = mesh.topology.index_map(mesh.topology.dim).size_local
    return fem.assemble_scalar(fem.form(1.0 * ufl.dx(domain=mesh))), cells


def run(name, args):
    r = subprocess.run([ANIQUAD, "mesh", *args, "-o", name + ".h5"], capture_output=True, text=True)
    if r.returncode == 2:
        assert "invalid on the surface: patch " in r.stdout or "PARTIAL" in r.stdout, (name, r.stdout)
        print(f"{name}: exit 2 (partial, bad faces named): not read")
        return None
    assert r.returncode == 0, (name, r.returncode, r.stderr)
    area, cells = dolfinx_area(name + ".xdmf")
    ours, nq = quad_area(name + ".h5")
    assert cells == nq, (name, cells, nq)
    assert abs(area - ours) <= 1e-4 * ours, (name, area, ours)
    return area


read = 0
for fam, (body, exact) in FAMILIES.items():
    with open(fam + ".geo", "w") as f:
        f.write('SetFactory("OpenCASCADE");\n' + body + "\n")
    for h in ("0.25", "0.12"):
        a = run(f"{fam}_{h}", [fam + ".geo", "--metric-iso", h])
        if a is None:
            continue
        read += 1
        rel = (a - exact) / exact
        print(f"{fam} h={h}: dolfinx area {a:.6f}, exact {exact:.6f}, relative {rel:+.2e}")
        assert -0.6 * float(h)**2 < rel < 0, (fam, h, a, exact)  # chords: short by O(h²)
for path, h in SAMPLES:
    name = os.path.splitext(os.path.basename(path))[0]
    a = run(name, [DATA + path, "--metric-iso", h])
    if a is not None:
        read += 1
        print(f"{path} h={h}: dolfinx area {a:.6f}")
assert read >= 12, read
print("PASS")
