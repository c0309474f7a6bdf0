"""Tests of the Python client (clients/python/ftmd_client) against the real
server ($FTMD_URL) and the real CLI ($FTMD).  Run by tests/python/run.sh;
prints "ok - NAME" / "not ok - NAME" per test and "N passed, N failed".

Expected values come from physics.md's closed forms or from the contract
(field names, statuses), never from the client's own output; the two
transports are compared with each other byte for byte.
With FTMD_TEST_NO_NUMPY=1 numpy is made unimportable first, so that the
plain-list path is tested on a machine that has numpy.
"""
import json
import math
import os
import sys
import time
import unittest

if os.environ.get("FTMD_TEST_NO_NUMPY") == "1":
    sys.modules["numpy"] = None  # "import numpy" now raises ImportError

import tap  # noqa: E402  (tests/python/tap.py, beside this file)
from ftmd_client import Client, FtmdError, results  # noqa: E402

URL = os.environ["FTMD_URL"]
CLI = os.environ["FTMD"]
LIBRARY = os.environ["FTMD_LIBRARY"]
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NUMPY = os.environ.get("FTMD_TEST_NO_NUMPY") != "1"

SYSTEM = {"r": 0.1, "omega_a": 0.95, "xi1": 0.01, "xi2": 0.01, "mu": 0.3, "fe": 1}
# One request per endpoint, each written with the client's keywords.
CALLS = [
    ("response", dict(system=SYSTEM, omega={"from": 0.5, "to": 1.5, "points": 41})),
    ("limit_friction", dict(system=SYSTEM, omega=[0.8, 0.9, 1.0])),
    ("design", dict(r=0.1, fe=1, criterion="minmax", xi2=0.02)),
    ("inverse_design", dict(fe=1, ya=5)),
    ("simulate", dict(system=SYSTEM, omega=0.9, record_periods=1,
                      samples_per_period=16)),
    ("robustness", dict(system=SYSTEM, levels=5)),
]


