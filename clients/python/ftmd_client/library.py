"""In-process answers: the api's libftmd-api.so (api/call.h) through ctypes.

The library answers exactly as `ftmd ENDPOINT` prints (the same C path),
so its bytes are the CLI's and the server's.  ctypes releases the GIL while
C computes, so threads answer batch lines in parallel.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import os
from pathlib import Path
from typing import Callable

# The repository's build/libftmd-api.so, used when no library is named, so
# that PYTHONPATH=clients/python works from a built checkout.
_REPO_LIBRARY = Path(__file__).resolve().parents[3] / "build" / "libftmd-api.so"

# ftmd_progress_fn: int (*)(void *user, double fraction, double best_peak).
_PROGRESS = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_double,
                             ctypes.c_double)


def find(path: str | os.PathLike | None = None) -> str | None:
    """path, else $FTMD_LIBRARY, else the repository's build, else the
    system's libftmd-api.so; None when there is none."""
    if path:
        return str(path)
    if os.environ.get("FTMD_LIBRARY"):
        return os.environ["FTMD_LIBRARY"]
    if _REPO_LIBRARY.is_file():
        return str(_REPO_LIBRARY)
    return ctypes.util.find_library("ftmd-api")


class Library:
    """libftmd-api.so loaded from path (a shared object's file)."""

    def __init__(self, path: str):
        self.path = path
        lib = ctypes.CDLL(path)
        lib.fapi_call.restype = ctypes.c_void_p
        lib.fapi_call.argtypes = [
            ctypes.c_char_p, ctypes.c_char_p, ctypes.c_size_t, ctypes.c_int,
            ctypes.c_uint, _PROGRESS, ctypes.c_void_p,
            ctypes.POINTER(ctypes.c_int), ctypes.POINTER(ctypes.c_size_t)]
        lib.fapi_call_free.restype = None
        lib.fapi_call_free.argtypes = [ctypes.c_void_p]
        self._lib = lib

    def call(self, endpoint: str, body: bytes, *, csv: bool = False,
             threads: int = 0,
             progress: Callable[[float, float | None], object] | None = None
             ) -> tuple[int, bytes | None]:
        """(status, answer bytes) of body for endpoint ("batch": one batch
        line and its answer line); threads 0 means every core.  progress is
        called with (fraction, best peak or None); a true return stops the
        computation (its answer is then 503 cancelled), and an exception it
        raises stops it too and is raised here.  The bytes are None when the
        library ran out of memory (status 503)."""
        raised: list[BaseException] = []

        def report(_user, fraction, best_peak):
            try:
                return 1 if progress(fraction, None if best_peak != best_peak
                                     else best_peak) else 0
            except BaseException as e:  # noqa: BLE001 - raised after the call
                raised.append(e)
                return 1

        callback = _PROGRESS(report) if progress else _PROGRESS()
        status, length = ctypes.c_int(), ctypes.c_size_t()
        answer = self._lib.fapi_call(endpoint.encode(), body, len(body), int(csv),
                                     threads, callback, None, ctypes.byref(status),
                                     ctypes.byref(length))
        try:
            data = ctypes.string_at(answer, length.value) if answer else None
        finally:
            self._lib.fapi_call_free(answer)
        if raised:
            raise raised[0]
        return status.value, data
