"""Parameter studies: many requests answered once each, written as they
come, resumed after a stop, serially or on a Dask cluster (docs/studies.md).

    from functools import partial
    from ftmd_client import Client, study
    items = study.grid("design", {"fe": 1}, r=[0.01 * k for k in range(1, 51)],
                       criterion=["equal-resonance", "minmax"])
    answers = study.run(items, Client(), out="designs.ndjson")
    # or, on a cluster:  dask = distributed.Client("tcp://scheduler:8786")
    answers = study.run_dask(items, dask, partial(Client, binary="ftmd", threads=1),
                             out="designs.ndjson")
    table = study.frame(answers)        # a pandas DataFrame

An item is a batch line of the contract (docs/api.md "Batches"): {"id",
"endpoint", "request"}, its id unique in the study.  An answer is its
answer line, {"id", "status", "body"}.  The results file holds one answer
line per answered id, appended as each comes; a study run again with the
same file skips the ids it holds (a 503 line, the server busy, is not an
answer and is asked again), so a stopped study resumes where it stopped.
"""
from __future__ import annotations

import itertools
import json
import os
from typing import Any, Callable, Iterable, Mapping

from . import progress as _progress
from .client import Client, FtmdError


def grid(endpoint: str, base: Mapping[str, Any] | None = None,
         **axes: Iterable) -> list[dict]:
    """Every combination of the axes' values over base (the last axis
    varying fastest), as items with ids 0, 1, ...  An axis named with dots
    sets a nested member: ``**{"system.r": [...]}``."""
    names = list(axes)
    items = []
    for k, values in enumerate(itertools.product(*(list(axes[n]) for n in names))):
        request = json.loads(json.dumps(base or {}))  # a deep copy
        for name, value in zip(names, values):
            _set(request, name.split("."), _plain(value))
        items.append({"id": k, "endpoint": endpoint, "request": request})
    return items


def from_requests(endpoint: str, requests: Iterable[Mapping[str, Any]]) -> list[dict]:
    """A list of requests of one endpoint as items with ids 0, 1, ..."""
    return [{"id": k, "endpoint": endpoint, "request": dict(r)}
            for k, r in enumerate(requests)]


def answered(out: str | os.PathLike) -> dict:
    """The answers a results file holds, by id (none when it does not
    exist).  A last line cut short by a stop is dropped from the file, so
    that what is appended next starts on a line of its own."""
    found: dict = {}
    try:
        f = open(out, "r+b")
    except FileNotFoundError:
        return found
    with f:
        good = 0
        for line in f:
            try:
                answer = json.loads(line) if line.endswith(b"\n") else None
            except ValueError:
                answer = None
            if answer is None:
                break
            good += len(line)
            if answer.get("status") != 503:
                found[_key(answer["id"])] = answer
        f.truncate(good)
    return found


def run(items: list[Mapping[str, Any]], client: Client | None = None,
        out: str | os.PathLike | None = None, progress=None) -> list[dict]:
    """Answers the items with client (default: the local ftmd), in one
    stream of batches, appending each answer to out as it comes; the
    answers, in the items' order.  progress: called as progress(answered,
    total) after each answer (those of out included), or True for a tqdm
    bar (a line on stderr without tqdm)."""
    todo, done = _plan(items, out)
    with _Results(out, done, len(items), progress) as results:
        if todo:
            client = client or Client()
            for position, answer in client.stream(todo):
                results.add(_with_id(todo[position]["id"], answer))
    return [done[_key(item["id"])] for item in items]


