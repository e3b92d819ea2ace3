"""One status line on stderr, rewritten in place: only on a terminal and only when enabled
(never in a pipe, never with --quiet)."""

from __future__ import annotations

import sys


class StatusLine:
    """A line on stderr that ``show`` rewrites and ``done`` clears."""

    def __init__(self, enabled: bool) -> None:
        self.enabled = enabled and sys.stderr.isatty()
        self.width = 0

    def show(self, text: str) -> None:
        """Replace the line with ``text``."""
        if self.enabled:
            sys.stderr.write("\r" + text.ljust(self.width))
            sys.stderr.flush()
            self.width = len(text)

    def done(self) -> None:
        """Clear the line (again harmless)."""
        if self.enabled and self.width:
            sys.stderr.write("\r" + " " * self.width + "\r")
            sys.stderr.flush()
            self.width = 0
