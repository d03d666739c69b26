"""A small progress line on stderr for long sweeps (no dependency).

On a terminal the line is redrawn in place (``\\r``); otherwise (logs, CI) one line is printed
per stage and at every quarter of it, so the output stays short.
"""

from __future__ import annotations

import sys
import time


class Progress:
    """Callable progress reporter ``progress(done, total, label)``.

    Parameters
    ----------
    stream : file-like, optional
        Where to write (default ``sys.stderr``).
    enabled : bool, optional
        False silences it.
    width : int, optional
        Bar width in characters.
    """

    def __init__(self, stream=None, enabled: bool = True, width: int = 24):
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.width = width
        self.t0 = time.perf_counter()
        self._label = None
        self._stage_t0 = self.t0
        self._last_quarter = -1
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._open_line = False

    def __call__(self, done: int, total: int, label: str = ""):
        if not self.enabled:
            return
        now = time.perf_counter()
        if label != self._label:
            self._finish_line()
            self._label = label
            self._stage_t0 = now
            self._last_quarter = -1
        total = max(int(total), 1)
        done = min(max(int(done), 0), total)
        frac = done / total
        if self._tty:
            n = int(round(frac * self.width))
            bar = "#" * n + "." * (self.width - n)
            self.stream.write(f"\r  {label:<22} [{bar}] {done}/{total}  {now - self._stage_t0:6.1f} s")
            self._open_line = True
            if done == total:
                self._finish_line()
        else:
            quarter = int(frac * 4)
            if quarter != self._last_quarter:
                self._last_quarter = quarter
                self.stream.write(f"  {label:<22} {done}/{total}  {now - self._stage_t0:6.1f} s "
                                  f"(total {now - self.t0:.1f} s)\n")
        self.stream.flush()

    def message(self, text: str):
        """Print one line (ends an open progress line first).

        Parameters
        ----------
        text : str
            The message.
        """
        if not self.enabled:
            return
        self._finish_line()
        self.stream.write(text + "\n")
        self.stream.flush()

    def _finish_line(self):
        if self._open_line:
            self.stream.write("\n")
            self._open_line = False