class BothTransports(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.http = Client(URL, arrays="list")
        cls.cli = Client(binary=CLI, arrays="list")

    @classmethod
    def tearDownClass(cls):
        cls.http.close()

    def test_every_endpoint_same_bytes_over_http_and_cli(self):
        # The contract: for one request the CLI and the server give the
        # same body, byte for byte; the client must not change that.
        for method, kwargs in CALLS:
            with self.subTest(method=method):
                via_http = getattr(self.http, method)(**kwargs)
                via_cli = getattr(self.cli, method)(**kwargs)
                self.assertEqual(via_http, via_cli)
                endpoint = method.replace("_", "-")
                request = {k: v for k, v in kwargs.items()}
                self.assertEqual(self.http.raw(endpoint, request),
                                 self.cli.raw(endpoint, request))

    def test_equal_resonance_design_is_the_closed_form(self):
        # physics.md section 4, undamped: omega_a = 1/sqrt(1+r) (Eq 21) and
        # mu = fe sqrt(r/(1+r)) (Eq 22 corrected, Errata 3).
        r, fe = 0.1, 2.0
        for client in (self.http, self.cli):
            d = client.design(r=r, fe=fe)
            self.assertAlmostEqual(d.omega_a, 1 / math.sqrt(1 + r), places=10)
            self.assertAlmostEqual(d.mu, fe * math.sqrt(r / (1 + r)), places=10)
            self.assertEqual(d.criterion, "equal-resonance")

    def test_undamped_inverse_design_is_the_closed_form(self):
        # physics.md section 5: r = fe^2 / (Ya (Ya - 2 fe)) (Eq 24).
        fe, ya = 1.0, 5.0
        d = self.http.inverse_design(fe=fe, ya=ya)
        self.assertAlmostEqual(d.r, fe**2 / (ya * (ya - 2 * fe)), places=10)

    def test_stuck_response_is_the_single_mass_formula(self):
        # A friction too large to slip: both masses move as one,
        # y1 = fe / |1 - (1+r) w^2| when xi1 = 0 (physics.md section 2).
        system = {"r": 0.1, "omega_a": 1, "mu": 1000, "fe": 1}
        a = self.cli.response(system=system, omega=[0.5, 0.7])
        for w, y1 in zip([0.5, 0.7], a.y1):
            self.assertAlmostEqual(y1, 1 / abs(1 - 1.1 * w * w), places=9)
        self.assertEqual(a.regime, ["stick", "stick"])

    def test_unset_keywords_are_not_sent(self):
        # xi2 is refused with equal-resonance (docs/api.md): a client that
        # sent its defaults would be refused here.
        self.assertEqual(self.http.design(r=0.1, fe=1, xi1=0.01).criterion,
                         "equal-resonance")


class Problems(unittest.TestCase):
    def check_problem(self, client, call, status, type_, field):
        with self.assertRaises(FtmdError) as caught:
            call(client)
        e = caught.exception
        self.assertEqual((e.status, e.type, e.field), (status, type_, field))
        self.assertTrue(e.detail)
        self.assertEqual(e.problem["status"], status)
        return e

    def test_bad_field_is_raised_with_its_pointer_on_both_transports(self):
        # Contract, "Errors": 422, a JSON Pointer naming the member.
        details = []
        for client in (Client(URL), Client(binary=CLI)):
            e = self.check_problem(client, lambda c: c.design(r=-1, fe=1),
                                   422, "/problems/invalid-field", "/r")
            details.append(e.detail)
        self.assertEqual(details[0], details[1])

    def test_nested_field_pointer(self):
        bad = dict(SYSTEM, mu=-0.5)
        self.check_problem(Client(URL), lambda c: c.response(system=bad, omega=[1.0]),
                           422, "/problems/invalid-field", "/system/mu")

    def test_unknown_keyword_goes_through_and_is_refused_by_name(self):
        # Any keyword is passed on, so a typo reaches the service, which
        # refuses unknown members (contract) naming it.
        self.check_problem(Client(binary=CLI),
                           lambda c: c.design(r=0.1, fe=1, xi_1=0.01),
                           422, "/problems/invalid-field", "/xi_1")

    def test_no_solution_problem(self):
        # Undamped inverse design needs ya > 2 fe (physics.md Eq 24).
        self.check_problem(Client(URL), lambda c: c.inverse_design(fe=1, ya=2),
                           422, "/problems/no-solution", "/ya")

    def test_body_that_is_not_json_is_400(self):
        for client in (Client(URL), Client(binary=CLI)):
            with self.assertRaises(FtmdError) as caught:
                client.raw("design", b"{not json")
            self.assertEqual((caught.exception.status, caught.exception.type),
                             (400, "/problems/not-json"))

    def test_unknown_endpoint_is_refused_before_sending(self):
        with self.assertRaises(ValueError):
            Client(URL).raw("desing", {})


class Csv(unittest.TestCase):
    def test_cli_csv_is_ftmd_csv(self):
        # The CSV of the README ("CSV answers") is ftmd --csv's; the client
        # must hand it over unchanged.
        import subprocess
        request = dict(system=SYSTEM, omega=[0.8, 0.9, 1.0])
        want = subprocess.run([CLI, "response", "--csv"], capture_output=True,
                              input=json.dumps(request).encode()).stdout.decode()
        self.assertEqual(Client(binary=CLI).csv("response", request), want)
        self.assertTrue(want.startswith("# ftmd "))

    def test_http_csv_is_the_cli_csv(self):
        # The server answers Accept: text/csv with the api's CSV: the same
        # text as the CLI's (the contract's "same body" rule, for CSV).
        request = dict(system=SYSTEM, omega={"from": 0.5, "to": 1.5, "points": 101})
        with Client(URL) as client:
            self.assertEqual(client.csv("response", request),
                             Client(binary=CLI).csv("response", request))

    def test_no_csv_of_a_design(self):
        with self.assertRaises(ValueError):
            Client(binary=CLI).csv("design", {"r": 0.1, "fe": 1})


class Batch(unittest.TestCase):
    # Expected: each answer is what the single call gives (the contract:
    # a batch body is the endpoint's body), in the order given.
    PAIRS = [(m.replace("_", "-"), kw) for m, kw in CALLS] + [
        ("design", {"r": -1, "fe": 1}),
        ("design", {"r": 0.2, "fe": 1})]

    def check(self, client):
        results = client.batch(self.PAIRS)
        self.assertEqual(len(results), len(self.PAIRS))
        single = Client(binary=CLI, arrays="list")
        for (endpoint, request), got in zip(self.PAIRS, results):
            with self.subTest(endpoint=endpoint, request=request):
                if request.get("r") == -1:
                    self.assertIsInstance(got, FtmdError)
                    self.assertEqual((got.status, got.field), (422, "/r"))
                else:
                    self.assertEqual(got, single.call(endpoint, request))

    def test_cli_batch_answers_in_order_with_refusals_in_place(self):
        self.check(Client(binary=CLI, arrays="list"))

    def test_http_batch_gives_the_same(self):
        with Client(URL, arrays="list") as client:
            self.check(client)

    def test_unknown_endpoint_is_refused_before_sending(self):
        with self.assertRaises(ValueError):
            Client(binary=CLI).batch([("desing", {})])


@unittest.skipUnless(NUMPY, "numpy made unimportable")
class Arrays(unittest.TestCase):
    def test_numeric_lists_become_arrays(self):
        import numpy
        a = Client(URL, arrays="numpy").response(
            system=SYSTEM, omega=numpy.linspace(0.5, 1.5, 11))
        self.assertIsInstance(a.y1, numpy.ndarray)
        self.assertEqual(a.y1.shape, (11,))
        # The inputs' own grid comes back: linspace's points, in order.
        numpy.testing.assert_allclose(a.omega, numpy.linspace(0.5, 1.5, 11),
                                      rtol=1e-11)
        self.assertIsInstance(a.regime, list)  # strings stay a list

    def test_null_is_unbounded_and_becomes_inf(self):
        # docs/api.md: mu_limit is null (unbounded) at the stuck resonance
        # 1/sqrt(1+r) when xi1 = 0; r = 3 puts it at 0.5, exact in binary.
        import numpy
        system = {"r": 3, "omega_a": 1, "fe": 1}
        a = Client(binary=CLI, arrays="numpy").limit_friction(
            system=system, omega=[0.25, 0.5])
        self.assertTrue(numpy.isfinite(a.mu_limit[0]))
        self.assertEqual(a.mu_limit[1], numpy.inf)


@unittest.skipIf(NUMPY, "numpy importable")
class PlainLists(unittest.TestCase):
    def test_default_is_lists_without_numpy(self):
        a = Client(URL).response(system=SYSTEM, omega=[0.9, 1.1])
        self.assertIsInstance(a.y1, list)
        with self.assertRaises(ValueError):
            Client(URL, arrays="numpy")


class Methods(unittest.TestCase):
    """The client's endpoint methods against the server's /openapi.json (the
    api's endpoint and member tables): one method per POST path, and its
    keywords the top-level members of the endpoint's request forms."""

    @classmethod
    def setUpClass(cls):
        import urllib.request
        with urllib.request.urlopen(URL + "/openapi.json") as r:
            cls.doc = json.load(r)

    def members(self, schema):
        if "$ref" in schema:
            name = schema["$ref"].rsplit("/", 1)[1]
            return self.members(self.doc["components"]["schemas"][name])
        names = set(schema.get("properties", {}))
        for alt in schema.get("oneOf", []):
            names |= self.members(alt)
        return names

    def test_every_endpoint_has_a_method_with_every_member(self):
        import inspect
        # /batch takes NDJSON lines of the others, not members (Client.batch)
        endpoints = [p[1:] for p, item in self.doc["paths"].items()
                     if "post" in item and p != "/batch"]
        from ftmd_client.client import ENDPOINTS
        self.assertEqual(sorted(endpoints), sorted(ENDPOINTS))
        for endpoint in endpoints:
            with self.subTest(endpoint=endpoint):
                method = getattr(Client, endpoint.replace("-", "_"))
                keywords = {name for name, p in inspect.signature(method).parameters.items()
                            if p.kind == p.KEYWORD_ONLY}
                schema = self.doc["paths"]["/" + endpoint]["post"]["requestBody"][
                    "content"]["application/json"]["schema"]
                self.assertEqual(keywords, self.members(schema))


class Stub:
    """A server on a free loopback port standing in front of the real one:
    ``script`` says, for the n-th POST (from 0), "503" (over-budget, with
    ``retry_after`` as Retry-After when not None), "429", or "forward" (to
    the real server; in the first POST /batch's answer, line ``busy_line``
    is replaced by a 503 when set).  It records each POST's path and line count."""

    def __init__(self, script, retry_after=None, busy_line=None):
        import http.server
        import threading
        import urllib.request
        stub = self
        self.posts = []

        class Handler(http.server.BaseHTTPRequestHandler):
            def log_message(self, *args):
                pass

            def answer(self, status, kind, data, extra=()):
                self.send_response(status)
                self.send_header("Content-Type", kind)
                self.send_header("Content-Length", str(len(data)))
                for name, value in extra:
                    self.send_header(name, value)
                self.end_headers()
                self.wfile.write(data)

            def do_POST(self):
                body = self.rfile.read(int(self.headers["Content-Length"]))
                n = len(stub.posts)
                stub.posts.append((self.path, body.count(b"\n")))
                step = script[min(n, len(script) - 1)]
                if step in ("503", "429"):
                    status = int(step)
                    problem = {"type": "/problems/over-budget", "title": "t",
                               "status": status, "detail": "busy"}
                    wait = [] if retry_after is None else [("Retry-After", str(retry_after))]
                    self.answer(status, "application/problem+json",
                                json.dumps(problem).encode(), wait)
                    return
                request = urllib.request.Request(URL + self.path, data=body, headers={
                    "Content-Type": self.headers["Content-Type"]})
                with urllib.request.urlopen(request) as real:
                    data, kind = real.read(), real.headers["Content-Type"]
                if self.path == "/batch" and busy_line is not None and n == 0:
                    lines = data.splitlines(keepends=True)
                    lines[busy_line] = json.dumps({"status": 503, "body": {
                        "type": "/problems/over-budget", "status": 503}}).encode() + b"\n"
                    data = b"".join(lines)
                self.answer(200, kind, data)

        self.server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.server.server_address[1]}"
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)
        self.thread.start()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.server.shutdown()
        self.server.server_close()


