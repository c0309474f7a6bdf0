"""The ftmd client: one method per endpoint, over HTTP or through the CLI.

A request is the JSON object of the contract (docs/api.md); each method takes
its members as keyword arguments of the same names and sends only those
given, so the service's defaults apply to the rest and any member the
service learns later (pass it as a keyword too) goes through unchanged.
"""
from __future__ import annotations

import concurrent.futures
import gzip
import http.client
import itertools
import json
import os
import shutil
import subprocess
import threading
import time
import urllib.parse
from pathlib import Path
from typing import Any, Iterable, Iterator, Mapping

from . import progress as _progress, results
from .library import Library, find as find_library
from .results import numpy

ENDPOINTS = ("response", "limit-friction", "design", "inverse-design", "simulate",
             "robustness")

# The HTTP server's limits (docs/api.md "Limits"): a body, and the lines of
# one POST /batch.  Batches are cut to stay under both.
HTTP_MAX_BODY = 1 << 20
BATCH_MAX_LINES = 10000

# The repository's build/ftmd, used when no binary is named and none is on
# PATH, so that PYTHONPATH=clients/python works from a built checkout.
_REPO_BINARY = Path(__file__).resolve().parents[3] / "build" / "ftmd"

# The waits between retries go through this name, so that a test can see
# them without waiting.
_sleep = time.sleep


class FtmdError(Exception):
    """Every failure of a request: the RFC 9457 problem the service
    answered, or one standing for a failed transport.

    ``type`` is the problem type ("/problems/invalid-field", ...), ``status``
    the HTTP status (the CLI gives the same), ``detail`` the explanation and
    ``field`` the JSON Pointer of the member at fault (None when no single
    member is).  ``problem`` is the whole problem object.  An HTTP answer
    that is not a problem (a proxy's error page, say) is reported with type
    "about:blank", as RFC 9457 prescribes for a bare status; a request that
    got no answer at all (connection refused or lost, the CLI failing or
    timed out) has type "about:blank", status None and the cause, if any,
    as ``__cause__``.  ``retry_after`` is the seconds a 503 asked to wait
    (its Retry-After header), else None.  ``retryable``: sending the request
    (a pure computation) again may succeed, the server being busy or
    draining (503) or the connection having failed; never for a 4xx.
    """

    def __init__(self, problem: Mapping[str, Any], retry_after: float | None = None):
        self.problem = dict(problem)
        self.type = self.problem.get("type", "about:blank")
        self.title = self.problem.get("title", "")
        self.status = self.problem.get("status")
        self.detail = self.problem.get("detail", "")
        self.field = self.problem.get("field")
        self.retry_after = retry_after
        self.retryable = self.status == 503
        where = f" at {self.field}" if self.field else ""
        super().__init__(f"{self.status} {self.type}{where}: {self.detail}")

    def __reduce__(self):
        # Rebuilt from the problem, not the message, so that it crosses a
        # process boundary (a Dask worker's error) as itself.
        return self.__class__, (self.problem, self.retry_after), self.__dict__


def _failure(detail: str, connection: bool = False) -> FtmdError:
    """No answer: the transport failed (raise it from the cause); over a
    connection, worth another try."""
    e = FtmdError({"type": "about:blank", "title": "No answer",
                   "status": None, "detail": detail})
    e.retryable = connection
    return e


def _too_large(length: int, limit: int) -> dict:
    """The problem the server answers for a body over its limit, made here
    rather than sending a body the server would cut off."""
    return {"type": "/problems/body-too-large", "title": "Body too large",
            "status": 413,
            "detail": f"{length} bytes; the server takes at most {limit}"}


def _retry_after(value: str | None) -> float | None:
    """Retry-After in seconds (its HTTP-date form is not used by ftmd)."""
    try:
        return max(0.0, float(value)) if value is not None else None
    except ValueError:
        return None


def wait_before(e: FtmdError | None, tries: int, backoff: float) -> float:
    """Before the try after tries failed ones: the server's Retry-After
    when it gave one, else an exponential backoff."""
    if e is not None and e.retry_after is not None:
        return e.retry_after
    return backoff * 2 ** tries


