"""Progress of long computations: the server's event stream read, and the
bar drawn for ``progress=True`` (tqdm when installed)."""
from __future__ import annotations

import contextlib
import sys
from typing import Callable, Iterable, Iterator

# The server's SSE answer (docs/api.md "Progress and cancellation"): asked
# at a quality no lower than JSON's, so that a refusal stays plain JSON.
ACCEPT = "text/event-stream, application/json"

# The problem a caller's stop is reported as: the api's own (api.h,
# FAPI_PROBLEM_CANCELLED), which the library answers itself.
CANCELLED = {"type": "/problems/cancelled", "title": "Cancelled", "status": 503,
             "detail": "the progress callback stopped the computation"}


def events(lines: Iterable[bytes]) -> Iterator[tuple[str, str]]:
    """(event, data) of each Server-Sent Event in lines (bytes, each with
    its line end); comments skipped, data lines joined by newlines."""
    event, data = "message", []
    for raw in lines:
        line = raw.decode().rstrip("\r\n")
        if not line:
            if data:
                yield event, "\n".join(data)
            event, data = "message", []
        elif not line.startswith(":"):
            name, _, value = line.partition(":")
            value = value[1:] if value.startswith(" ") else value
            if name == "event":
                event = value
            elif name == "data":
                data.append(value)


class _Display:
    """A tqdm bar (made at the first report) when tqdm is importable, else a
    line redrawn on stderr."""

    def __init__(self, **bar):
        try:
            from tqdm import tqdm
        except ImportError:
            tqdm = None
        self._tqdm, self._options, self._bar, self._drawn = tqdm, bar, None, False

    def _show(self, line: str, update: Callable) -> None:
        if self._tqdm is None:
            sys.stderr.write("\r" + line)
            sys.stderr.flush()
            self._drawn = True
            return
        if self._bar is None:
            self._bar = self._tqdm(**self._options)
        update(self._bar)
        self._bar.refresh()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
        elif self._drawn:
            sys.stderr.write("\n")


class _Bar(_Display):
    """A Client's progress=True: how far, and the best peak so far."""

    def __init__(self):
        super().__init__(total=1.0, desc="ftmd", bar_format=(
            "{desc} {percentage:3.0f}%|{bar}| [{elapsed}<{remaining}{postfix}]"))

    def __call__(self, fraction: float, best_peak: float | None) -> bool:
        peak = "" if best_peak is None else f"best peak {best_peak:.4g}"

        def update(bar):
            bar.n = fraction
            bar.set_postfix_str(peak, refresh=False)
        self._show(f"ftmd {fraction:4.0%}  {peak}", update)
        return False


class _Count(_Display):
    """A study's progress=True: the answers counted."""

    def __init__(self, total: int, initial: int):
        super().__init__(total=total, initial=initial, desc="ftmd study", unit="answer")

    def __call__(self, answered: int, total: int) -> None:
        def update(bar):
            bar.n = answered
        self._show(f"ftmd study: {answered} of {total} answered", update)


@contextlib.contextmanager
def _option(progress, make_bar) -> Iterator[Callable | None]:
    """A progress option: None, a callable (as given), or True (the bar
    make_bar() makes, closed at the end)."""
    if progress is True:
        bar = make_bar()
        try:
            yield bar
        finally:
            bar.close()
    else:
        yield progress


def counter(progress, total: int, initial: int):
    """A study's progress option: a callable is told (answered, total)."""
    return _option(progress, lambda: _Count(total, initial))


def reporter(progress):
    """A Client's progress option: a callable is told (fraction, best peak
    or None)."""
    return _option(progress, _Bar)