class Retries(unittest.TestCase):
    """docs/api.md: a busy server answers 503 over-budget with Retry-After;
    the client waits that long (its waits recorded, not slept) and sends
    again; a 4xx is the caller's to fix and is never sent again."""

    def setUp(self):
        import ftmd_client.client as module
        self.module, self.waits = module, []
        self.saved, module._sleep = module._sleep, self.waits.append

    def tearDown(self):
        self.module._sleep = self.saved

    REQUEST = {"r": 0.1, "fe": 1}

    def test_503_with_retry_after_is_waited_for_and_succeeds(self):
        want = Client(URL).raw("design", self.REQUEST)
        with Stub(["503", "503", "forward"], retry_after=7) as stub:
            self.assertEqual(Client(stub.url).raw("design", self.REQUEST), want)
        self.assertEqual(self.waits, [7, 7])
        self.assertEqual(len(stub.posts), 3)

    def test_503_without_retry_after_backs_off_exponentially(self):
        with Stub(["503", "503", "503", "forward"]) as stub:
            Client(stub.url, backoff=0.25).raw("design", self.REQUEST)
        self.assertEqual(self.waits, [0.25, 0.5, 1.0])

    def test_retries_run_out_with_the_503(self):
        with Stub(["503"], retry_after=1) as stub:
            with self.assertRaises(FtmdError) as caught:
                Client(stub.url, retries=2).raw("design", self.REQUEST)
        self.assertEqual((caught.exception.status, caught.exception.retry_after), (503, 1))
        self.assertEqual(len(stub.posts), 3)

    def test_a_4xx_is_never_sent_again(self):
        with Stub(["429"], retry_after=1) as stub:
            with self.assertRaises(FtmdError) as caught:
                Client(stub.url).raw("design", self.REQUEST)
        self.assertEqual(caught.exception.status, 429)
        self.assertEqual((len(stub.posts), self.waits), (1, []))

    def test_a_busy_batch_line_is_sent_again_alone(self):
        # The server answers a line it cannot take now 503 in its place
        # (README, POST /batch): only that line goes again.
        pairs = [("design", {"r": 0.05 * k, "fe": 1}) for k in range(1, 5)]
        want = Client(URL, arrays="list").batch(pairs)
        with Stub(["forward"], busy_line=2) as stub:
            got = Client(stub.url, arrays="list").batch(pairs)
        self.assertEqual(got, want)
        self.assertEqual(stub.posts, [("/batch", 4), ("/batch", 1)])
        self.assertEqual(len(self.waits), 1)

    def test_a_refused_connection_is_an_ftmd_error_after_its_retries(self):
        import socket
        with socket.socket() as s:  # a port nobody listens on
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        with self.assertRaises(FtmdError) as caught:
            Client(f"http://127.0.0.1:{port}", retries=1).raw("design", self.REQUEST)
        self.assertIsNone(caught.exception.status)
        self.assertIsInstance(caught.exception.__cause__, ConnectionRefusedError)
        self.assertEqual(self.waits, [0.5])

    def test_a_missing_program_is_an_ftmd_error(self):
        with self.assertRaises(FtmdError) as caught:
            Client(binary="/nonexistent/ftmd").raw("design", self.REQUEST)
        self.assertIsNone(caught.exception.status)
        self.assertEqual(self.waits, [])  # not a transport that may recover