def _drop_unset(fields: Mapping[str, Any]) -> dict:
    """The request: every keyword given (None means "not given")."""
    return {k: v for k, v in fields.items() if v is not None}


def _encode(value: Any) -> Any:
    """json.dumps' fallback for numpy arrays and scalars given as inputs."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


class Endpoints:
    """One method per endpoint, each sending only the members given, through
    self.typed (a Client's answers; an AsyncClient's coroutines)."""

    def response(self, *, system=None, physical=None, omega=None,
                 frequency_hz=None, method=None, load=None,
                 **fields) -> results.Response:
        """Steady amplitudes y1, y2 (and regime, mu_limit, peak ...) at each
        frequency; method "equivalent" (default) or "time-domain"; load a
        dict such as {"kind": "base", "acceleration": a}."""
        return self.typed("response", _drop_unset(dict(
            system=system, physical=physical, omega=omega,
            frequency_hz=frequency_hz, method=method, load=load, **fields)))

    def limit_friction(self, *, system=None, physical=None, omega=None,
                       frequency_hz=None, load=None,
                       **fields) -> results.LimitFriction:
        """The limit friction mu_limit(omega) and the resonances."""
        return self.typed("limit-friction", _drop_unset(dict(
            system=system, physical=physical, omega=omega,
            frequency_hz=frequency_hz, load=load, **fields)))

    def design(self, *, r=None, fe=None, xi1=None, criterion=None, xi2=None,
               physical=None, fe_range=None, force_range=None, load=None,
               omega_band=None, frequency_band=None, quantity=None,
               max_stroke=None, **fields) -> results.Design:
        """The optimum absorber (omega_a, mu, xi2) for a mass ratio r;
        criterion "equal-resonance" (default), "minmax" or "exact-minmax";
        xi2 a number or "optimize"; a load, an operating band, the quantity
        minimised ("displacement", "velocity", "acceleration") and a stroke
        limit as in docs/api.md."""
        return self.typed("design", _drop_unset(dict(
            r=r, fe=fe, xi1=xi1, criterion=criterion, xi2=xi2,
            physical=physical, fe_range=fe_range, force_range=force_range,
            load=load, omega_band=omega_band, frequency_band=frequency_band,
            quantity=quantity, max_stroke=max_stroke, **fields)))

    def inverse_design(self, *, fe=None, ya=None, xi1=None, criterion=None,
                       xi2=None, physical=None, fe_range=None,
                       force_range=None, margin=None, load=None,
                       omega_band=None, frequency_band=None, quantity=None,
                       max_stroke=None, **fields) -> results.InverseDesign:
        """The smallest absorber that keeps the primary's amplitude at ya
        (below (1 - margin) ya, with a margin); load, band, quantity and
        stroke limit as in design."""
        return self.typed("inverse-design", _drop_unset(dict(
            fe=fe, ya=ya, xi1=xi1, criterion=criterion, xi2=xi2,
            physical=physical, fe_range=fe_range, force_range=force_range,
            margin=margin, load=load, omega_band=omega_band,
            frequency_band=frequency_band, quantity=quantity,
            max_stroke=max_stroke, **fields)))

    def simulate(self, *, system=None, physical=None, omega=None,
                 frequency_hz=None, periods=None, record_periods=None,
                 samples_per_period=None, load=None,
                 **fields) -> results.Simulation:
        """The exact time-domain motion at one frequency, from rest."""
        return self.typed("simulate", _drop_unset(dict(
            system=system, physical=physical, omega=omega,
            frequency_hz=frequency_hz, periods=periods,
            record_periods=record_periods,
            samples_per_period=samples_per_period, load=load, **fields)))

    def robustness(self, *, system=None, physical=None, method=None,
                   force_spread=None, detuning=None, levels=None, load=None,
                   **fields) -> results.Robustness:
        """The amplification peak/fe of an absorber at force levels
        fe/force_spread .. fe*force_spread and tunings omega_a (1 +- detuning);
        method "equivalent" (default) or "time-domain" (exact)."""
        return self.typed("robustness", _drop_unset(dict(
            system=system, physical=physical, method=method,
            force_spread=force_spread, detuning=detuning, levels=levels,
            load=load, **fields)))


class Client(Endpoints):
    """Talks to an ftmd server at ``url`` (e.g. "http://127.0.0.1:8080");
    or, with ``library``, computes in this process through libftmd-api.so
    (a path, or True for $FTMD_LIBRARY, else the repository's
    build/libftmd-api.so, else the system's); or, when neither is given,
    runs the local ``ftmd`` program (``binary``, else $FTMD, else ``ftmd``
    on PATH, else the repository's build/ftmd).  The three answer one
    request with the same bytes.

    The endpoint methods return typed results (ftmd_client.results, where
    the handling of null is stated); call() the converted dict, raw() the
    bytes.  ``progress``: told how far each long computation is (exact and
    robust designs, time-domain responses), as progress(fraction,
    best_peak) with best_peak None until there is one; a true return stops
    the computation (FtmdError 503 cancelled).  True draws a tqdm bar
    when tqdm is installed, else a line on stderr.  Over HTTP it comes from
    the server's event stream (docs/api.md "Progress and cancellation"),
    in process from the library; the CLI reports none.

    ``arrays``: "numpy" for numpy arrays in answers, "list" for plain lists;
    the default is numpy when it is importable.  ``timeout`` (s) bounds each
    HTTP exchange or CLI run (in a batch, the wait for each answer line).
    A 503 (the server busy or draining) or a failed connection is sent again
    up to ``retries`` times, after the Retry-After the server gave, else
    ``backoff`` seconds doubled at each try; a 4xx never is.  Batches over
    HTTP are cut under ``max_body`` bytes and ``max_lines`` lines, the
    server's limits.  Over HTTP one keep-alive connection is reused; a
    Client is not meant to be shared between threads.  ``threads``: the
    worker threads of each `ftmd batch`, or in process those of one
    request and those answering batch lines (default: every core), e.g. 1
    for one Dask worker a core.
    """

    def __init__(self, url: str | None = None, *, binary: str | None = None,
                 arrays: str | None = None, timeout: float = 300.0,
                 retries: int = 5, backoff: float = 0.5,
                 max_body: int = HTTP_MAX_BODY, max_lines: int = BATCH_MAX_LINES,
                 threads: int | None = None, library: str | bool | None = None,
                 progress: Any = None):
        if arrays is None:
            arrays = "numpy" if numpy is not None else "list"
        if arrays not in ("numpy", "list"):
            raise ValueError('arrays must be "numpy" or "list"')
        if arrays == "numpy" and numpy is None:
            raise ValueError('arrays="numpy" needs numpy, which is not importable')
        self.arrays = arrays
        self.timeout = timeout
        self.retries = retries
        self.backoff = backoff
        self.max_body = max_body
        self.max_lines = max_lines
        self.threads = threads
        self.url = url
        self.progress = progress
        self.library = None
        self._connection: http.client.HTTPConnection | None = None
        if library and url is None:
            path = find_library(None if library is True else library)
            if not path:
                raise FileNotFoundError(
                    "no libftmd-api.so: give library=PATH or set $FTMD_LIBRARY")
            self.library = Library(path)
            self.binary = None
        elif url is None:
            self.binary = binary or os.environ.get("FTMD") or shutil.which("ftmd")
            if not self.binary and _REPO_BINARY.is_file():
                self.binary = str(_REPO_BINARY)
            if not self.binary:
                raise FileNotFoundError(
                    "no ftmd program: give url= or binary=, set $FTMD, or put ftmd on PATH")
        else:
            parts = urllib.parse.urlsplit(url)
            if parts.scheme not in ("http", "https") or not parts.hostname:
                raise ValueError(f"not an http(s) URL: {url!r}")
            self._parts = parts
            self.binary = None

    # ------------------------------------------------------------- generic
    def call(self, endpoint: str, request: Mapping[str, Any]) -> dict:
        """Answers one request (a dict) for endpoint: the answer's members,
        lists as arrays and nulls as results.convert says (the rule of the
        typed results, ftmd_client.results); raises FtmdError."""
        return results.convert(json.loads(self.raw(endpoint, request)), self.arrays)

    def typed(self, endpoint: str, request: Mapping[str, Any]) -> results.Result:
        """The typed result (ftmd_client.results) of one request."""
        return results.typed(endpoint, json.loads(self.raw(endpoint, request)),
                             self.arrays)

    def raw(self, endpoint: str, request: Mapping[str, Any] | bytes | str) -> bytes:
        """The answer's bytes, exactly as the service wrote them (the same
        from the CLI and the server); raises FtmdError on a problem."""
        check_endpoint(endpoint)
        body = request_body(request)
        with _progress.reporter(self.progress) as progress:
            if self.library is not None:
                return self._run_library(endpoint, body, progress=progress)
            if self.url is None:
                return self._retrying(lambda: self._run_cli(endpoint, body))
            return self._post(endpoint, body, progress=progress)

    def csv(self, endpoint: str, request: Mapping[str, Any]) -> str:
        """The answer as CSV text (response, limit-friction, simulate):
        `ftmd ENDPOINT --csv`, or Accept: text/csv over HTTP."""
        if endpoint not in ("response", "limit-friction", "simulate"):
            raise ValueError(f"{endpoint!r} has no CSV form")
        body = json.dumps(request, default=_encode, allow_nan=False).encode()
        if self.library is not None:
            return self._run_library(endpoint, body, csv=True).decode()
        if self.url is None:
            return self._retrying(
                lambda: self._run_cli(endpoint, body, ["--csv"])).decode()
        return self._post(endpoint, body, accept="text/csv").decode()

    def batch(self, requests: Iterable[tuple[str, Mapping[str, Any]]]) -> list:
        """Answers many requests at once: one (endpoint, request dict) pair
        each.  Returns, in the same order, each answer (as call() would) or,
        for a refused one, its FtmdError (not raised: the others still
        count).  Through stream(): cut under the server's limits, busy
        lines sent again."""
        lines = [{"endpoint": e, "request": r} for e, r in requests]
        results: list = [None] * len(lines)
        for position, answer in self.stream(lines):
            results[position] = self._batch_result(answer)
        return results

    def stream(self, lines: Iterable[Mapping[str, Any]]) -> Iterator[tuple[int, dict]]:
        """Answers batch lines (dicts {"endpoint", "request"}, each with an
        optional "id": docs/api.md "Batches"), yielding (position, answer
        line) as each answer comes, the answer line the parsed {"status",
        "body"} object of the contract.  Without a URL, `ftmd batch`
        processes on every core; with one, POST /batch, in batches under the
        server's limits (``max_body`` bytes, ``max_lines`` lines: a line over
        ``max_body`` alone is answered 413 here, unsent), or one request
        after the other on the keep-alive connection when the server has no
        /batch.  A line answered 503 (the server busy), and the lines of an
        exchange that failed, are sent again up to ``retries`` times, so
        their answers come later than their position; after that a 503 line
        is yielded as it is and a failed exchange raises FtmdError."""
        lines = list(lines)
        for line in lines:
            check_endpoint(line.get("endpoint"))
        encoded = [json.dumps(line, default=_encode, allow_nan=False).encode() + b"\n"
                   for line in lines]
        pending = []
        for position, line in enumerate(encoded):
            if self.url is not None and len(line) > self.max_body:
                yield position, {"status": 413,
                                 "body": _too_large(len(line), self.max_body)}
            else:
                pending.append(position)
        for tries in itertools.count():
            busy, failure = {}, None
            for chunk in self._chunks(pending, encoded):
                done = 0
                try:
                    for answer in self._send_lines([encoded[p] for p in chunk]):
                        position = chunk[done]
                        done += 1
                        if answer.get("status") == 503:
                            busy[position] = answer
                        else:
                            yield position, answer
                except FtmdError as e:
                    if not e.retryable or tries == self.retries:
                        raise
                    failure = e
                    busy.update((p, None) for p in chunk[done:])
            if not busy:
                return
            if tries == self.retries:
                yield from sorted(busy.items())
                return
            _sleep(self._wait(failure, tries))
            pending = sorted(busy)

    def close(self) -> None:
        if self._connection is not None:
            self._connection.close()
            self._connection = None

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -------------------------------------------------------------- retries
    def _wait(self, e: FtmdError | None, tries: int) -> float:
        return wait_before(e, tries, self.backoff)

    def _retrying(self, attempt):
        """attempt(), sent again after a wait while it fails retryably."""
        for tries in itertools.count():
            try:
                return attempt()
            except FtmdError as e:
                if not e.retryable or tries == self.retries:
                    raise
                _sleep(self._wait(e, tries))

    def _chunks(self, positions: list, encoded: list) -> Iterator[list]:
        """Runs of positions whose lines fit in one batch."""
        chunk, size = [], 0
        for p in positions:
            if chunk and (len(chunk) == self.max_lines
                          or (self.url is not None
                              and size + len(encoded[p]) > self.max_body)):
                yield chunk
                chunk, size = [], 0
            chunk.append(p)
            size += len(encoded[p])
        if chunk:
            yield chunk

    # ----------------------------------------------------------- transports
    def _send_lines(self, lines: list) -> Iterator[dict]:
        """The answer lines of one batch's lines, in order, as they come."""
        if self.library is not None:
            yield from self._library_lines(lines)
            return
        if self.url is None:
            yield from self._run_batch(lines)
            return
        try:
            yield from self._post_batch(lines)
        except FtmdError as e:
            if e.status != 404:
                raise
            # A server without /batch: one request at a time.
            for line in lines:
                item = json.loads(line)
                try:
                    body = json.loads(self.raw(item["endpoint"], item["request"]))
                    answer = {"status": 200, "body": body}
                except FtmdError as refusal:
                    answer = {"status": refusal.status, "body": refusal.problem}
                yield ({"id": item["id"], **answer} if "id" in item else answer)

    def _run_library(self, endpoint: str, body: bytes, csv: bool = False,
                     progress=None) -> bytes:
        status, data = self.library.call(endpoint, body, csv=csv,
                                         threads=self.threads or 0, progress=progress)
        if data is None:
            raise _failure(f"{self.library.path}: out of memory")
        if status != 200:
            raise FtmdError(json.loads(data))
        return data

    def _library_lines(self, lines: list) -> Iterator[dict]:
        """Batch lines answered in process, on ``threads`` threads (default:
        every core) of one line each, as `ftmd batch` does; in order."""
        def answer(line: bytes) -> dict:
            _, data = self.library.call("batch", line.rstrip(b"\n"), threads=1)
            if data is None:
                raise _failure(f"{self.library.path}: out of memory")
            return json.loads(data)

        workers = self.threads or os.cpu_count() or 1
        with concurrent.futures.ThreadPoolExecutor(workers) as pool:
            yield from pool.map(answer, lines)

    def _run_cli(self, endpoint: str, body: bytes, options=()) -> bytes:
        try:
            done = subprocess.run([self.binary, endpoint, *options], input=body,
                                  capture_output=True, timeout=self.timeout)
        except (OSError, subprocess.TimeoutExpired) as e:
            raise _failure(f"{self.binary} {endpoint}: {e}") from e
        if done.returncode == 0:
            return done.stdout
        if done.returncode == 1:  # refused: the problem is on stdout
            raise FtmdError(json.loads(done.stdout))
        raise _failure(f"{self.binary} {endpoint} exited {done.returncode}: "
                       + done.stderr.decode(errors="replace").strip())

    def _run_batch(self, lines: list) -> Iterator[dict]:
        """`ftmd batch` over lines, its answers read as they are written;
        ``timeout`` bounds the wait for each."""
        try:
            threads = [] if self.threads is None else ["--threads", str(self.threads)]
            process = subprocess.Popen([self.binary, "batch", *threads], stdin=subprocess.PIPE,
                                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        except OSError as e:
            raise _failure(f"{self.binary} batch: {e}") from e
        feeder = threading.Thread(target=_feed, args=(process.stdin, lines), daemon=True)
        feeder.start()
        answered = 0
        try:
            while answered < len(lines):
                watchdog = threading.Timer(self.timeout, process.kill)
                watchdog.start()
                try:
                    line = process.stdout.readline()
                finally:
                    watchdog.cancel()
                if not line:
                    break
                answered += 1
                yield json.loads(line)
        finally:
            if answered < len(lines):
                process.kill()
            feeder.join()
            stderr = process.stderr.read().decode(errors="replace").strip()
            process.wait()
            process.stdout.close()
            process.stderr.close()
        if process.returncode not in (0, 1):  # 1: some line was refused
            raise _failure(f"{self.binary} batch exited {process.returncode} after "
                           f"{answered} of {len(lines)} lines: {stderr}")

    def _post_batch(self, lines: list) -> Iterator[dict]:
        """POST /batch, its answer lines read as the server streams them
        (uncompressed, so that each comes as soon as it is written)."""
        reply = self._request("batch", b"".join(lines), {
            "Content-Type": "application/x-ndjson",
            "Accept": "application/x-ndjson", "Accept-Encoding": "identity"})
        if reply.status != 200:
            raise self._refusal(reply, reply.read())
        answered = 0
        try:
            for line in reply:
                answered += 1
                yield json.loads(line)
        except (OSError, http.client.HTTPException) as e:
            self.close()
            raise _failure(f"{self.url}/batch: {e}", connection=True) from e
        finally:
            if reply.will_close or answered < len(lines):
                self.close()
        if answered < len(lines):
            raise _failure(f"{self.url}/batch answered {answered} of {len(lines)} lines",
                           connection=True)

    def _batch_result(self, line: Mapping[str, Any]):
        if line["status"] != 200:
            return FtmdError(line["body"])
        return results.convert(line["body"], self.arrays)

    def _connect(self) -> http.client.HTTPConnection:
        if self._connection is None:
            kind = (http.client.HTTPSConnection if self._parts.scheme == "https"
                    else http.client.HTTPConnection)
            self._connection = kind(self._parts.hostname, self._parts.port,
                                    timeout=self.timeout)
        return self._connection

    def _request(self, endpoint: str, body: bytes,
                 headers: Mapping[str, str]) -> http.client.HTTPResponse:
        """One POST and its reply's head; a failed transport is FtmdError
        (from the OSError)."""
        path = self._parts.path.rstrip("/") + "/" + endpoint
        reused = self._connection is not None
        try:
            try:
                return self._exchange(path, body, headers)
            except (http.client.RemoteDisconnected, ConnectionResetError,
                    BrokenPipeError):
                if not reused:
                    raise
                # The server closed an idle keep-alive connection: the
                # request (a pure computation) is safe to send again.
                self.close()
                return self._exchange(path, body, headers)
        except (OSError, http.client.HTTPException) as e:
            self.close()
            raise _failure(f"POST {self.url}/{endpoint}: {e}", connection=True) from e

    def _exchange(self, path: str, body: bytes,
                  headers: Mapping[str, str]) -> http.client.HTTPResponse:
        connection = self._connect()
        try:
            connection.request("POST", path, body=body, headers=dict(headers))
        except (BrokenPipeError, ConnectionResetError):
            # The server stopped reading; it may have said why (a 413)
            # before closing.
            return connection.getresponse()
        return connection.getresponse()

    def _post(self, endpoint: str, body: bytes,
              kind: str = "application/json", accept: str | None = None,
              progress=None) -> bytes:
        if len(body) > self.max_body:
            raise FtmdError(_too_large(len(body), self.max_body))
        accept = accept or kind
        if progress is not None:
            headers = {"Content-Type": kind, "Accept": _progress.ACCEPT,
                       "Accept-Encoding": "identity"}
            return self._retrying(
                lambda: self._post_events(endpoint, body, headers, progress))
        headers = {"Content-Type": kind, "Accept": accept, "Accept-Encoding": "gzip"}
        return self._retrying(lambda: self._post_once(endpoint, body, headers))

    def _post_once(self, endpoint: str, body: bytes, headers: Mapping[str, str]) -> bytes:
        return self._plain(endpoint, self._request(endpoint, body, headers),
                           headers["Accept"])

    def _post_events(self, endpoint: str, body: bytes, headers: Mapping[str, str],
                     progress) -> bytes:
        """POST asking for the event stream: progress told of each progress
        event, the result event's data the answer (its newline put back).
        A true return from progress closes the connection, which stops the
        computation on the server, and raises the cancelled problem."""
        reply = self._request(endpoint, body, headers)
        if reply.getheader("Content-Type", "").split(";")[0].strip() != "text/event-stream":
            return self._plain(endpoint, reply, "application/json")
        try:
            for event, data in _progress.events(reply):
                if event == "progress":
                    report = json.loads(data)
                    if progress(report["fraction"], report.get("best_peak")):
                        self.close()
                        stop = FtmdError(_progress.CANCELLED)
                        stop.retryable = False  # the caller's own stop
                        raise stop
                elif event in ("result", "problem"):
                    reply.read()  # the stream's end: the connection serves again
                    if reply.will_close:
                        self.close()
                    if event == "problem":
                        raise FtmdError(json.loads(data))
                    return data.encode() + b"\n"
        except (OSError, http.client.HTTPException) as e:
            self.close()
            raise _failure(f"POST {self.url}/{endpoint}: {e}", connection=True) from e
        self.close()
        raise _failure(f"POST {self.url}/{endpoint}: the event stream ended without "
                       "a result", connection=True)

    def _plain(self, endpoint: str, reply: http.client.HTTPResponse, accept: str) -> bytes:
        """The body of a plain (not streamed) reply, in the form accept
        names; a refusal raised."""
        try:
            data = reply.read()
        except (OSError, http.client.HTTPException) as e:
            self.close()
            raise _failure(f"POST {self.url}/{endpoint}: {e}", connection=True) from e
        if reply.getheader("Content-Encoding", "").lower() == "gzip":
            data = gzip.decompress(data)
        if reply.will_close:
            self.close()
        if reply.status != 200:
            raise self._refusal(reply, data)
        got = reply.getheader("Content-Type", "").split(";")[0].strip()
        want = accept.split(";")[0].strip()
        if got != want:
            # A server that answers another form than asked (one without
            # CSV answers JSON): not what the caller can use.
            raise _failure(f"{self.url} answered {got!r}, not {want!r}")
        return data

    def _refusal(self, reply: http.client.HTTPResponse, data: bytes) -> FtmdError:
        return refusal(reply.status, reply.reason, reply.getheader("Content-Type", ""),
                       reply.getheader("Retry-After"), data)


def refusal(status: int, reason: str, kind: str, retry_after: str | None,
            data: bytes) -> FtmdError:
    """The FtmdError of an HTTP answer that is not a 200: its problem, or
    for a body that is none (a proxy's page) one of type about:blank."""
    wait = _retry_after(retry_after)
    if kind.startswith("application/problem+json"):
        return FtmdError(json.loads(data), wait)
    return FtmdError({"type": "about:blank", "title": reason, "status": status,
                      "detail": data.decode(errors="replace")[:500]}, wait)


def request_body(request: Mapping[str, Any] | bytes | str) -> bytes:
    """A request's JSON text: a dict encoded (numpy inputs as lists), text
    and bytes as they are."""
    if isinstance(request, str):
        return request.encode()
    if isinstance(request, bytes):
        return request
    return json.dumps(request, default=_encode, allow_nan=False).encode()


def check_endpoint(endpoint: Any) -> None:
    if endpoint not in ENDPOINTS:
        raise ValueError(f"unknown endpoint {endpoint!r}; the endpoints are "
                         + ", ".join(ENDPOINTS))


def _feed(pipe, lines: list) -> None:
    """Writes lines to a child's stdin and closes it; a child that died
    first leaves the rest unwritten (its exit status tells)."""
    try:
        for line in lines:
            pipe.write(line)
        pipe.close()
    except BrokenPipeError:
        pass
