"""08: --complexity N asks for N quads; how many come out.

A prior solution with a thin layer, on a flat and on a curved CAD surface, and
`aniquad mesh … --metric-from` / `aniquad adapt … --complexity N` for several N. Prints, per
case and N, the quads and nodes obtained against N, and whether the job was meshed a second
time in the metric scaled by N / quads, and a third from the two counts (README: "--complexity N
is the number of quads asked").

  1. square: u = tanh((x cos30° + y sin30° − 0.6)/0.02) on the unit square, sampled on a
     mesh of about 58k nodes (`aniquad mesh square.geo --metric-iso 0.004`);
  2. sphere: u = tanh((z + x/2 − 0.3)/0.03) on the unit sphere, sampled on a mesh of about
     12k nodes (`--metric-iso 0.03`), handed to `aniquad adapt … --geometry sphere.geo`.

Run:  /usr/bin/python3 examples/08_complexity.py ANIQUAD [--out DIR] [--small]
      (--small: coarser priors and N = 500, 1500, what CTest runs)
Needs Debian's python3-h5py (the prior's field is written into the .h5 as /Fields/u).
"""
import argparse
import json
import os
import subprocess
import sys

import h5py
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("aniquad")
ap.add_argument("--out", default="out")
ap.add_argument("--small", action="store_true")
args = ap.parse_args()
args.aniquad = os.path.abspath(args.aniquad)
os.makedirs(args.out, exist_ok=True)


def run(*cmd):
    p = subprocess.run([args.aniquad, *cmd], cwd=args.out, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"aniquad {' '.join(cmd)}: exit {p.returncode}\n{p.stderr}")
    return p.stdout


def write(name, text):
    with open(os.path.join(args.out, name), "w") as f:
        f.write(text)


def add_field(h5, u_of_x):
    with h5py.File(os.path.join(args.out, h5), "r+") as f:
        x = f["/Mesh/geometry"][:]
        if "Fields" in f and "u" in f["Fields"]:
            del f["Fields/u"]
        f.create_dataset("/Fields/u", data=u_of_x(x))
        return len(x)


write("square.geo", 'SetFactory("OpenCASCADE");\nRectangle(1) = {0, 0, 0, 1, 1};\n')
write("sphere.geo", 'SetFactory("OpenCASCADE");\nSphere(1) = {0, 0, 0, 1};\n')
c, s = np.cos(np.pi / 6), np.sin(np.pi / 6)
cases = [
    ("square", "square.geo", 0.01 if args.small else 0.004,
     lambda x: np.tanh((x[:, 0] * c + x[:, 1] * s - 0.6) / 0.02), "mesh"),
    ("sphere", "sphere.geo", 0.06 if args.small else 0.03,
     lambda x: np.tanh((x[:, 2] + 0.5 * x[:, 0] - 0.3) / 0.03), "adapt"),
]
targets = [500, 1500] if args.small else [1000, 3000, 10000]
print(f"{'case':8} {'prior':>7} {'N':>6} {'quads':>6} {'q/N':>5} {'nodes':>6} {'n/N':>5}  meshed")
worst = 0.0
for name, geo, h, u, command in cases:
    prior = f"{name}_prior.h5"
    run("-q", "mesh", geo, "--metric-iso", f"{h:g}", "-o", prior)
    n_prior = add_field(prior, u)
    for N in targets:
        cmd = (["mesh", geo, "--metric-from", prior] if command == "mesh"
               else ["adapt", prior, "--geometry", geo])
        j = json.loads(run("--json", *cmd, "--field", "u", "--complexity", str(N), "-o", f"{name}_{N}.h5"))
        k = j["complexity"]
        which = {1: "first", 2: "second", 3: "third"}[k["kept"]]
        how = ("once" if k["scale"] == 1.0 else
               f"twice: {k['quads_first']}, then {k['quads_scaled']} in the metric x {k['scale']:.3f}"
               f" ({which} kept)" if k["quads_third"] == 0 else
               f"three times: {k['quads_first']}, {k['quads_scaled']} (x {k['scale']:.3f}),"
               f" {k['quads_third']} (x {k['scale_third']:.3f}) ({which} kept)")
        print(f"{name:8} {n_prior:7d} {N:6d} {k['quads']:6d} {k['quads'] / N:5.2f} {k['nodes']:6d}"
              f" {k['nodes'] / N:5.2f}  {how}")
        worst = max(worst, abs(k["quads"] / N - 1.0))
print(f"largest |quads / N - 1|: {worst:.3f}")
sys.exit(0 if worst <= 0.10 else 1)
