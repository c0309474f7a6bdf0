"""The asyncio client: Client's methods, awaited.  Standard library only.

    async with AsyncClient("http://127.0.0.1:8080") as ftmd:
        designs = await asyncio.gather(*(ftmd.design(r=r, fe=1) for r in ratios))

Over HTTP it speaks HTTP/1.1 on asyncio streams itself, a keep-alive
connection per request in flight (at most ``connections`` kept idle), with
Client's retries (503 after its Retry-After, never a 4xx), limits and event
stream (``progress``).  Cancelling a task closes its connection, which
stops the computation on the server (docs/api.md "Leaving cancels").  In
process (``library``) each request runs on a thread, the GIL released while
C computes; a cancelled task stops its computation at its next progress
report.  Through the CLI each request runs on a thread too, and a cancelled
task's program runs to its end.  batch() runs Client.batch on a thread.
"""
from __future__ import annotations

import asyncio
import json
import ssl
import threading
import urllib.parse
from typing import Any, Iterable, Mapping

from . import progress as _progress, results
from .client import (Client, Endpoints, FtmdError, _failure,
                     _too_large, check_endpoint, refusal, request_body,
                     wait_before)

# The waits between retries go through this name, so that a test can see
# them without waiting.
_sleep = asyncio.sleep


class AsyncClient(Endpoints):
    """As Client (same arguments, the same transports and answers), each
    method a coroutine."""

    def __init__(self, url: str | None = None, *, connections: int = 4, **options):
        # The sync client checks the options and serves the thread-run
        # transports (the library, the CLI, batches).
        self._options = dict(options, url=url)
        self._sync = Client(url, **options)
        self.url, self.arrays = url, self._sync.arrays
        self._idle: list[tuple[asyncio.StreamReader, asyncio.StreamWriter]] = []
        self._connections = connections
        if url is not None:
            self._parts = urllib.parse.urlsplit(url)

    # ------------------------------------------------------------- generic
    async def typed(self, endpoint: str, request: Mapping[str, Any]) -> results.Result:
        """The typed result (ftmd_client.results) of one request."""
        return results.typed(endpoint, json.loads(await self.raw(endpoint, request)),
                             self.arrays)

    async def call(self, endpoint: str, request: Mapping[str, Any]) -> dict:
        """As Client.call."""
        return results.convert(json.loads(await self.raw(endpoint, request)), self.arrays)

    async def raw(self, endpoint: str, request: Mapping[str, Any] | bytes | str) -> bytes:
        """The answer's bytes, as Client.raw."""
        check_endpoint(endpoint)
        body = request_body(request)
        if self.url is None:
            return await self._in_thread(endpoint, body)
        if len(body) > self._sync.max_body:
            raise FtmdError(_too_large(len(body), self._sync.max_body))
        with _progress.reporter(self._sync.progress) as report:
            for tries in range(self._sync.retries + 1):
                try:
                    return await self._post(endpoint, body, report)
                except FtmdError as e:
                    if not e.retryable or tries == self._sync.retries:
                        raise
                    await _sleep(wait_before(e, tries, self._sync.backoff))

    async def batch(self, requests: Iterable[tuple[str, Mapping[str, Any]]]) -> list:
        """As Client.batch, run on a thread by a Client of its own."""
        requests = list(requests)
        return await asyncio.to_thread(lambda: Client(**self._options).batch(requests))

    async def close(self) -> None:
        while self._idle:
            _, writer = self._idle.pop()
            writer.close()

    async def __aenter__(self) -> "AsyncClient":
        return self

    async def __aexit__(self, *exc) -> None:
        await self.close()

    # --------------------------------------------------------- on a thread
    async def _in_thread(self, endpoint: str, body: bytes) -> bytes:
        """The library or the CLI on a thread; a cancelled task stops a
        library computation through its progress report."""
        stop = threading.Event()
        with _progress.reporter(self._sync.progress) as user:
            def report(fraction, best_peak):
                return stop.is_set() or bool(user and user(fraction, best_peak))

            client = self._sync
            if client.library is not None:
                client = Client(**dict(self._options, progress=report))
            try:
                return await asyncio.to_thread(client.raw, endpoint, body)
            except asyncio.CancelledError:
                stop.set()
                raise

    # ---------------------------------------------------------------- HTTP
    async def _open(self):
        https = self._parts.scheme == "https"
        port = self._parts.port or (443 if https else 80)
        return await asyncio.open_connection(
            self._parts.hostname, port, ssl=ssl.create_default_context() if https else None)

    async def _post(self, endpoint: str, body: bytes, report) -> bytes:
        """One POST on an idle connection (a fresh one when the server had
        closed it) or a new one; the answer's bytes."""
        reused = bool(self._idle)
        try:
            try:
                return await self._exchange(endpoint, body, report)
            except (ConnectionResetError, BrokenPipeError, asyncio.IncompleteReadError):
                if not reused:
                    raise
                return await self._exchange(endpoint, body, report)
        except (OSError, asyncio.IncompleteReadError, ValueError, TimeoutError) as e:
            raise _failure(f"POST {self.url}/{endpoint}: {e!r}", connection=True) from e

    async def _exchange(self, endpoint: str, body: bytes, report) -> bytes:
        reader, writer = self._idle.pop() if self._idle else await self._open()
        keep = False
        try:
            async with asyncio.timeout(self._sync.timeout):
                accept = _progress.ACCEPT if report else "application/json"
                path = self._parts.path.rstrip("/") + "/" + endpoint
                writer.write((f"POST {path} HTTP/1.1\r\nHost: {self._parts.netloc}\r\n"
                              f"Content-Type: application/json\r\nAccept: {accept}\r\n"
                              f"Accept-Encoding: identity\r\n"
                              f"Content-Length: {len(body)}\r\n\r\n").encode() + body)
                await writer.drain()
                status, reason, headers = await _head(reader)
                kind = headers.get("content-type", "")
                stream = _body_lines(reader, headers)
                if status == 200 and kind.startswith("text/event-stream"):
                    data = await _result(stream, report)
                else:
                    data = b"".join([line async for line in stream])
                keep = headers.get("connection", "").lower() != "close"
                if status != 200:
                    raise refusal(status, reason, kind, headers.get("retry-after"), data)
                return data
        finally:
            if keep and len(self._idle) < self._connections:
                self._idle.append((reader, writer))
            else:
                writer.close()


