#!/usr/bin/python3
"""Seeded mutation fuzzing of aniquad's file inputs.

Valid seeds are made first (a plate triangulation as .msh and .h5, a mesh output .h5, a
prior solution as meshio's .xdmf + .h5 and as a Gmsh .msh with node data); then each case
mutates one seed (bytes: flip, insert, delete, truncate, repeat a chunk; text: a number
replaced by nan, inf, -1, 0, 1e308 or a huge integer, a line dropped or repeated; HDF5
structure through h5py: a dataset's values made NaN, negative, out of range or huge, its
shape changed, a dataset removed) and runs it through `mesh --metric-from`, `convert`,
`adapt` or `quality` with a time limit.

Exit codes 0, 1 and 2 are answers; 3 (a bug), a signal (a crash) or the time limit (a hang)
are failures: their inputs are kept under WORKDIR/failures. Prints a table per command and
one summary line; exits 1 if anything failed.

Usage: fuzz_cli.py EXE WORKDIR [--count N] [--seed S] [--jobs J] [--timeout T]
"""
import argparse
import concurrent.futures as cf
import os
import random
import re
import shutil
import subprocess
import sys

import numpy as np

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
# In the sanitizer build a report must not look like exit 1 (the sanitizers' default code).
# (and the table of suppressions used is not printed after the error line).
for var, extra in (("ASAN_OPTIONS", "exitcode=66"), ("LSAN_OPTIONS", "exitcode=66:print_suppressions=0"),
                   ("UBSAN_OPTIONS", "exitcode=67:print_stacktrace=1")):
    ENV[var] = (ENV[var] + ":" if ENV.get(var) else "") + extra


def run(exe, args, cwd, timeout):
    try:
        p = subprocess.run([exe, "-q"] + args, cwd=cwd, env=ENV, capture_output=True, timeout=timeout)
        return p.returncode, p.stderr.decode(errors="replace")
    except subprocess.TimeoutExpired:
        return "hang", ""


def make_seeds(exe, seeds):
    os.makedirs(seeds, exist_ok=True)
    for args in (["mesh", "--case", "plate", "--metric-iso", "0.12", "--stage", "background", "-o", "tri.msh"],
                 ["mesh", "--case", "plate", "--metric-iso", "0.12", "--stage", "background", "-o", "tri.h5"],
                 ["mesh", "--case", "plate", "--metric-iso", "0.12", "-o", "out.h5"]):
        rc, err = run(exe, args, seeds, 120)
        if rc != 0:
            sys.exit(f"seed {' '.join(args)}: exit {rc}\n{err}")
    import h5py
    import meshio
    with h5py.File(os.path.join(seeds, "out.h5"), "r") as f:
        pts = f["/Mesh/geometry"][()]
        quads = f["/Mesh/topology"][()]
    u = np.sin(3 * pts[:, 0]) * pts[:, 1]
    m = meshio.Mesh(pts, [("quad", quads)], point_data={"u": u})
    meshio.write(os.path.join(seeds, "prior.xdmf"), m)
    meshio.write(os.path.join(seeds, "prior.msh"), m, file_format="gmsh")
    for f in ("tri.quality.json", "out.quality.json"):
        os.remove(os.path.join(seeds, f))


NUMBER = re.compile(rb"-?\d+(\.\d+)?([eE][-+]?\d+)?")
REPLACEMENTS = [b"nan", b"inf", b"-inf", b"-1", b"0", b"1e308", b"999999999999", b"-7", b"3.5", b"1e-300"]


def mutate_bytes(data, rng):
    data = bytearray(data)
    kind = rng.choice(["flip", "insert", "delete", "truncate", "repeat", "zero"])
    if not data:
        return bytes(data), kind
    i = rng.randrange(len(data))
    if kind == "flip":
        for _ in range(rng.randint(1, 8)):
            j = rng.randrange(len(data))
            data[j] ^= 1 << rng.randrange(8)
    elif kind == "insert":
        data[i:i] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 64)))
    elif kind == "delete":
        del data[i:i + rng.randint(1, 256)]
    elif kind == "truncate":
        del data[i:]
    elif kind == "repeat":
        n = rng.randint(1, 512)
        data[i:i] = data[i:i + n]
    else:
        data[i:i + rng.randint(1, 128)] = bytes(min(128, len(data) - i))
    return bytes(data), kind