class Limits(unittest.TestCase):
    """docs/api.md "Limits": an HTTP body is at most 1 MiB and a POST
    /batch at most 10000 lines; a study beyond them is cut into batches
    under both, and gives what one `ftmd batch` of all its lines gives."""

    def test_over_10000_lines(self):
        pairs = [("limit-friction", {"system": {"r": 0.1, "omega_a": 1, "fe": 1},
                                     "omega": [0.5 + k * 1e-4]}) for k in range(10001)]
        self.assertEqual(Client(URL, arrays="list").batch(pairs),
                         Client(binary=CLI, arrays="list").batch(pairs))

    def test_over_1_mib_of_lines(self):
        omega = [0.5 + k * 1e-3 for k in range(1000)]  # about 10 KB a line
        pairs = [("limit-friction", {"system": {"r": 0.01 * (k + 1), "omega_a": 1, "fe": 1},
                                     "omega": omega}) for k in range(150)]
        self.assertGreater(len(json.dumps(pairs)), 1 << 20)
        self.assertEqual(Client(URL, arrays="list").batch(pairs),
                         Client(binary=CLI, arrays="list").batch(pairs))

    def test_a_line_over_1_mib_is_413_in_its_place(self):
        big = {"system": SYSTEM, "omega": [1.0] * 300000}  # 1.2 MB of JSON
        results = Client(URL).batch([("design", {"r": 0.1, "fe": 1}),
                                     ("response", big)])
        self.assertIsInstance(results[0], dict)
        self.assertIsInstance(results[1], FtmdError)
        self.assertEqual((results[1].status, results[1].type),
                         (413, "/problems/body-too-large"))

    def test_a_request_over_1_mib_is_a_413_ftmd_error(self):
        big = {"system": SYSTEM, "omega": [1.0] * 300000}
        with self.assertRaises(FtmdError) as caught:  # refused before sending
            Client(URL).response(**big)
        self.assertEqual(caught.exception.status, 413)
        with self.assertRaises(FtmdError) as caught:  # sent: the server's 413
            Client(URL, max_body=4 << 20).response(**big)
        self.assertEqual((caught.exception.status, caught.exception.type),
                         (413, "/problems/body-too-large"))


