"""A real FE client applies conditions by aniquad's tags: dolfinx 0.5 (Debian's python3-dolfinx)
reads the mesh and its tag grids from OUT.xdmf, puts a Dirichlet condition on one CAD curve by its
tag ("curves") and on another by its physical group ("physical_curves"), a different coefficient
on one surface by its physical group ("physical_surfaces"), solves, and compares with the exact
solution. The .msh output carries the same groups and names (read with meshio).
The model is examples/two_squares.geo.

  dolfinx_tags.py ANIQUAD WORKDIR

Two unit squares side by side, k = 1 on the left one ("soft"), k = 2 on the right one ("stiff"),
u = 0 on x = 0, u = 1.5 on x = 2, no flux elsewhere: u = x on the left, 1 + (x - 1) / 2 on the
right. The mesh conforms to x = 1 and bilinear quads hold linear functions exactly, so the
discrete solution is the exact one to round-off. Prints PASS on success."""
import os
import subprocess
import sys

import h5py
import meshio
import numpy as np
import dolfinx.fem.petsc
import ufl
from dolfinx import fem, io
from mpi4py import MPI
from petsc4py import PETSc

ANIQUAD, WORK = os.path.abspath(sys.argv[1]), sys.argv[2]
os.makedirs(WORK, exist_ok=True)
os.chdir(WORK)

with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../examples/two_squares.geo")) as f:
    GEO = f.read()
with open("two.geo", "w") as f:
    f.write(GEO)  # a copy: the run's files go to WORK
# Anisotropic sizes at 30°, so the quads are not a grid: 0.04 by 0.15.
for out in ("two.h5", "two.msh"):
    r = subprocess.run([ANIQUAD, "mesh", "two.geo", "--metric-const", "479.75,189.25,1,251.6,0,0", "-o", out],
                       capture_output=True, text=True)
    assert r.returncode == 0, (out, r.returncode, r.stdout, r.stderr)

comm = MPI.COMM_WORLD
with io.XDMFFile(comm, "two.xdmf", "r") as f:
    mesh = f.read_mesh(name="mesh")
    patches = f.read_meshtags(mesh, name="patches")
    surfaces = f.read_meshtags(mesh, name="physical_surfaces")
    mesh.topology.create_connectivity(1, 2)
    curves = f.read_meshtags(mesh, name="curves")
    physical_curves = f.read_meshtags(mesh, name="physical_curves")

n_cells = mesh.topology.index_map(2).size_local
assert len(patches.values) == n_cells and len(surfaces.values) == n_cells, (n_cells, len(patches.values))
assert sorted(set(patches.values)) == [1, 2], set(patches.values)
assert sorted(set(surfaces.values)) == [21, 22], set(surfaces.values)
# The physical group of every cell is the one of its CAD patch.
by_patch = dict(zip(patches.indices, patches.values))
for c, v in zip(surfaces.indices, surfaces.values):
    assert v == 20 + by_patch[c], (c, v, by_patch[c])
assert set(curves.values) == set(range(1, 8)), set(curves.values)
assert set(physical_curves.values) == {0, 11, 12, 13}, set(physical_curves.values)  # curve 7: none

# Every tagged edge lies on its curve: x = 0 for curve 6, x = 2 for physical "right".
x = mesh.geometry.x
f2v = mesh.topology.connectivity(1, 0)
def edge_x(facets):
    return np.array([x[f2v.links(e), 0] for e in facets])
assert np.allclose(edge_x(curves.find(6)), 0.0) and len(curves.find(6)) > 0
assert np.allclose(edge_x(physical_curves.find(12)), 2.0) and len(physical_curves.find(12)) > 0

V = fem.FunctionSpace(mesh, ("Lagrange", 1))
Q = fem.FunctionSpace(mesh, ("DG", 0))
k = fem.Function(Q)
k.x.array[:] = 1.0
k.x.array[surfaces.find(22)] = 2.0  # DG0 dofs are the cells
u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
zero, right = fem.Function(V), fem.Function(V)
right.x.array[:] = 1.5
bcs = [fem.dirichletbc(zero, fem.locate_dofs_topological(V, 1, curves.find(6))),
       fem.dirichletbc(right, fem.locate_dofs_topological(V, 1, physical_curves.find(12)))]