def mutate_text(data, rng):
    kind = rng.choice(["number", "number", "number", "drop-line", "repeat-line", "bytes"])
    if kind == "bytes":
        return mutate_bytes(data, rng)
    if kind == "number":
        spans = [m.span() for m in NUMBER.finditer(data)]
        if not spans:
            return mutate_bytes(data, rng)
        for _ in range(rng.randint(1, 3)):
            a, b = rng.choice(spans)
            data = data[:a] + rng.choice(REPLACEMENTS) + data[b:]
            spans = [m.span() for m in NUMBER.finditer(data)]
        return data, kind
    lines = data.split(b"\n")
    i = rng.randrange(len(lines))
    if kind == "drop-line":
        del lines[i]
    else:
        lines.insert(i, lines[i])
    return b"\n".join(lines), kind


def mutate_h5(path, rng):
    """Structural mutation in place; returns its name."""
    import h5py
    with h5py.File(path, "r+") as f:
        names = []
        f.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
        if not names:
            return "empty"
        name = rng.choice(names)
        d = f[name]
        a = d[()]
        kind = rng.choice(["nan", "negative", "out-of-range", "huge", "shape", "remove", "dtype"])
        if a.size == 0 and kind not in ("remove", "shape"):
            kind = "remove"
        flat = a.reshape(-1).copy() if a.size else a
        idx = rng.randrange(flat.size) if flat.size else 0
        if kind == "nan" and a.dtype.kind == "f":
            flat[idx] = np.nan
        elif kind in ("nan", "negative"):
            flat[idx] = -1 if a.dtype.kind in "iu" and a.dtype.kind != "u" else -1.0
        elif kind == "out-of-range":
            flat[idx] = flat.max() + 1 + rng.randrange(1000) if a.dtype.kind in "iu" else 1e300
        elif kind == "huge":
            flat[idx] = np.iinfo(a.dtype).max if a.dtype.kind in "iu" else np.inf
        if kind in ("nan", "negative", "out-of-range", "huge"):
            del f[name]
            f.create_dataset(name, data=flat.reshape(a.shape))
        elif kind == "shape":
            del f[name]
            cut = a[: max(0, len(a) - rng.randint(1, 5))] if a.ndim else a
            f.create_dataset(name, data=cut if rng.random() < 0.5 else a.reshape(-1))
        elif kind == "remove":
            del f[name]
        else:
            del f[name]
            f.create_dataset(name, data=a.astype(np.float32 if a.dtype.kind in "iu" else np.int32))
    return f"{kind} {name}"


# What each case runs: the seed file(s) it copies, the one it mutates, how, and the command.
TARGETS = [
    ("convert .msh", ["tri.msh"], "tri.msh", "text", ["convert", "tri.msh", "--metric-iso", "0.12", "-o", "o.h5"]),
    ("convert .h5", ["tri.h5", "tri.xdmf"], "tri.h5", "h5", ["convert", "tri.h5", "--metric-iso", "0.12", "-o", "o.h5"]),
    ("convert .h5 bytes", ["tri.h5"], "tri.h5", "bytes", ["convert", "tri.h5", "--metric-iso", "0.12", "-o", "o.h5"]),
    ("adapt .xdmf", ["prior.xdmf", "prior.h5"], "prior.xdmf", "text",
     ["adapt", "prior.xdmf", "--field", "u", "--complexity", "150", "-o", "o.h5"]),
    ("adapt .xdmf's .h5", ["prior.xdmf", "prior.h5"], "prior.h5", "h5",
     ["adapt", "prior.xdmf", "--field", "u", "--complexity", "150", "-o", "o.h5"]),
    ("adapt .msh", ["prior.msh"], "prior.msh", "text",
     ["adapt", "prior.msh", "--field", "u", "--complexity", "150", "-o", "o.h5"]),
    ("mesh --metric-from", ["prior.xdmf", "prior.h5"], "prior.xdmf", "text",
     ["mesh", "--case", "plate", "--metric-from", "prior.xdmf", "--field", "u", "--complexity", "150", "-o", "o.h5"]),
    ("quality .h5", ["out.h5", "out.xdmf"], "out.h5", "h5", ["quality", "out.h5"]),
    ("quality .h5 bytes", ["out.h5"], "out.h5", "bytes", ["quality", "out.h5"]),
]


