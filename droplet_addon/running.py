"""Which droplets are being relaxed right now by a modal run (so other operators can grey out)."""
from __future__ import annotations

_runs: dict[str, object] = {}


def start(uid: str, session) -> None:
    _runs[uid] = session


def stop(uid: str) -> None:
    _runs.pop(uid, None)


def session_of(obj):
    """The RelaxSession running on ``obj``'s droplet, or None."""
    return _runs.get(obj.droplet.uid) if obj is not None else None


def any_running() -> bool:
    return bool(_runs)


def clear() -> None:
    _runs.clear()
