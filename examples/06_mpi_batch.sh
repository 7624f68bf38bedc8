#!/bin/bash
# ---------------------------------------------------------------------------------------
#  aniquad example 06: a multi-patch model under MPI, one HDF5 file
#
#  `aniquad mesh` deals the CAD patches of a model to the MPI ranks by their expected quad
#  count; each rank meshes its patches, and all ranks write their rows collectively into
#  ONE HDF5 file (parallel HDF5), with its XDMF sidecar. The file does not depend on the
#  number of ranks. Here the three-patch nozzle runs on 2 ranks, and meshio (what many
#  Python FE tools use) opens the result.
#
#  Run:   examples/06_mpi_batch.sh --out out/            (the paper's size)
#         examples/06_mpi_batch.sh --small               (elements twice as large)
#  Env:   ANIQUAD (default: aniquad on PATH), MPIEXEC (default: mpirun)
# ---------------------------------------------------------------------------------------
set -eu
out=out small=""
while [ $# -gt 0 ]; do
  case $1 in
    --small) small="--param scale=2" ;;
    --out) out=$2; shift ;;
    *) echo "usage: $0 [--small] [--out DIR]"; exit 1 ;;
  esac
  shift
done
aniquad=${ANIQUAD:-aniquad}
mpiexec=${MPIEXEC:-mpirun}
mkdir -p "$out"

# Step 1: two ranks, one file. (--oversubscribe: allow 2 ranks on a machine with fewer slots.)
"$mpiexec" --oversubscribe -np 2 "$aniquad" mesh --case nozzle $small -o "$out/nozzle_np2.h5"

# Step 2: what a Python user sees.
/usr/bin/python3 - "$out/nozzle_np2.mesh.xdmf" <<'PY'
import sys, meshio, numpy as np
m = meshio.read(sys.argv[1])
print(m)
quads = sum(len(c.data) for c in m.cells if c.type == "quad")
patch = np.concatenate([d for d in m.cell_data["patch"]]) if "patch" in m.cell_data else np.array([])
print(f"{len(m.points)} points, {quads} quads, patches {sorted(set(patch.tolist()))}")
sys.exit(0 if quads > 0 else 1)
PY