def one_case(exe, seeds, work, seed, i, timeout):
    rng = random.Random(seed * 1_000_003 + i)
    label, files, victim, how, args = TARGETS[i % len(TARGETS)]
    d = os.path.join(work, f"case{i}")
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    for f in files:
        shutil.copy(os.path.join(seeds, f), d)
    p = os.path.join(d, victim)
    if how == "h5":
        try:
            what = mutate_h5(p, rng)
        except Exception as e:  # h5py could not apply it: mutate bytes instead
            with open(p, "rb") as fh:
                data, what = mutate_bytes(fh.read(), rng)
            with open(p, "wb") as fh:
                fh.write(data)
            what = f"bytes {what} ({type(e).__name__})"
    else:
        with open(p, "rb") as fh:
            data = fh.read()
        data, what = (mutate_text if how == "text" else mutate_bytes)(data, rng)
        with open(p, "wb") as fh:
            fh.write(data)
    rc, err = run(exe, args, d, timeout)
    bad = rc == "hang" or rc == 3 or not isinstance(rc, int) or rc < 0 or rc > 3
    last = err.strip().splitlines()[-1] if err.strip() else ""
    one_line = rc != 1 or last.startswith("error: ")
    if bad or not one_line:
        keep = os.path.join(work, "failures", f"case{i}")
        shutil.rmtree(keep, ignore_errors=True)
        shutil.copytree(d, keep)
        with open(os.path.join(keep, "README"), "w") as fh:
            fh.write(f"{label}: {what}\naniquad -q {' '.join(args)}\nexit: {rc}\n{err}\n")
    shutil.rmtree(d, ignore_errors=True)
    return label, what, rc, bad, one_line, last


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("work")
    ap.add_argument("--count", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=10.0)
    ap.add_argument("--only", type=int, nargs="*", help="run only these case numbers")
    ap.add_argument("--verbose", action="store_true", help="print every case's exit code and last line")
    a = ap.parse_args()
    a.exe = os.path.abspath(a.exe)
    shutil.rmtree(a.work, ignore_errors=True)
    seeds = os.path.join(a.work, "seeds")
    make_seeds(a.exe, seeds)
    rows = {}
    failures, no_line = [], []
    with cf.ThreadPoolExecutor(a.jobs) as pool:
        ids = a.only if a.only else list(range(a.count))
        futs = [pool.submit(one_case, a.exe, seeds, a.work, a.seed, i, a.timeout) for i in ids]
        for i, fu in zip(ids, futs):
            label, what, rc, bad, one_line, last = fu.result()
            if a.verbose:
                print(f"case{i} {label} ({what}): exit {rc}: {last}")
            r = rows.setdefault(label, {0: 0, 1: 0, 2: 0, "bad": 0})
            if bad:
                r["bad"] += 1
                failures.append(f"case{i} {label} ({what}): exit {rc}")
            else:
                r[rc] += 1
            if not one_line:
                no_line.append(f"case{i} {label} ({what}): exit 1 without a last 'error:' line: {last!r}")
    print(f"{'input':<22} {'runs':>5} {'exit 0':>7} {'exit 1':>7} {'exit 2':>7} {'crash/hang/3':>13}")
    for label, r in rows.items():
        n = r[0] + r[1] + r[2] + r["bad"]
        print(f"{label:<22} {n:>5} {r[0]:>7} {r[1]:>7} {r[2]:>7} {r['bad']:>13}")
    for f in failures + no_line:
        print("FAIL:", f)
    print(f"{len(ids)} mutations (seed {a.seed}): {len(failures)} crashes, hangs over {a.timeout:g} s or exit 3; "
          f"{len(no_line)} errors without their one line")
    return 1 if failures or no_line else 0


if __name__ == "__main__":
    sys.exit(main())
