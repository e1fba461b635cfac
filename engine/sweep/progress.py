"""A one-line progress bar on stderr, drawn only when stderr is a terminal (logs and pipes stay clean)."""
from __future__ import annotations

import sys
import time


class ProgressBar:
    """``sweep [#########-----------] 12/30 cases  1 failed  0:42 elapsed  ~1:03 left``."""

    def __init__(self, total: int, stream=None, width: int = 24, enabled: bool | None = None):
        self.total, self.done, self.failed = total, 0, 0
        self.stream = sys.stderr if stream is None else stream
        self.width = width
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self._start = time.monotonic()
        self._draw()

    def update(self, ok: bool) -> None:
        """One more case finished (``ok``: its status is ``ok``)."""
        self.done += 1
        self.failed += not ok
        self._draw()

    def close(self) -> None:
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()

    def _draw(self) -> None:
        if not self.enabled:
            return
        elapsed = time.monotonic() - self._start
        filled = self.width * self.done // max(self.total, 1)
        left = f"  ~{_clock(elapsed / self.done * (self.total - self.done))} left" if self.done else ""
        failed = f"  {self.failed} failed" if self.failed else ""
        self.stream.write(f"\rsweep [{'#' * filled}{'-' * (self.width - filled)}] {self.done}/{self.total} "
                          f"cases{failed}  {_clock(elapsed)} elapsed{left}\033[K")
        self.stream.flush()


def _clock(seconds: float) -> str:
    minutes, secs = divmod(int(round(seconds)), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes}:{secs:02d}"
