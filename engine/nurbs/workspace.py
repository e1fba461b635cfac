"""Scratch memory of tensor-grid evaluations, kept from one call to the next.

A 200 x 200 geometry evaluation needs ~5 MB of temporaries. Allocated afresh, they go back to the
kernel when the call ends (glibc trims its heap once more than about twice the largest block it
has seen is free), and the next call faults every page in again: ~0.25 ms per MB, as much as the
arithmetic done on it. :func:`workspace` hands out buffers from a per-thread pool instead, which
keeps the buffers of the previous evaluation.
"""
from __future__ import annotations

import threading
from contextlib import contextmanager
from math import prod

import numpy as np

_KEEP = 32 << 20  # bytes the pool may keep between evaluations
_local = threading.local()


class Workspace:
    """A pool of float64 buffers by size. :meth:`empty` is np.empty for the temporaries of a
    :meth:`scope`; they return to the pool when that scope ends. When the outermost scope ends the
    pool keeps the buffers that scope used, if they total at most 32 MB, and nothing else."""

    def __init__(self):
        self._free: dict[int, list] = {}
        self._taken: list = []
        self._used: dict[int, np.ndarray] = {}  # id -> buffer, handed out since the outermost scope began
        self._depth = 0

    def empty(self, shape) -> np.ndarray:
        """An uninitialised float64 array of ``shape``, valid until the current scope ends."""
        size = prod(shape)
        free = self._free.get(size)
        buffer = free.pop() if free else np.empty(size)
        self._taken.append(buffer)
        self._used[id(buffer)] = buffer
        return buffer.reshape(shape)

    @contextmanager
    def scope(self):
        """Arrays taken inside return to the pool on exit (nested scopes: the inner ones first)."""
        mark = len(self._taken)
        self._depth += 1
        try:
            yield self
        finally:
            self._depth -= 1
            for buffer in self._taken[mark:]:
                self._free.setdefault(buffer.size, []).append(buffer)
            del self._taken[mark:]
            if self._depth == 0:
                self._free = {}
                if sum(buffer.nbytes for buffer in self._used.values()) <= _KEEP:
                    for buffer in self._used.values():
                        self._free.setdefault(buffer.size, []).append(buffer)
                self._used = {}


def workspace() -> Workspace:
    """This thread's workspace."""
    if not hasattr(_local, "workspace"):
        _local.workspace = Workspace()
    return _local.workspace