def run_dask(items: list[Mapping[str, Any]], dask, make_client: Callable[[], Client] = Client,
             out: str | os.PathLike | None = None, partitions: int | None = None,
             retries: int = 2, progress=None) -> list[dict]:
    """Answers the items on the Dask cluster of the distributed.Client
    dask: the items not yet answered in out are cut into partitions
    (default: 4 a worker), each answered on a worker by make_client() (a
    picklable callable: functools.partial(Client, URL) for a service,
    partial(Client, binary=..., threads=1) for the CLI), sent again up to
    retries times when it raises; a partition lost with its worker is
    redone by Dask.  Each partition's answers go to out as it finishes.
    Raises the first partition's error left after its retries, once every
    other partition is in out; the answers, in the items' order.  progress:
    as run's, told as each partition comes back."""
    from distributed import as_completed

    todo, done = _plan(items, out)
    if partitions is None:
        partitions = 4 * max(1, len(dask.scheduler_info()["workers"]))
    size = max(1, -(-len(todo) // max(1, partitions)))  # 1: nothing left to do
    parts = [todo[k:k + size] for k in range(0, len(todo), size)]
    futures = [dask.submit(_answer_part, part, make_client, retries=retries, pure=False)
               for part in parts]
    failure = None
    with _Results(out, done, len(items), progress) as results:
        for future in as_completed(futures):
            try:
                answers = future.result()
            except Exception as e:  # noqa: BLE001 - raised below, after the rest
                failure = failure or e
                continue
            for answer in answers:
                results.add(answer)
    if failure is not None:
        raise failure
    return [done[_key(item["id"])] for item in items]


def frame(answers: Iterable[Mapping[str, Any]]):
    """The answers as a pandas DataFrame: id, status and the body's members
    flattened ("peak.y1", ...); a refused answer's members are the
    problem's (type, detail, field)."""
    import pandas

    answers = list(answers)
    table = pandas.json_normalize([a["body"] for a in answers])
    table.insert(0, "status", [a["status"] for a in answers])
    table.insert(0, "id", [a["id"] for a in answers])
    return table


# ------------------------------------------------------------------ parts
def _answer_part(part: list, make_client: Callable[[], Client]) -> list[dict]:
    """One partition answered on a worker."""
    with make_client() as client:
        answers = [None] * len(part)
        for position, answer in client.stream(part):
            answers[position] = _with_id(part[position]["id"], answer)
    return answers


def _plan(items: list[Mapping[str, Any]], out) -> tuple[list, dict]:
    """The items left to answer, and the answers out already holds."""
    keys = [_key(item["id"]) for item in items]
    if len(set(keys)) != len(keys):
        raise ValueError("the items' ids are not unique")
    done = answered(out) if out is not None else {}
    return [item for item, key in zip(items, keys) if key not in done], done


class _Results:
    """The answers by id, each one also appended to the results file and
    counted to progress."""

    def __init__(self, out, done: dict, total: int, progress):
        self.done, self.total = done, total
        self._counter = _progress.counter(progress, total, len(done))
        self.progress = self._counter.__enter__()
        self.file = open(out, "ab") if out is not None else None

    def add(self, answer: dict) -> None:
        if self.file is not None:
            self.file.write(json.dumps(answer, allow_nan=False).encode() + b"\n")
            self.file.flush()
        self.done[_key(answer["id"])] = answer
        if self.progress is not None:
            self.progress(len(self.done), self.total)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._counter.__exit__(*exc)
        if self.file is not None:
            self.file.close()


def _with_id(id_: Any, answer: Mapping[str, Any]) -> dict:
    """The answer line with its item's id first (a server that does not
    echo ids still answers in order)."""
    if "id" in answer and _key(answer["id"]) != _key(id_):
        raise FtmdError({"type": "about:blank", "title": "Wrong answer", "status": None,
                         "detail": f"answer for id {answer['id']!r} in the place of {id_!r}"})
    return {"id": id_, **{k: v for k, v in answer.items() if k != "id"}}


def _key(id_: Any) -> Any:
    """An id as the contract compares them: 7 and 7.0 are one integer id."""
    if isinstance(id_, float) and id_.is_integer():
        return int(id_)
    return id_


def _plain(value: Any) -> Any:
    """numpy scalars as Python numbers, for JSON."""
    return value.item() if hasattr(value, "item") else value


def _set(request: dict, path: list[str], value: Any) -> None:
    for name in path[:-1]:
        request = request.setdefault(name, {})
    request[path[-1]] = value
