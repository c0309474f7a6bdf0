"""The ftmd client: one method per endpoint, over HTTP or through the CLI.

A request is the JSON object of the contract (docs/api.md); each method takes
its members as keyword arguments of the same names and sends only those
given, so the service's defaults apply to the rest and any member the
service learns later (pass it as a keyword too) goes through unchanged.
"""
from __future__ import annotations

import gzip
import http.client
import json
import os
import shutil
import subprocess
import urllib.parse
from pathlib import Path
from typing import Any, Iterable, Mapping

try:  # numpy is optional: without it, answers keep plain lists.
    import numpy
except ImportError:  # pragma: no cover - depends on the machine
    numpy = None

ENDPOINTS = ("response", "limit-friction", "design", "inverse-design", "simulate")

# The repository's build/ftmd, used when no binary is named and none is on
# PATH, so that PYTHONPATH=clients/python works from a built checkout.
_REPO_BINARY = Path(__file__).resolve().parents[3] / "build" / "ftmd"


class FtmdError(Exception):
    """A refused request: the RFC 9457 problem the service answered.

    ``type`` is the problem type ("/problems/invalid-field", ...), ``status``
    the HTTP status (the CLI gives the same), ``detail`` the explanation and
    ``field`` the JSON Pointer of the member at fault (None when no single
    member is).  ``problem`` is the whole problem object.  An HTTP answer
    that is not a problem (a proxy's error page, say) is reported with type
    "about:blank", as RFC 9457 prescribes for a bare status.
    """

    def __init__(self, problem: Mapping[str, Any]):
        self.problem = dict(problem)
        self.type = self.problem.get("type", "about:blank")
        self.title = self.problem.get("title", "")
        self.status = self.problem.get("status")
        self.detail = self.problem.get("detail", "")
        self.field = self.problem.get("field")
        where = f" at {self.field}" if self.field else ""
        super().__init__(f"{self.status} {self.type}{where}: {self.detail}")


def _drop_unset(fields: Mapping[str, Any]) -> dict:
    """The request: every keyword given (None means "not given")."""
    return {k: v for k, v in fields.items() if v is not None}