class Ids(unittest.TestCase):
    """docs/api.md "Batches": a line's id comes back on its answer line."""

    def test_stream_echoes_ids_with_positions(self):
        lines = [{"id": "a", "endpoint": "design", "request": {"r": 0.1, "fe": 1}},
                 {"id": 2, "endpoint": "design", "request": {"r": -1, "fe": 1}}]
        got = dict(Client(binary=CLI).stream(lines))
        self.assertEqual((got[0]["id"], got[0]["status"]), ("a", 200))
        self.assertEqual((got[1]["id"], got[1]["status"]), (2, 422))


def problem_of(client, endpoint, body):
    """The problem client raises for body, None when answered."""
    try:
        client.raw(endpoint, body)
    except FtmdError as e:
        return e.problem
    return None


class ThreeTransports(unittest.TestCase):
    """The contract's "same body" rule across the three transports: the
    CLI, the library in process (api/call.h, the path the CLI itself takes)
    and the server, for answers, refusals, CSV and batch lines."""

    @classmethod
    def setUpClass(cls):
        cls.clients = {"cli": Client(binary=CLI), "library": Client(library=LIBRARY),
                       "http": Client(URL)}

    def same(self, get):
        got = {name: get(client) for name, client in self.clients.items()}
        self.assertEqual(got["library"], got["cli"])
        self.assertEqual(got["http"], got["cli"])
        return got["cli"]

    def test_every_endpoint_same_bytes(self):
        exact = ("design", dict(r=0.05, fe=1, criterion="exact-minmax"))
        for method, kwargs in CALLS + [exact]:
            endpoint = method.replace("_", "-")
            with self.subTest(endpoint=endpoint):
                body = self.same(lambda c: c.raw(endpoint, kwargs))
                self.assertTrue(body.endswith(b"\n"))

    def test_every_example_same_bytes(self):
        # examples/<endpoint>.json and -physical.json (docs/api.md).
        for endpoint in results.TYPES:
            for name in (endpoint, endpoint + "-physical"):
                path = os.path.join(ROOT, "examples", name + ".json")
                if os.path.exists(path):
                    with self.subTest(example=name), open(path, "rb") as f:
                        body = f.read()
                        self.same(lambda c: c.raw(endpoint, body))

    def test_refusals_are_the_same_problem(self):
        cases = [("design", {"r": -1, "fe": 1}), ("design", b"{not json"),
                 ("inverse-design", {"fe": 1, "ya": 2}),
                 ("simulate", dict(system=SYSTEM, omega=0.9, record_periods=1000,
                                   samples_per_period=1000))]
        for endpoint, body in cases:
            with self.subTest(endpoint=endpoint, body=body):
                self.assertIsNotNone(self.same(lambda c: problem_of(c, endpoint, body)))

    def test_csv_same_text(self):
        request = dict(system=SYSTEM, omega=[0.8, 0.9, 1.0])
        self.assertTrue(self.same(lambda c: c.csv("response", request)).startswith("# ftmd "))

    def test_batch_lines_same_answers(self):
        # POST /batch does not echo ids (docs/api.md "Batches"): compared
        # without them, by position.
        lines = [{"endpoint": m.replace("_", "-"), "request": kw} for m, kw in CALLS]
        lines.append({"endpoint": "design", "request": {"r": -1, "fe": 1}})
        got = self.same(lambda c: sorted(c.stream(lines), key=lambda p: p[0]))
        self.assertEqual([a["status"] for _, a in got], [200] * len(CALLS) + [422])

    def test_library_batch_line_over_1_mib_is_413(self):
        # The CLI's line limit (cli/batch.c, api/call.h): the same answer in
        # process.
        big = {"endpoint": "response", "request": {"system": SYSTEM, "omega": [1.0] * 300000}}
        for name in ("cli", "library"):
            [(_, answer)] = list(self.clients[name].stream([big]))
            self.assertEqual((answer["status"], answer["body"]["type"]),
                             (413, "/problems/body-too-large"))


def leftovers(value, path="") -> list:
    """The paths of the members some typed object left in its extra."""
    import dataclasses
    if isinstance(value, list):
        return [p for k, v in enumerate(value) for p in leftovers(v, f"{path}/{k}")]
    if not dataclasses.is_dataclass(value):
        return []
    found = [f"{path}/{name}" for name in value.extra]
    for f in dataclasses.fields(value):
        if f.name not in ("extra", "raw", "data"):
            found += leftovers(getattr(value, f.name), f"{path}/{f.name}")
    return found


