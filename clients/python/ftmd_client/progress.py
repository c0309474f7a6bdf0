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


class _Bar:
    """progress=True: a tqdm bar when tqdm is importable, else a line
    redrawn on stderr; shown from the first report."""

    def __init__(self):
        try:
            from tqdm import tqdm
        except ImportError:
            tqdm = None
        self._tqdm, self._bar, self._drawn = tqdm, None, False

    def __call__(self, fraction: float, best_peak: float | None) -> bool:
        peak = "" if best_peak is None else f"best peak {best_peak:.4g}"
        if self._tqdm is None:
            sys.stderr.write(f"\rftmd {fraction:4.0%}  {peak}")
            sys.stderr.flush()
            self._drawn = True
        else:
            if self._bar is None:
                self._bar = self._tqdm(total=1.0, desc="ftmd",
                                       bar_format="{desc} {percentage:3.0f}%|{bar}| {postfix}")
            self._bar.n = fraction
            self._bar.set_postfix_str(peak, refresh=False)
            self._bar.refresh()
        return False

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
        elif self._drawn:
            sys.stderr.write("\n")


class _Count:
    """A study's progress=True: answers counted on a tqdm bar when tqdm is
    importable, else on a line redrawn on stderr."""

    def __init__(self, total: int, initial: int):
        try:
            from tqdm import tqdm
        except ImportError:
            tqdm = None
        self._bar = tqdm(total=total, initial=initial, desc="ftmd study",
                         unit="answer") if tqdm else None
        self._total, self._drawn = total, False

    def __call__(self, answered: int, total: int) -> None:
        if self._bar is not None:
            self._bar.update(answered - self._bar.n)
        else:
            sys.stderr.write(f"\rftmd study: {answered} of {total} answered")
            sys.stderr.flush()
            self._drawn = True

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
        elif self._drawn:
            sys.stderr.write("\n")


@contextlib.contextmanager
def counter(progress, total: int, initial: int) -> Iterator[Callable | None]:
    """The callback for a study's progress option: None, a callable
    progress(answered, total) as given, or True (a bar, closed at the end)."""
    if progress is True:
        bar = _Count(total, initial)
        try:
            yield bar
        finally:
            bar.close()
    else:
        yield progress


@contextlib.contextmanager
def reporter(progress) -> Iterator[Callable | None]:
    """The callback for a Client's progress option: None, a callable (as
    given), or True (a bar, closed at the end)."""
    if progress is True:
        bar = _Bar()
        try:
            yield bar
        finally:
            bar.close()
    else:
        yield progress
