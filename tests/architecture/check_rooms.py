#!/usr/bin/python3
"""The layering of README's "Architecture" section, checked on every #include of the
production code: each folder includes only the folders listed for it, gmsh.h is included only
in mesher/gmsh, hdf5.h only in io/, mpi.h only where MPI is the job. Prints every violation
(file, line, include) and exits 1 when there is one.

Usage: check_rooms.py REPOSITORY_ROOT     (--self-test: the checker finds planted violations)
"""
import pathlib
import re
import sys

MESHER = ["mesher/core", "mesher/gmsh", "mesher/background", "mesher/smt", "mesher/cases"]
# folder → the project folders its files may include (its own is always allowed)
ALLOWED = {
    "mesher/core": [],
    "mesher/gmsh": ["mesher/core"],
    "mesher/background": ["mesher/core"],
    "mesher/smt": ["mesher/core"],
    "mesher/cases": ["mesher/core", "mesher/gmsh"],
    "adapt": ["mesher/core"],
    "io": ["mesher/core"],
    "fe_bridge/solver": ["mesher/core"],
    "fe_bridge/process": ["mesher/core"],
    "fe_bridge/api": MESHER,
    "fe_bridge/chart": MESHER + ["adapt"],
    "fe_bridge/quality": MESHER + ["fe_bridge/chart"],
    "fe_bridge/driver": MESHER + ["io", "fe_bridge/api", "fe_bridge/quality"],
    "fe_bridge/convert": MESHER + ["fe_bridge/api", "fe_bridge/chart", "fe_bridge/driver"],
    "fe_bridge/transfer": MESHER + ["adapt", "io", "fe_bridge/api", "fe_bridge/chart"],
    "fe_bridge/metric": MESHER + ["adapt", "fe_bridge/api", "fe_bridge/driver", "fe_bridge/transfer"],
    "fe_bridge/adaptive": MESHER + ["adapt", "fe_bridge/api", "fe_bridge/transfer", "fe_bridge/solver"],
    "fe_bridge/bench": MESHER + ["adapt", "io"] + [f"fe_bridge/{r}" for r in
                        ("api", "chart", "quality", "driver", "convert", "transfer", "metric", "adaptive")],
    "fe_bridge/cli": None,  # the command line may include everything
}
SYSTEM_ONLY = {  # a system header → the folders (or files) that alone may include it
    "gmsh.h": ["mesher/gmsh"],
    "hdf5.h": ["io"],
    "mpi.h": ["io/write_h5.hpp", "io/write_h5.cpp", "fe_bridge/api/api_mpi.hpp",
              "fe_bridge/driver", "fe_bridge/cli", "fe_bridge/bench"],
}
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def folder_of(rel):
    for f in sorted(ALLOWED, key=len, reverse=True):
        if rel.startswith(f + "/"):
            return f
    return None


def main(root):
    root = pathlib.Path(root)
    bad = []
    n_files = 0
    for top in ("mesher", "adapt", "io", "fe_bridge"):
        for p in sorted((root / top).rglob("*")):
            if p.suffix not in (".cpp", ".hpp"):
                continue
            rel = p.relative_to(root).as_posix()
            folder = folder_of(rel)
            if folder is None:
                bad.append(f"{rel}: in no folder of the architecture (add it to check_rooms.py and README)")
                continue
            n_files += 1
            for k, line in enumerate(p.read_text(errors="replace").splitlines(), 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                kind, inc = m.groups()
                if kind == "<":
                    only = SYSTEM_ONLY.get(inc)
                    if only and not any(rel == o or rel.startswith(o + "/") for o in only):
                        bad.append(f"{rel}:{k}: includes <{inc}> (only {', '.join(only)} may)")
                    continue
                target = folder_of(inc)
                if target is None or target == folder or ALLOWED[folder] is None:
                    continue
                if target not in ALLOWED[folder]:
                    bad.append(f"{rel}:{k}: includes \"{inc}\" ({folder} may include {', '.join(ALLOWED[folder]) or 'nothing else'})")
    for b in bad:
        print(b)
    print(f"{n_files} files checked, {len(bad)} violations")
    return 1 if bad else 0


def self_test():
    """A tree with one violation of each kind: the checker must find exactly those."""
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        files = {
            "mesher/core/a.hpp": '#include "fe_bridge/api/api.hpp"\n',  # core includes the API
            "mesher/smt/b.cpp": "#include <gmsh.h>\n",                  # Gmsh outside mesher/gmsh
            "fe_bridge/api/api.hpp": "#include <mpi.h>\n",             # MPI in the serial API
            "fe_bridge/driver/c.cpp": '#include "fe_bridge/metric/m.hpp"\n',  # a later room
            "fe_bridge/metric/m.hpp": '#include "fe_bridge/driver/c.hpp"\n',  # allowed
        }
        for rel, text in files.items():
            f = pathlib.Path(d) / rel
            f.parent.mkdir(parents=True, exist_ok=True)
            f.write_text(text)
        import io
        import contextlib
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            rc = main(d)
        lines = [l for l in out.getvalue().splitlines() if "violations" not in l]
        print(out.getvalue(), end="")
        ok = rc == 1 and len(lines) == 4
        print("self-test", "passed" if ok else "FAILED")
        return 0 if ok else 1


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--self-test":
        sys.exit(self_test())
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