class LibraryEntry(unittest.TestCase):
    """fapi_call's own cases (api/call.h), through ctypes: what the CLI
    refuses by its usage (exit 2) is a problem here, never a crash or a
    500."""

    def setUp(self):
        from ftmd_client.library import Library
        self.library = Library(LIBRARY)

    def problem(self, *args, **kwargs):
        status, data = self.library.call(*args, **kwargs)
        return status, json.loads(data)

    def test_csv_of_an_endpoint_without_one_is_422(self):
        status, body = self.problem("design", b'{"r":0.1,"fe":1}', csv=True)
        self.assertEqual((status, body["type"]), (422, "/problems/invalid-field"))

    def test_an_unknown_endpoint_is_404(self):
        status, body = self.problem("desing", b"{}")
        self.assertEqual((status, body["type"]), (404, "/problems/not-found"))

    def test_an_empty_batch_line_is_400_in_its_line(self):
        status, line = self.problem("batch", b"")
        self.assertEqual((status, line["status"], line["body"]["type"]),
                         (400, 400, "/problems/not-json"))

    def test_a_batch_line_keeps_its_id(self):
        status, line = self.problem("batch", b'{"id":"x","endpoint":"design",'
                                             b'"request":{"r":0.1,"fe":1}}')
        self.assertEqual((status, line["id"], line["body"]["criterion"]),
                         (200, "x", "equal-resonance"))

    def test_an_exception_in_progress_stops_and_is_raised(self):
        def boom(fraction, best):
            raise KeyError("from the callback")
        with self.assertRaises(KeyError):
            self.library.call("design", b'{"r":0.0617,"fe":1,"criterion":"exact-minmax"}',
                              progress=boom)


class Typed(unittest.TestCase):
    """ftmd_client.results: a dataclass per endpoint, raw kept, and one
    rule for null: unbounded (docs/api.md "No NaN, no infinity") is inf in
    the members listed there, scalars and arrays alike, with numpy or not."""

    MODES = ["numpy", "list"] if NUMPY else ["list"]

    def test_every_example_answer_is_named_by_its_class(self):
        # Every member of every example answer (nondimensional and SI) is
        # a field of its class: nothing left over in extra.
        client = Client(library=LIBRARY)
        for endpoint, kind in results.TYPES.items():
            for name in (endpoint, endpoint + "-physical"):
                path = os.path.join(ROOT, "examples", name + ".json")
                if not os.path.exists(path):
                    continue
                with self.subTest(example=name), open(path) as f:
                    got = client.typed(endpoint, json.load(f))
                    self.assertIsInstance(got, kind)
                    self.assertEqual(leftovers(got), [])

    def test_design_fields_and_raw(self):
        # Equal resonance, undamped: omega_a = 1/sqrt(1+r) (physics.md Eq 21);
        # xi1 = 0 leaves the uncontrolled peak unbounded (docs/api.md).
        for arrays in self.MODES:
            d = Client(library=LIBRARY, arrays=arrays).design(r=0.1, fe=1)
            self.assertIsInstance(d, results.Design)
            self.assertAlmostEqual(d.omega_a, 1 / math.sqrt(1.1), places=10)
            self.assertIsInstance(d.peak, results.Peak)
            self.assertIsInstance(d.peak_exact, results.ExactPeak)
            self.assertIsInstance(d.peak_exact.humps[0], results.Peak)
            self.assertEqual(d.peak_exact.humps[0].y1, d.peak_exact.y1)
            self.assertEqual((d.unique, d.alternatives), (True, []))
            self.assertEqual(d.y1_uncontrolled_peak, math.inf)
            self.assertIsNone(d.raw["y1_uncontrolled_peak"])
            self.assertEqual(d.data["y1_uncontrolled_peak"], math.inf)

    def test_null_is_inf_in_arrays_and_nested_objects_alike(self):
        # mu_limit is unbounded at the stuck resonance 1/sqrt(1+r) with
        # xi1 = 0: r = 3 puts it at 0.5, exact in binary; friction_margin
        # with it (docs/api.md).
        for arrays in self.MODES:
            a = Client(binary=CLI, arrays=arrays).limit_friction(
                system={"r": 3, "omega_a": 1, "fe": 1, "mu": 0.5}, omega=[0.25, 0.5])
            self.assertEqual(list(a.mu_limit)[1], math.inf)
            self.assertEqual(list(a.friction_margin)[1], math.inf)
            self.assertTrue(math.isfinite(list(a.mu_limit)[0]))
            self.assertEqual(a.raw["mu_limit"][1], None)
            # call()'s dict follows the same rule.
            same = Client(binary=CLI, arrays=arrays).call("limit-friction", {
                "system": a.raw["system"], "omega": a.raw["omega"]})
            self.assertEqual(list(same["mu_limit"]), list(a.mu_limit))

    def test_other_nulls_stay_none(self):
        # meets_target null: not certified; viscous_baseline null: none
        # exists; target_margin null: 1 - peak/ya with the peak unbounded.
        got = results.typed("inverse-design", {"meets_target": None,
                                                "viscous_baseline": None,
                                                "target_margin": None})
        self.assertIsNone(got.meets_target)
        self.assertIsNone(got.viscous_baseline)
        self.assertEqual(got.target_margin, -math.inf)
        self.assertIsNone(got.omega_a)  # absent

    def test_unknown_members_are_kept(self):
        got = results.typed("design", {"omega_a": 0.9, "learned_later": [1, None]})
        self.assertEqual((got.omega_a, got.extra), (0.9, {"learned_later": [1, None]}))