a = k * ufl.inner(ufl.grad(u), ufl.grad(v)) * ufl.dx
L = fem.Constant(mesh, PETSc.ScalarType(0.0)) * v * ufl.dx
problem = dolfinx.fem.petsc.LinearProblem(a, L, bcs=bcs, petsc_options={"ksp_type": "preonly", "pc_type": "lu"})
uh = problem.solve()
xs = V.tabulate_dof_coordinates()[:, 0]
exact = np.where(xs <= 1.0, xs, 1.0 + (xs - 1.0) / 2.0)
err = np.abs(uh.x.array - exact).max()
assert err < 1e-9, err
print(f"dolfinx: {n_cells} quads, Dirichlet on curve 6 and physical 12, k = 2 on physical 22: "
      f"max nodal error {err:.1e}")

# The names table of the .h5.
with h5py.File("two.h5", "r") as f:
    names = dict(zip(zip(f["/Names/dim"][:], f["/Names/tag"][:], f["/Names/physical"][:]),
                     (s.decode() for s in f["/Names/name"][:])))
    off, ent = f["/Names/offsets"][:], f["/Names/entities"][:]
    members = {int(f["/Names/tag"][i]): list(ent[off[i]:off[i + 1]]) for i in range(len(off) - 1)}
assert names[(1, 11, 1)] == "left" and names[(2, 22, 1)] == "stiff", names
assert members[13] == [1, 2, 4, 5] and members[21] == [1], members

# The .msh: the same physical groups with their names, for meshio and Gmsh readers.
m = meshio.read("two.msh")
assert m.field_data["left"].tolist() == [11, 1] and m.field_data["stiff"].tolist() == [22, 2], m.field_data
quad_tags = np.concatenate([d for c, d in zip(m.cells, m.cell_data["gmsh:physical"]) if c.type == "quad"])
assert set(quad_tags) == {21, 22}, set(quad_tags)
assert len(quad_tags) == n_cells, (len(quad_tags), n_cells)
# convert of a .msh with physical groups (here aniquad's own background): the surfaces' groups and
# names travel to the quads (the curves' do not: without a model the edges carry patch tags).
for args in (["mesh", "two.geo", "--metric-iso", "0.1", "--stage", "background", "-o", "tri.msh"],
             ["convert", "tri.msh", "--metric-iso", "0.1", "-o", "cv.h5"]):
    r = subprocess.run([ANIQUAD, "-q", *args], capture_output=True, text=True)
    assert r.returncode == 0, (args, r.returncode, r.stderr)
with h5py.File("cv.h5", "r") as f:
    cv_names = sorted(s.decode() for s in f["/Names/name"][:])
    cv_phys = dict(zip(f["/Mesh/patch"][:].tolist(), f["/Mesh/physical"][:].tolist()))
assert cv_names == ["soft", "stiff"] and cv_phys == {1: 21, 2: 22}, (cv_names, cv_phys)

# A model without physical groups: one group per surface and per curve, tagged as the entity.
r = subprocess.run([ANIQUAD, "-q", "mesh", "--case", "nozzle", "-o", "nozzle.msh"], capture_output=True, text=True)
assert r.returncode == 0, (r.returncode, r.stderr)
n = meshio.read("nozzle.msh")
tags = {c.type: set() for c in n.cells}
for c, d in zip(n.cells, n.cell_data["gmsh:physical"]):
    tags[c.type] |= set(d.tolist())
ref = subprocess.run([ANIQUAD, "--json", "info", "--case", "nozzle"], capture_output=True, text=True)
info = __import__("json").loads(ref.stdout)
assert tags["quad"] == {s["tag"] for s in info["surfaces"]}, (tags["quad"], info["surfaces"])
assert tags["line"] == {c["tag"] for c in info["curves"] if not c["degenerate"]}, tags["line"]
print(f"nozzle.msh: physical surfaces {sorted(tags['quad'])}, physical curves {sorted(tags['line'])}")
print("PASS")