async def _head(reader: asyncio.StreamReader) -> tuple[int, str, dict]:
    """The status line and the headers (names lowercased)."""
    line = (await reader.readuntil(b"\r\n")).decode("latin-1")
    _, status, reason = (line.rstrip("\r\n").split(" ", 2) + [""])[:3]
    headers = {}
    while (line := (await reader.readuntil(b"\r\n")).decode("latin-1")) != "\r\n":
        name, _, value = line.partition(":")
        headers[name.strip().lower()] = value.strip()
    return int(status), reason, headers


async def _body_lines(reader: asyncio.StreamReader, headers: dict):
    """The body's bytes in lines (each with its "\\n"; the last maybe
    without), read as they come: chunked or of a Content-Length."""
    pending = b""
    async for piece in _body_pieces(reader, headers):
        pending += piece
        *lines, pending = pending.split(b"\n")
        for line in lines:
            yield line + b"\n"
    if pending:
        yield pending


async def _body_pieces(reader: asyncio.StreamReader, headers: dict):
    if headers.get("transfer-encoding", "").lower() == "chunked":
        while size := int((await reader.readuntil(b"\r\n")).split(b";")[0], 16):
            yield await reader.readexactly(size)
            await reader.readexactly(2)
        while await reader.readuntil(b"\r\n") != b"\r\n":  # trailers
            pass
    else:
        yield await reader.readexactly(int(headers.get("content-length", "0")))


async def _result(lines, report) -> bytes:
    """The answer of an event stream (progress told to report); the rest of
    the stream read, so that the connection serves again."""
    buffered = []
    answer = problem = None
    async for line in lines:
        buffered.append(line)
        if line not in (b"\n", b"\r\n"):
            continue
        for event, data in _progress.events(buffered):
            if event == "progress" and report:
                told = json.loads(data)
                if report(told["fraction"], told.get("best_peak")):
                    stop = FtmdError(_progress.CANCELLED)
                    stop.retryable = False  # the caller's own stop
                    raise stop  # the connection is closed: the server stops
            elif event == "result":
                answer = data.encode() + b"\n"
            elif event == "problem":
                problem = json.loads(data)
        buffered = []
    if problem is not None:
        raise FtmdError(problem)
    if answer is None:
        raise _failure("the event stream ended without a result", connection=True)
    return answer