class Progress(unittest.TestCase):
    """docs/api.md "Progress and cancellation": an exact design reports how
    far it is, fraction in [0, 1] never decreasing, then its answer, the
    plain one's bytes; a callback's true return stops it.  Each request is
    no earlier test or run (the suite runs three times against one server)
    sent, so that the server's cache has no answer (a cached answer streams
    its result alone): r is offset by the process id."""

    R = 0.06 + (os.getpid() % 100000) * 1e-8

    def reports(self, make, r):
        request = {"r": r, "fe": 1, "criterion": "exact-minmax"}
        seen = []
        got = make(lambda f, best: seen.append((f, best))).raw("design", request)
        self.assertEqual(got, Client(binary=CLI).raw("design", request))
        self.assertTrue(seen)
        fractions = [f for f, _ in seen]
        self.assertEqual(fractions, sorted(fractions))
        self.assertTrue(all(0 <= f <= 1 for f in fractions))
        self.assertTrue(all(b is None or b > 0 for _, b in seen))

    def test_over_http_from_the_event_stream(self):
        self.reports(lambda p: Client(URL, progress=p), self.R + 1e-3)

    def test_in_process_from_the_library(self):
        self.reports(lambda p: Client(library=LIBRARY, progress=p), self.R + 2e-3)

    def cancelled(self, client, r):
        with self.assertRaises(FtmdError) as caught:
            client.design(r=r, fe=1, criterion="exact-minmax")
        self.assertEqual((caught.exception.status, caught.exception.type),
                         (503, "/problems/cancelled"))

    def test_a_true_return_stops_it_in_process(self):
        self.cancelled(Client(library=LIBRARY, progress=lambda f, b: True), self.R + 3e-3)

    def test_a_true_return_stops_it_on_the_server(self):
        # Leaving cancels: the server counts the stopped computation.
        before = cancelled_designs()
        self.cancelled(Client(URL, progress=lambda f, b: True), self.R + 4e-3)
        self.assertEqual(wait_for_count(before), before + 1)

    def bar(self, hide_tqdm):
        import subprocess
        code = ("import sys\n"
                + ("sys.modules['tqdm'] = None\n" if hide_tqdm else "")
                + "from ftmd_client import Client\n"
                f"Client(library={LIBRARY!r}, progress=True).design("
                f"r={self.R + 5e-3}, fe=1, criterion='exact-minmax')\n")
        done = subprocess.run([sys.executable, "-c", code], capture_output=True,
                              timeout=120)
        self.assertEqual(done.returncode, 0, done.stderr)
        return done.stderr.decode()

    def test_true_draws_a_tqdm_bar(self):
        try:
            import tqdm  # noqa: F401
        except ImportError:
            self.skipTest("python3-tqdm is not installed")
        err = self.bar(False)
        self.assertIn("ftmd", err)
        self.assertIn("%|", err)  # tqdm's bar, as the bar_format asks
        self.assertIn("best peak", err)

    def test_true_without_tqdm_draws_a_line(self):
        err = self.bar(True)
        self.assertIn("\rftmd ", err)
        self.assertNotIn("%|", err)
        self.assertIn("best peak", err)


def cancelled_designs():
    """The server's count of design computations stopped (docs/api.md
    "Leaving cancels")."""
    import urllib.request
    with urllib.request.urlopen(URL + "/metrics") as r:
        for line in r.read().decode().splitlines():
            if line.startswith('ftmd_computations_cancelled_total{endpoint="design"}'):
                return float(line.split()[-1])
    return 0.0


def wait_for_count(before):
    """Polls the count until it moves from before, bounded by a deadline."""
    deadline = time.monotonic() + 20
    while cancelled_designs() == before and time.monotonic() < deadline:
        time.sleep(0.05)
    return cancelled_designs()


