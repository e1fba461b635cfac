"""Parameter sweeps: one engine command run over the Cartesian product of lists of its options.

- ``engine.sweep.spec``: the spec file (JSON/TOML), ``load_spec``, ``SpecError``;
- ``engine.sweep.options``: a command's options read from its own argparse parser;
- ``engine.sweep.document``: paths into a JSON file an option names (``substrate.patches[0].radius``);
- ``engine.sweep.cases``: the checked cases, each a command line;
- ``engine.sweep.execute``: one case run in this process through ``engine.cli.run_command``;
- ``engine.sweep.rows`` / ``engine.sweep.results``: the rows and the CSV/Parquet file, resumable;
- ``engine.sweep.driver``: the Dask driver (``run_sweep``), ``engine.sweep.progress``, ``engine.sweep.plot``.

Nothing here imports Dask, pyarrow or matplotlib until it is used: the engine runs without them.
"""
from .cases import Case, expand_cases
from .driver import SweepReport, run_sweep
from .execute import run_case
from .plot import plot_results
from .results import ResultsWriter, read_rows
from .spec import SpecError, SweepSpec, load_spec, parse_spec

__all__ = ["Case", "ResultsWriter", "SpecError", "SweepReport", "SweepSpec", "expand_cases", "load_spec",
           "parse_spec", "plot_results", "read_rows", "run_case", "run_sweep"]