def _encode(value: Any) -> Any:
    """json.dumps' fallback for numpy arrays and scalars given as inputs."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


def _numeric_list(value: list) -> bool:
    return bool(value) and all(
        v is None or (isinstance(v, (int, float)) and not isinstance(v, bool))
        for v in value)


def _to_arrays(value: Any) -> Any:
    """Lists of numbers become float arrays (null, "unbounded" in the
    contract, becomes inf), lists of booleans bool arrays; the rest stays."""
    if isinstance(value, dict):
        return {k: _to_arrays(v) for k, v in value.items()}
    if isinstance(value, list):
        if _numeric_list(value):
            return numpy.array([numpy.inf if v is None else v for v in value],
                               dtype=float)
        if value and all(isinstance(v, bool) for v in value):
            return numpy.array(value, dtype=bool)
        return [_to_arrays(v) for v in value]
    return value


class Client:
    """Talks to an ftmd server at ``url`` (e.g. "http://127.0.0.1:8080"), or,
    when ``url`` is None, runs the local ``ftmd`` program (``binary``, else
    $FTMD, else ``ftmd`` on PATH, else the repository's build/ftmd).

    ``arrays``: "numpy" for numpy arrays in answers, "list" for plain lists;
    the default is numpy when it is importable.  ``timeout`` (s) bounds each
    HTTP exchange or CLI run.  Over HTTP one keep-alive connection is reused;
    a Client is not meant to be shared between threads.
    """

    def __init__(self, url: str | None = None, *, binary: str | None = None,
                 arrays: str | None = None, timeout: float = 300.0):
        if arrays is None:
            arrays = "numpy" if numpy is not None else "list"
        if arrays not in ("numpy", "list"):
            raise ValueError('arrays must be "numpy" or "list"')
        if arrays == "numpy" and numpy is None:
            raise ValueError('arrays="numpy" needs numpy, which is not importable')
        self.arrays = arrays
        self.timeout = timeout
        self.url = url
        self._connection: http.client.HTTPConnection | None = None
        if url is None:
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

    # ----------------------------------------------------------- endpoints
    def response(self, *, system=None, physical=None, omega=None,
                 frequency_hz=None, method=None, **fields) -> dict:
        """Steady amplitudes y1, y2 (and regime, mu_limit, peak ...) at each
        frequency; method "equivalent" (default) or "time-domain"."""
        return self.call("response", _drop_unset(dict(
            system=system, physical=physical, omega=omega,
            frequency_hz=frequency_hz, method=method, **fields)))

    def limit_friction(self, *, system=None, physical=None, omega=None,
                       frequency_hz=None, **fields) -> dict:
        """The limit friction mu_limit(omega) and the resonances."""
        return self.call("limit-friction", _drop_unset(dict(
            system=system, physical=physical, omega=omega,
            frequency_hz=frequency_hz, **fields)))

    def design(self, *, r=None, fe=None, xi1=None, criterion=None, xi2=None,
               physical=None, fe_range=None, force_range=None, **fields) -> dict:
        """The optimum absorber (omega_a, mu, xi2) for a mass ratio r;
        criterion "equal-resonance" (default), "minmax" or "exact-minmax";
        xi2 a number or "optimize"."""
        return self.call("design", _drop_unset(dict(
            r=r, fe=fe, xi1=xi1, criterion=criterion, xi2=xi2,
            physical=physical, fe_range=fe_range, force_range=force_range,
            **fields)))

    def inverse_design(self, *, fe=None, ya=None, xi1=None, criterion=None,
                       xi2=None, physical=None, fe_range=None,
                       force_range=None, **fields) -> dict:
        """The smallest absorber that keeps the primary's amplitude at ya."""
        return self.call("inverse-design", _drop_unset(dict(
            fe=fe, ya=ya, xi1=xi1, criterion=criterion, xi2=xi2,
            physical=physical, fe_range=fe_range, force_range=force_range,
            **fields)))

    def simulate(self, *, system=None, physical=None, omega=None,
                 frequency_hz=None, periods=None, record_periods=None,
                 samples_per_period=None, **fields) -> dict:
        """The exact time-domain motion at one frequency, from rest."""
        return self.call("simulate", _drop_unset(dict(
            system=system, physical=physical, omega=omega,
            frequency_hz=frequency_hz, periods=periods,
            record_periods=record_periods,
            samples_per_period=samples_per_period, **fields)))

    # ------------------------------------------------------------- generic
    def call(self, endpoint: str, request: Mapping[str, Any]) -> dict:
        """Answers one request (a dict) for endpoint; raises FtmdError."""
        answer = json.loads(self.raw(endpoint, request))
        return _to_arrays(answer) if self.arrays == "numpy" else answer

    def raw(self, endpoint: str, request: Mapping[str, Any] | bytes | str) -> bytes:
        """The answer's bytes, exactly as the service wrote them (the same
        from the CLI and the server); raises FtmdError on a problem."""
        if endpoint not in ENDPOINTS:
            raise ValueError(f"unknown endpoint {endpoint!r}; the endpoints are "
                             + ", ".join(ENDPOINTS))
        if isinstance(request, str):
            body = request.encode()
        elif isinstance(request, bytes):
            body = request
        else:
            body = json.dumps(request, default=_encode, allow_nan=False).encode()
        if self.url is None:
            return self._run_cli(endpoint, body)
        return self._post(endpoint, body)

    def csv(self, endpoint: str, request: Mapping[str, Any]) -> str:
        """The answer as CSV text (response, limit-friction, simulate):
        `ftmd ENDPOINT --csv`, or Accept: text/csv over HTTP."""
        if endpoint not in ("response", "limit-friction", "simulate"):
            raise ValueError(f"{endpoint!r} has no CSV form")
        body = json.dumps(request, default=_encode, allow_nan=False).encode()
        if self.url is None:
            return self._run_cli(endpoint, body, ["--csv"]).decode()
        data = self._post(endpoint, body, accept="text/csv")
        return data.decode()

    def batch(self, requests: Iterable[tuple[str, Mapping[str, Any]]]) -> list:
        """Answers many requests at once: one (endpoint, request dict) pair
        each.  Returns, in the same order, each answer (as call() would) or,
        for a refused one, its FtmdError (not raised: the others still
        count).  Without a URL, one `ftmd batch` process on every core;
        with one, POST /batch, or one request after the other on the
        keep-alive connection when the server has no /batch."""
        pairs = list(requests)
        for endpoint, _ in pairs:
            if endpoint not in ENDPOINTS:
                raise ValueError(f"unknown endpoint {endpoint!r}")
        if self.url is None:
            lines = self._run_batch(pairs)
        else:
            lines = self._post_batch(pairs)
        return [self._batch_result(line) for line in lines]

    def close(self) -> None:
        if self._connection is not None:
            self._connection.close()
            self._connection = None

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ----------------------------------------------------------- transports
    def _run_cli(self, endpoint: str, body: bytes, options=()) -> bytes:
        done = subprocess.run([self.binary, endpoint, *options], input=body,
                              capture_output=True, timeout=self.timeout)
        if done.returncode == 0:
            return done.stdout
        if done.returncode == 1:  # refused: the problem is on stdout
            raise FtmdError(json.loads(done.stdout))
        raise RuntimeError(f"{self.binary} {endpoint} exited {done.returncode}: "
                           + done.stderr.decode(errors="replace").strip())

    def _run_batch(self, pairs) -> list:
        done = subprocess.run([self.binary, "batch"], input=_ndjson(pairs),
                              capture_output=True, timeout=self.timeout)
        if done.returncode not in (0, 1):  # 1: some line was refused
            raise RuntimeError(f"{self.binary} batch exited {done.returncode}: "
                               + done.stderr.decode(errors="replace").strip())
        return [json.loads(line) for line in done.stdout.splitlines()]

    def _post_batch(self, pairs) -> list:
        try:
            data = self._post("batch", _ndjson(pairs), "application/x-ndjson")
            return [json.loads(line) for line in data.splitlines()]
        except FtmdError as e:
            if e.status != 404:
                raise
        answers = []  # a server without /batch: one request at a time
        for endpoint, request in pairs:
            try:
                answers.append({"status": 200, "body": json.loads(
                    self.raw(endpoint, request))})
            except FtmdError as e:
                answers.append({"status": e.status, "body": e.problem})
        return answers

    def _batch_result(self, line: Mapping[str, Any]):
        if line["status"] != 200:
            return FtmdError(line["body"])
        return _to_arrays(line["body"]) if self.arrays == "numpy" else line["body"]

    def _connect(self) -> http.client.HTTPConnection:
        if self._connection is None:
            kind = (http.client.HTTPSConnection if self._parts.scheme == "https"
                    else http.client.HTTPConnection)
            self._connection = kind(self._parts.hostname, self._parts.port,
                                    timeout=self.timeout)
        return self._connection

    def _exchange(self, path: str, body: bytes, kind: str,
                  accept: str) -> http.client.HTTPResponse:
        connection = self._connect()
        connection.request("POST", path, body=body, headers={
            "Content-Type": kind,
            "Accept": accept,
            "Accept-Encoding": "gzip"})
        return connection.getresponse()

    def _post(self, endpoint: str, body: bytes,
              kind: str = "application/json", accept: str | None = None) -> bytes:
        path = self._parts.path.rstrip("/") + "/" + endpoint
        accept = accept or kind
        try:
            reply = self._exchange(path, body, kind, accept)
        except (http.client.RemoteDisconnected, ConnectionResetError,
                BrokenPipeError):
            # The server closed an idle keep-alive connection: the request
            # (a pure computation) is safe to send again on a new one.
            self.close()
            reply = self._exchange(path, body, kind, accept)
        data = reply.read()
        if reply.getheader("Content-Encoding", "").lower() == "gzip":
            data = gzip.decompress(data)
        if reply.will_close:
            self.close()
        if reply.status == 200:
            got = reply.getheader("Content-Type", "").split(";")[0].strip()
            if got != accept.split(";")[0].strip():
                # A server that answers another form than asked (one
                # without CSV answers JSON): not what the caller can use.
                raise RuntimeError(f"{self.url} answered {got!r}, not {accept!r}")
            return data
        kind = reply.getheader("Content-Type", "")
        if kind.startswith("application/problem+json"):
            raise FtmdError(json.loads(data))
        raise FtmdError({"type": "about:blank", "title": reply.reason,
                         "status": reply.status,
                         "detail": data.decode(errors="replace")[:500]})


def _ndjson(pairs) -> bytes:
    """The lines of `ftmd batch` and POST /batch."""
    return b"".join(
        json.dumps({"endpoint": e, "request": r}, default=_encode,
                   allow_nan=False).encode() + b"\n"
        for e, r in pairs)
