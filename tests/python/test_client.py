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
import unittest

if os.environ.get("FTMD_TEST_NO_NUMPY") == "1":
    sys.modules["numpy"] = None  # "import numpy" now raises ImportError

from ftmd_client import Client, FtmdError  # noqa: E402

URL = os.environ["FTMD_URL"]
CLI = os.environ["FTMD"]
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
            self.assertAlmostEqual(d["omega_a"], 1 / math.sqrt(1 + r), places=10)
            self.assertAlmostEqual(d["mu"], fe * math.sqrt(r / (1 + r)), places=10)
            self.assertEqual(d["criterion"], "equal-resonance")

    def test_undamped_inverse_design_is_the_closed_form(self):
        # physics.md section 5: r = fe^2 / (Ya (Ya - 2 fe)) (Eq 24).
        fe, ya = 1.0, 5.0
        d = self.http.inverse_design(fe=fe, ya=ya)
        self.assertAlmostEqual(d["r"], fe**2 / (ya * (ya - 2 * fe)), places=10)

    def test_stuck_response_is_the_single_mass_formula(self):
        # A friction too large to slip: both masses move as one,
        # y1 = fe / |1 - (1+r) w^2| when xi1 = 0 (physics.md section 2).
        system = {"r": 0.1, "omega_a": 1, "mu": 1000, "fe": 1}
        a = self.cli.response(system=system, omega=[0.5, 0.7])
        for w, y1 in zip([0.5, 0.7], a["y1"]):
            self.assertAlmostEqual(y1, 1 / abs(1 - 1.1 * w * w), places=9)
        self.assertEqual(a["regime"], ["stick", "stick"])

    def test_unset_keywords_are_not_sent(self):
        # xi2 is refused with equal-resonance (docs/api.md): a client that
        # sent its defaults would be refused here.
        self.assertEqual(self.http.design(r=0.1, fe=1, xi1=0.01)["criterion"],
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
        self.assertIsInstance(a["y1"], numpy.ndarray)
        self.assertEqual(a["y1"].shape, (11,))
        # The inputs' own grid comes back: linspace's points, in order.
        numpy.testing.assert_allclose(a["omega"], numpy.linspace(0.5, 1.5, 11),
                                      rtol=1e-11)
        self.assertIsInstance(a["regime"], list)  # strings stay a list

    def test_null_is_unbounded_and_becomes_inf(self):
        # docs/api.md: mu_limit is null (unbounded) at the stuck resonance
        # 1/sqrt(1+r) when xi1 = 0; r = 3 puts it at 0.5, exact in binary.
        import numpy
        system = {"r": 3, "omega_a": 1, "fe": 1}
        a = Client(binary=CLI, arrays="numpy").limit_friction(
            system=system, omega=[0.25, 0.5])
        self.assertTrue(numpy.isfinite(a["mu_limit"][0]))
        self.assertEqual(a["mu_limit"][1], numpy.inf)


@unittest.skipIf(NUMPY, "numpy importable")
class PlainLists(unittest.TestCase):
    def test_default_is_lists_without_numpy(self):
        a = Client(URL).response(system=SYSTEM, omega=[0.9, 1.1])
        self.assertIsInstance(a["y1"], list)
        with self.assertRaises(ValueError):
            Client(URL, arrays="numpy")


class Result(unittest.TextTestResult):
    """One "ok - NAME" line per test, as the shell suites print."""

    def addSuccess(self, test):
        super().addSuccess(test)
        print(f"ok - {test.id()}", flush=True)

    def addSkip(self, test, reason):
        super().addSkip(test, reason)
        print(f"ok - {test.id()} # skip {reason}", flush=True)

    def addFailure(self, test, err):
        super().addFailure(test, err)
        print(f"not ok - {test.id()}", flush=True)

    def addError(self, test, err):
        super().addError(test, err)
        print(f"not ok - {test.id()}", flush=True)

    def addSubTest(self, test, subtest, err):
        super().addSubTest(test, subtest, err)
        if err is not None:
            print(f"not ok - {subtest.id()}", flush=True)


if __name__ == "__main__":
    suite = unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])
    outcome = unittest.TextTestRunner(resultclass=Result, verbosity=0,
                                      stream=sys.stderr).run(suite)
    bad = len(outcome.failures) + len(outcome.errors)
    print(f"{outcome.testsRun - bad} passed, {bad} failed")
    sys.exit(0 if outcome.wasSuccessful() else 1)
