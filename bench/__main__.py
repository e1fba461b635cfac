"""``python -m bench [MODULE] [ARGS]``: run a benchmark module (default: nurbs_peers).

``python -m bench`` runs the NURBS core against splipy and geomdl (bench/nurbs_peers.py);
``python -m bench evolver ...`` (or any other module of this package with a ``main(argv)``) runs
that one with the remaining arguments.
"""
import importlib
import os
import sys

# One BLAS thread for every peer, set before numpy loads: these problems are far below the size
# where BLAS threads pay, and on a shared 2-core machine a threaded 100 x 100 solve waits for a
# scheduler tick (measured: 0.2 ms alone, 28-40 ms next to one busy process).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")


def main(argv: list[str]) -> int:
    name, rest = ("nurbs_peers", argv) if not argv or argv[0].startswith("-") else (argv[0], argv[1:])
    try:
        module = importlib.import_module(f"bench.{name}")
    except ModuleNotFoundError as exc:
        if exc.name != f"bench.{name}":
            raise
        print(f"python -m bench: error: no benchmark module bench/{name}.py", file=sys.stderr)
        return 2
    if not hasattr(module, "main"):
        print(f"python -m bench: error: bench.{name} has no main(argv)", file=sys.stderr)
        return 2
    return int(module.main(rest) or 0)


sys.exit(main(sys.argv[1:]))
