#!/bin/bash
# `aniquad mesh --case nozzle` under mpirun with P = 1, 2, 4 writes the same file: identical
# /Mesh/geometry, /Mesh/topology, /Mesh/patch and /Boundary datasets; so does a run the surface
# repair meshed again with refined sizes (MODERN_Sink_1 at 7.4); names, second order, and
# `aniquad adapt` on a multi-patch prior (meshed twice for its complexity). Then an error on the
# ranks (a geometry file that does not exist) is reported once, exit 1, and no rank hangs.
# Usage: mpi_identical.sh ANIQUAD_EXE MPIEXEC WORKDIR
set -u
exe=$1 mpiexec=$2 dir=$3
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

for p in 1 2 4; do
  timeout 120 "$mpiexec" --oversubscribe -np $p "$exe" -q mesh --case nozzle -o nozzle_np$p.h5 \
    > np$p.out 2> np$p.err || { cat np$p.err; fail "np=$p exited $?"; }
  [ -f nozzle_np$p.h5 ] || fail "np=$p wrote no nozzle_np$p.h5"
done

/usr/bin/python3 - <<'PY' || fail "datasets differ"
import h5py, numpy as np, sys
names = ["/Mesh/geometry", "/Mesh/topology", "/Mesh/patch", "/Boundary/edges", "/Boundary/curve"]
files = [h5py.File(f"nozzle_np{p}.h5", "r") for p in (1, 2, 4)]
ok = True
for n in names:
    ref = files[0][n][()]
    for p, f in zip((2, 4), files[1:]):
        if n not in f:
            print(f"np={p}: {n} missing"); ok = False; continue
        a = f[n][()]
        if a.shape != ref.shape or not np.array_equal(a, ref):
            print(f"np={p}: {n} differs (shape {a.shape} vs {ref.shape})"); ok = False
    print(f"{n}: shape {ref.shape}")
sys.exit(0 if ok else 1)
PY

# The surface repair's refinement (pipeline.hpp run_stages): every rank builds the same refined
# metric from every patch's defects, so a repaired run is the same file at P = 1 and 2.
sink=/usr/share/opencascade/data/occ/MODERN_Sink_1.brep
[ -f "$sink" ] || fail "$sink missing (package occt-misc, a dependency of libgmsh-dev)"
for p in 1 2; do
  timeout 180 "$mpiexec" --oversubscribe -np $p "$exe" -q mesh "$sink" --metric-iso 7.4 -o sink_np$p.h5 \
    > sink$p.out 2> sink$p.err || { cat sink$p.err; fail "sink np=$p exited $?"; }
  grep -q 'meshed again with the sizes divided by up to' sink$p.err || { cat sink$p.err; fail "sink np=$p: no refinement"; }
done
/usr/bin/python3 - <<'PY' || fail "refined datasets differ"
import h5py, numpy as np, sys
a, b = h5py.File("sink_np1.h5", "r"), h5py.File("sink_np2.h5", "r")
bad = [n for n in ["/Mesh/geometry", "/Mesh/topology", "/Mesh/patch", "/Mesh/metric", "/Mesh/quality",
                 "/Boundary/edges", "/Boundary/curve"] if not np.array_equal(a[n][()], b[n][()])]
print("refined sink: quads", a["/Mesh/topology"].shape[0], "differ:", bad)
sys.exit(1 if bad else 0)
PY

# Names and physical groups (written by rank 0, the per-element tags by every rank): the same at
# P = 1 and 2.
cp "$(dirname "$(readlink -f "$0")")/../../examples/two_squares.geo" two.geo || fail "examples/two_squares.geo missing"
for p in 1 2; do
  timeout 60 "$mpiexec" --oversubscribe -np $p "$exe" -q mesh two.geo --metric-iso 0.05 -o two_np$p.h5 \
    > two$p.out 2> two$p.err || { cat two$p.err; fail "two.geo np=$p exited $?"; }
