"""One BLAS thread around the engine's small dense kernels, when threadpoolctl is available.

The solver's products are small (a 64 x 64 grid's basis bands are a few hundred rows): OpenBLAS
spends more time waking and synchronising its threads than computing, so a relax with the default
threads (what Blender, which loads numpy before any add-on, and most users run) was 1.5 to 3 times
slower than with ``OPENBLAS_NUM_THREADS=1``. :func:`single_blas_thread` limits the BLAS libraries
numpy and scipy loaded to one thread for the duration of a ``with`` block and restores their
setting afterwards (about 15 us per block). Without threadpoolctl (e.g. the legacy Blender zip,
which bundles no wheels) it does nothing: the numbers are the same, only slower.
"""
from __future__ import annotations

import contextlib
from typing import ContextManager

try:
    from threadpoolctl import ThreadpoolController
except ImportError:  # optional: the engine runs without it
    ThreadpoolController = None

_controller = None  # built on first use (it scans the loaded libraries once, ~10 ms)


def available() -> bool:
    """Whether BLAS threads can be limited (threadpoolctl is importable)."""
    return ThreadpoolController is not None


def single_blas_thread() -> ContextManager:
    """A context manager that runs its block with one BLAS thread (a no-op without threadpoolctl)."""
    global _controller
    if ThreadpoolController is None:
        return contextlib.nullcontext()
    if _controller is None:
        _controller = ThreadpoolController()
    return _controller.limit(limits=1, user_api="blas")
