"""Errors of the reconstruction: bad scans and cancelled fits."""
from __future__ import annotations


class ScanError(ValueError):
    """A scan that cannot be fitted: the message is one line saying what is wrong and what to pass."""


class FitCancelled(RuntimeError):
    """The progress callback asked the fit to stop (a host's Esc)."""