done
/usr/bin/python3 - <<'PY' || fail "names or physical tags differ"
import h5py, numpy as np, sys
a, b = h5py.File("two_np1.h5", "r"), h5py.File("two_np2.h5", "r")
names = ["/Mesh/topology", "/Mesh/physical", "/Boundary/physical", "/Names/dim", "/Names/tag", "/Names/physical",
         "/Names/name", "/Names/offsets", "/Names/entities"]
bad = [n for n in names if n not in b or not np.array_equal(a[n][()], b[n][()])]
print("two.geo: names", [s.decode() for s in a["/Names/name"][()]], "differ:", bad)
sys.exit(1 if bad or sorted(set(a["/Mesh/physical"][()])) != [21, 22] else 0)
PY

# Second-order quads: the edge middles are numbered by curve edge and by patch, never by rank.
for p in 1 2 4; do
  timeout 120 "$mpiexec" --oversubscribe -np $p "$exe" -q mesh --case nozzle --order 2 -o q9_np$p.h5 \
    > q9$p.out 2> q9$p.err || { cat q9$p.err; fail "order 2 np=$p exited $?"; }
done
/usr/bin/python3 - <<'PY' || fail "order 2 datasets differ"
import h5py, numpy as np, sys
f = [h5py.File(f"q9_np{p}.h5", "r") for p in (1, 2, 4)]
names = ["/Mesh/geometry", "/Mesh/topology", "/Mesh/metric", "/Boundary/edges", "/Boundary/curve"]
bad = [(p, n) for p, g in zip((2, 4), f[1:]) for n in names if not np.array_equal(f[0][n][()], g[n][()])]
print("order 2 nozzle: topology", f[0]["/Mesh/topology"].shape, "differ:", bad)
sys.exit(1 if bad or f[0]["/Mesh/topology"].shape[1] != 9 else 0)
PY

# Sub-patches: the cylinder's one patch cut into 16 pieces (--subpatch-quads 5000), taken by
# the ranks (tickets; "2s": dealt beforehand, --dealing static) and stitched by one: the same file
# at P = 1, 2, 4 and 2s (metric and quality included), and a piece's failure on one rank ends
# every rank with the same message.
for p in 1 2 4 2s; do
  n=${p%s}; dealing=dynamic; [ "$p" = 2s ] && dealing=static
  timeout 120 "$mpiexec" --oversubscribe -np $n "$exe" --json mesh --case cylinder --param c=0.04 \
    --subpatch-quads 5000 --dealing $dealing -o sub_np$p.h5 > sub$p.out 2> sub$p.err ||
    { cat sub$p.err; fail "subpatch np=$p exited $?"; }
done
/usr/bin/python3 - <<'PY' || fail "subpatch datasets differ"
import h5py, json, numpy as np, sys
runs = ("1", "2", "4", "2s")
f = [h5py.File(f"sub_np{p}.h5", "r") for p in runs]
names = ["/Mesh/geometry", "/Mesh/topology", "/Mesh/patch", "/Mesh/metric", "/Mesh/quality", "/Boundary/edges",
         "/Boundary/curve"]
bad = [(p, n) for p, g in zip(runs[1:], f[1:]) for n in names if not np.array_equal(f[0][n][()], g[n][()])]
r = [json.load(open(f"sub{p}.out")) for p in runs]
pieces = [x["patches"][0]["sub_patches"] for x in r]
ranks = [sorted({q["rank"] for q in x["patches"][0]["pieces"]}) for x in r]
# The report's quality (joined from the pieces' far sides and the stitch's near side) is the
# same at every P; every rank's peak memory is reported.
same_quality = all(x["quality"] == r[0]["quality"] for x in r[1:])
peaks = [x["peak_rss_bytes"] for x in r]
peaks_ok = [len(q) for q in peaks] == [1, 2, 4, 2] and all(v > 0 for q in peaks for v in q)
# Every rank's seconds on its items are reported; the pieces were taken by more than one rank
# (by tickets, which rank takes how many is not fixed; dealt beforehand, both ranks have 8).
busy = [x["rank_item_seconds"] for x in r]
busy_ok = [len(b) for b in busy] == [1, 2, 4, 2] and all(v > 0 for b in busy for v in b)
static_share = sorted(sum(q["rank"] == k for q in r[3]["patches"][0]["pieces"]) for k in (0, 1))
ranks_ok = ranks[0] == [0] and ranks[1] == [0, 1] and len(ranks[2]) >= 2 and ranks[3] == [0, 1] and static_share == [8, 8]
print("subpatch cylinder: quads", f[0]["/Mesh/topology"].shape[0], "pieces", pieces, "piece ranks", ranks, "differ:", bad,
      "same report quality:", same_quality, "peaks:", peaks, "busy:", busy, "static share:", static_share)