class Async(unittest.TestCase):
    """ftmd_client.AsyncClient: the same answers as Client on every
    transport, Client's retries, and a cancelled task stops its
    computation on the server."""

    def run_async(self, coroutine):
        import asyncio
        return asyncio.run(coroutine)

    def test_concurrent_requests_same_bytes_as_the_sync_client(self):
        import asyncio
        from ftmd_client import AsyncClient
        requests = [{"r": 0.01 * k, "fe": 1} for k in range(1, 9)]
        want = [Client(binary=CLI).raw("design", r) for r in requests]

        async def gather(**options):
            async with AsyncClient(**options) as client:
                return await asyncio.gather(*(client.raw("design", r) for r in requests))

        for options in (dict(url=URL), dict(library=LIBRARY), dict(binary=CLI)):
            with self.subTest(**options):
                self.assertEqual(self.run_async(gather(**options)), want)

    def test_typed_results_and_refusals(self):
        from ftmd_client import AsyncClient

        async def go():
            async with AsyncClient(URL) as client:
                d = await client.design(r=0.1, fe=1)
                with self.assertRaises(FtmdError) as caught:
                    await client.design(r=-1, fe=1)
                return d, caught.exception
        d, e = self.run_async(go())
        self.assertIsInstance(d, results.Design)
        self.assertAlmostEqual(d.omega_a, 1 / math.sqrt(1.1), places=10)  # Eq 21
        self.assertEqual((e.status, e.field), (422, "/r"))

    def test_503_with_retry_after_is_waited_for_and_a_4xx_is_not(self):
        import ftmd_client.aio as aio
        from ftmd_client import AsyncClient
        waits = []

        async def record(seconds):
            waits.append(seconds)
        saved, aio._sleep = aio._sleep, record
        try:
            want = Client(URL).raw("design", Retries.REQUEST)
            with Stub(["503", "503", "forward"], retry_after=7) as stub:
                got = self.run_async(AsyncClient(stub.url).raw("design", Retries.REQUEST))
            self.assertEqual((got, waits, len(stub.posts)), (want, [7, 7], 3))
            with Stub(["429"], retry_after=1) as stub:
                with self.assertRaises(FtmdError) as caught:
                    self.run_async(AsyncClient(stub.url).raw("design", Retries.REQUEST))
            self.assertEqual((caught.exception.status, len(stub.posts)), (429, 1))
        finally:
            aio._sleep = saved

    def test_a_refused_connection_is_an_ftmd_error_after_its_retries(self):
        import socket
        import ftmd_client.aio as aio
        from ftmd_client import AsyncClient
        waits = []

        async def record(seconds):
            waits.append(seconds)
        with socket.socket() as s:  # a port nobody listens on
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        saved, aio._sleep = aio._sleep, record
        try:
            with self.assertRaises(FtmdError) as caught:
                self.run_async(AsyncClient(f"http://127.0.0.1:{port}", retries=1)
                               .raw("design", Retries.REQUEST))
        finally:
            aio._sleep = saved
        self.assertIsNone(caught.exception.status)
        self.assertIsInstance(caught.exception.__cause__, ConnectionRefusedError)
        self.assertEqual(waits, [0.5])

    def test_a_cancelled_in_process_task_stops_at_its_next_report(self):
        # The computation runs on a thread; after the cancel, the next
        # report stops it: the user's callback is told nothing more, and the
        # thread ends (counted by threading.active_count) long before the
        # design would have (an exact design reports about 160 times).
        import asyncio
        import threading
        from ftmd_client import AsyncClient
        told = []

        async def go():
            loop = asyncio.get_running_loop()
            started = asyncio.Event()

            def report(fraction, best):
                told.append(fraction)
                loop.call_soon_threadsafe(started.set)
            client = AsyncClient(library=LIBRARY, progress=report)
            task = asyncio.create_task(
                client.design(r=Progress.R + 7e-3, fe=1, criterion="exact-minmax"))
            await started.wait()
            task.cancel()
            with self.assertRaises(asyncio.CancelledError):
                await task
            return len(told)
        threads = threading.active_count()
        at_cancel = self.run_async(go())  # asyncio.run joins its threads
        self.assertEqual(threading.active_count(), threads)
        self.assertLessEqual(len(told), at_cancel + 1)
        self.assertLess(len(told), 50)

    def test_a_cancelled_task_stops_the_server_computation(self):
        import asyncio
        from ftmd_client import AsyncClient
        r = Progress.R + 6e-3

        async def go():
            started = asyncio.Event()
            async with AsyncClient(URL, progress=lambda f, b: started.set()) as client:
                task = asyncio.create_task(
                    client.design(r=r, fe=1, criterion="exact-minmax"))
                await started.wait()  # the server reports: it computes
                task.cancel()
                with self.assertRaises(asyncio.CancelledError):
                    await task
        before = cancelled_designs()
        self.run_async(go())
        self.assertEqual(wait_for_count(before), before + 1)


class Version(unittest.TestCase):
    def test_version_is_the_headers(self):
        # The one version: FTMD_VERSION_STRING in core/include/ftmd.h.
        import re
        import ftmd_client
        header = open(os.environ["FTMD_HEADER"]).read()
        want = re.search(r'#define FTMD_VERSION_STRING "([^"]+)"', header).group(1)
        self.assertEqual(ftmd_client.__version__, want)


if __name__ == "__main__":
    tap.main(sys.modules[__name__])
