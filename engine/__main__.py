"""``python -m engine``: the engine's command line (see ``engine.cli``)."""
import sys

from .cli import main

# Guarded: a sweep's Dask workers are spawned processes that import this module again as
# ``__mp_main__``; they must not run the command line.
if __name__ == "__main__":
    sys.exit(main())