sys.exit(1 if bad or pieces != [16] * 4 or not ranks_ok or not same_quality or not peaks_ok or not busy_ok else 0)
PY

# The MPI batch form of the adaptive loop: `aniquad adapt` on a multi-patch prior (a capped
# cylinder, 3 patches, two fields) at N = 5000, where the first mesh is more than 5 % off N and
# the job is meshed again in the scaled metric (the count is global): the same file at P = 1, 2, 4,
# fields included.
printf 'SetFactory("OpenCASCADE");\nCylinder(1) = {0, 0, 0, 0, 0, 1, 0.5};\n' > cyl.geo
"$exe" -q mesh cyl.geo --metric-iso 0.05 -o cyl_prior.h5 || fail "cylinder prior"
/usr/bin/python3 - <<'PY' || fail "cylinder prior's fields"
import h5py, numpy as np
with h5py.File("cyl_prior.h5", "r+") as f:
    x = f["/Mesh/geometry"][()]
    f.create_dataset("/Fields/u", data=np.tanh((x[:, 2] + 0.4 * x[:, 0] - 0.6) / 0.04))
    f.create_dataset("/Fields/v", data=np.stack([x[:, 0] ** 2, np.sin(3 * x[:, 1])], 1))
PY
for p in 1 2 4 2s; do
  n=${p%s}; dealing=dynamic; [ "$p" = 2s ] && dealing=static
  timeout 120 "$mpiexec" --oversubscribe -np $n "$exe" --json adapt cyl_prior.h5 --geometry cyl.geo --field u \
    --complexity 5000 --dealing $dealing -o cyl_np$p.h5 > cyl$p.out 2> cyl$p.err ||
    { cat cyl$p.err; fail "adapt np=$p exited $?"; }
done
/usr/bin/python3 - <<'PY' || fail "adapt datasets differ"
import h5py, json, numpy as np, sys
runs = ("1", "2", "4", "2s")
f = [h5py.File(f"cyl_np{p}.h5", "r") for p in runs]
names = []
f[0].visit(lambda n: names.append(n) if isinstance(f[0][n], h5py.Dataset) else None)
bad = [(p, n) for p, g in zip(runs[1:], f[1:]) for n in names if n not in g or not np.array_equal(f[0][n][()], g[n][()])]
c = [json.load(open(f"cyl{p}.out"))["complexity"] for p in runs]
print("adapt cylinder: quads", f[0]["/Mesh/topology"].shape[0], "patches", sorted(set(f[0]["/Mesh/patch"][()])),
      "fields", sorted(f[0]["/Fields"].keys()), "complexity", c[0], "differ:", bad)
sys.exit(1 if bad or any(x != c[0] for x in c[1:]) or c[0]["scale"] == 1.0 or len(set(f[0]["/Mesh/patch"][()])) != 3
         or sorted(f[0]["/Fields"].keys()) != ["u", "v"] else 0)
PY

# An error on every rank: one message, exit 1, no hang (timeout gives 124).
timeout 60 "$mpiexec" --oversubscribe -np 2 "$exe" mesh nowhere.step --metric-iso 1 -o bad.h5 > bad.out 2> bad.err
rc=$?
[ $rc -eq 124 ] && fail "np=2 error run hung"
[ $rc -eq 1 ] || { cat bad.err; fail "np=2 error run exited $rc, expected 1"; }
n=$(grep -c '^error: ' bad.err)
[ "$n" -eq 1 ] || { cat bad.err; fail "expected one 'error:' line, got $n"; }
grep -q 'nowhere.step' bad.err || fail "error does not name nowhere.step"
[ -e bad.h5 ] && fail "bad.h5 written"
echo "PASS"
