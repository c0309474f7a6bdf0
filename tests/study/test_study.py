"""Tests of ftmd_client.study against the real CLI ($FTMD) and server
($FTMD_URL), on a Dask LocalCluster of 2 worker processes.  Run by
tests/study/run.sh.

The reference is the serial run: the N designs answered by one `ftmd
batch` process, no Dask (whose answers tests/batch/run.sh ties to the single
CLI's); the design values also against physics.md's closed form.  The
killed worker is killed when its partition has told, through a FIFO, that it
started: no test waits for a time.
"""
import functools
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "python"))
import tap  # noqa: E402  (tests/python/tap.py)
from distributed import Client as Dask  # noqa: E402
from distributed import LocalCluster  # noqa: E402

from ftmd_client import Client, FtmdError, study  # noqa: E402

URL = os.environ["FTMD_URL"]
CLI = os.environ["FTMD"]
LIBRARY = os.environ["FTMD_LIBRARY"]
# FTMD_STUDY_DESIGNS equal-resonance designs (400 by default; .ci/run asks
# 2000 once): half as many mass ratios, undamped and damped primary.
N = int(os.environ.get("FTMD_STUDY_DESIGNS", "400")) // 2 * 2
RATIOS = N // 2
ITEMS = study.grid("design", {"fe": 1},
                   r=[0.01 + 0.49 * k / (RATIOS - 1) for k in range(RATIOS)],
                   xi1=[0.0, 0.02])
CLI_CLIENT = functools.partial(Client, binary=CLI, threads=1)


def setUpModule():
    global SERIAL, CLUSTER, DASK, TMP
    SERIAL = study.run(ITEMS, Client(binary=CLI))
    TMP = tempfile.mkdtemp()
    CLUSTER = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    DASK = Dask(CLUSTER)


def tearDownModule():
    DASK.close()
    CLUSTER.close()


def results_file(name):
    return os.path.join(TMP, name)


def ids_in(path):
    with open(path) as f:
        return [json.loads(line)["id"] for line in f]


class KillFirst:
    """make_client for run_dask: the first partition to start writes its
    worker's pid to the FIFO and waits to be killed; every other partition,
    that one redone among them, computes through the CLI."""

    def __init__(self, fifo, marker):
        self.fifo, self.marker = fifo, marker

    def __call__(self):
        try:
            os.close(os.open(self.marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
        except FileExistsError:
            return CLI_CLIENT()
        with open(self.fifo, "w") as f:
            f.write(f"{os.getpid()}\n")
        threading.Event().wait()  # until the test kills this process


class FailFirst:
    """make_client whose first call raises, as a lost connection would."""

    def __init__(self, marker):
        self.marker = marker

    def __call__(self):
        try:
            os.close(os.open(self.marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
        except FileExistsError:
            return CLI_CLIENT()
        raise FtmdError({"type": "about:blank", "status": None, "detail": "lost"})


class Serial(unittest.TestCase):
    def test_the_reference_is_the_closed_form(self):
        # physics.md section 4, undamped primary: omega_a = 1/sqrt(1+r)
        # (Eq 21), mu = fe sqrt(r/(1+r)) (Eq 22, Errata 3).
        self.assertEqual(len(SERIAL), N)
        for item, answer in zip(ITEMS, SERIAL):
            request = item["request"]
            if request["xi1"] == 0:
                r = request["r"]
                self.assertEqual((answer["id"], answer["status"]), (item["id"], 200))
                self.assertAlmostEqual(answer["body"]["omega_a"], 1 / math.sqrt(1 + r),
                                       places=10)
                self.assertAlmostEqual(answer["body"]["mu"], math.sqrt(r / (1 + r)),
                                       places=10)

    def test_a_stopped_study_resumes_without_redoing_answered_ids(self):
        # Stopped after 60 answers, the 61st cut short while written: the
        # run again sends exactly the other 40 and the file holds each once.
        out = results_file("resume.ndjson")
        study.run(ITEMS[:60], Client(binary=CLI), out=out)
        with open(out, "ab") as f:
            f.write(b'{"id":60,"status":200,"bo')
        sent = []

        class Counting(Client):
            def stream(self, lines):
                lines = list(lines)
                sent.extend(line["id"] for line in lines)
                return super().stream(lines)

        answers = study.run(ITEMS[:100], Counting(binary=CLI), out=out)
        self.assertEqual(sent, list(range(60, 100)))
        self.assertEqual(answers, SERIAL[:100])
        self.assertEqual(ids_in(out), list(range(100)))

    def test_progress_counts_each_answer_from_those_out_holds(self):
        out = results_file("progress.ndjson")
        study.run(ITEMS[:20], Client(binary=CLI), out=out)
        told = []
        study.run(ITEMS[:50], Client(binary=CLI), out=out,
                  progress=lambda answered, total: told.append((answered, total)))
        self.assertEqual(told, [(k, 50) for k in range(21, 51)])

    def test_a_finished_study_sends_nothing(self):
        out = results_file("finished.ndjson")
        study.run(ITEMS[:5], Client(binary=CLI), out=out)
        self.assertEqual(study.run(ITEMS[:5], Client(binary="/nonexistent"), out=out),
                         SERIAL[:5])

    def test_ids_must_be_unique(self):
        with self.assertRaises(ValueError):
            study.run([ITEMS[0], ITEMS[0]], Client(binary=CLI))


class OnDask(unittest.TestCase):
    def test_killed_worker_partition_redone_results_identical(self):
        out, fifo = results_file("dask.ndjson"), results_file("fifo")
        os.mkfifo(fifo)
        outcome = {}

        def run():
            try:
                outcome["answers"] = study.run_dask(
                    ITEMS, DASK, KillFirst(fifo, results_file("killed")),
                    out=out, partitions=8)
            except BaseException as e:  # noqa: BLE001 - reported below
                outcome["error"] = e
            finally:  # a study that ended before any partition told: unblock
                try:
                    os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
                except OSError:
                    pass

        thread = threading.Thread(target=run)
        thread.start()
        with open(fifo) as f:
            pid = f.readline().strip()
        self.assertTrue(pid, f"no partition started: {outcome.get('error')!r}")
        worker_pids = set(DASK.run(os.getpid).values())
        os.kill(int(pid), signal.SIGKILL)
        thread.join()
        self.assertIn(int(pid), worker_pids)  # a worker process was killed
        self.assertNotIn("error", outcome)
        self.assertEqual(outcome["answers"], SERIAL)
        self.assertEqual(sorted(ids_in(out)), list(range(N)))  # each once

    def test_a_failed_partition_is_sent_again(self):
        answers = study.run_dask(ITEMS[:40], DASK, FailFirst(results_file("failed")),
                                 partitions=4, retries=1)
        self.assertEqual(answers, SERIAL[:40])

    def test_out_of_retries_the_error_is_raised_after_the_other_partitions(self):
        out = results_file("raised.ndjson")
        with self.assertRaises(FtmdError):
            study.run_dask(ITEMS[:40], DASK, FailFirst(results_file("raised")),
                           out=out, partitions=4, retries=0)
        self.assertEqual(len(ids_in(out)), 30)  # 3 of 4 partitions of 10
        # ... and the run again answers the last 10 only.
        self.assertEqual(study.run_dask(ITEMS[:40], DASK, CLI_CLIENT, out=out), SERIAL[:40])
        self.assertEqual(sorted(ids_in(out)), list(range(40)))

    def test_resume_on_dask(self):
        out = results_file("dask-resume.ndjson")
        with open(out, "w") as f:
            for answer in SERIAL[:N - 100]:
                f.write(json.dumps(answer) + "\n")
        self.assertEqual(study.run_dask(ITEMS, DASK, CLI_CLIENT, out=out), SERIAL)
        self.assertEqual(sorted(ids_in(out)), list(range(N)))
        # A study already complete is answered from its file alone.
        self.assertEqual(study.run_dask(ITEMS, DASK, CLI_CLIENT, out=out), SERIAL)

    def test_workers_in_process_through_the_library(self):
        # Each worker loads libftmd-api.so (api/call.h): the CLI's answers.
        answers = study.run_dask(ITEMS[:40], DASK,
                                 functools.partial(Client, library=LIBRARY, threads=1))
        self.assertEqual(answers, SERIAL[:40])

    def test_workers_against_the_service(self):
        # The server answers in order, echoing the ids: the answers are the
        # CLI's.
        answers = study.run_dask(ITEMS[:40], DASK, functools.partial(Client, URL))
        self.assertEqual(answers, SERIAL[:40])


class CliResume(unittest.TestCase):
    """`ftmd batch --resume OUT` (cli/resume.h): stopped by SIGKILL after 60
    answers, run again on the whole input, it answers exactly the other
    ids, appending them; OUT then holds every id once, the serial answers."""

    def lines(self, items):
        return b"".join(json.dumps(i).encode() + b"\n" for i in items)

    def count_lines(self, path):
        try:
            with open(path, "rb") as f:
                return f.read().count(b"\n")
        except FileNotFoundError:  # not yet created
            return 0

    def stopped_after(self, out, n):
        """ftmd batch --resume out given the first n items on a pipe that
        stays open, killed once out holds their n answers."""
        process = subprocess.Popen([CLI, "batch", "--threads", "1", "--resume", out],
                                   stdin=subprocess.PIPE)
        process.stdin.write(self.lines(ITEMS[:n]))
        process.stdin.flush()
        deadline = time.monotonic() + 60
        while self.count_lines(out) < n and time.monotonic() < deadline:
            time.sleep(0.01)  # polling the file, bounded by the deadline
        process.kill()
        process.wait()
        process.stdin.close()
        self.assertEqual(self.count_lines(out), n)

    def test_a_stopped_cli_study_resumes_without_redoing_answered_ids(self):
        out = results_file("cli-resume.ndjson")
        self.stopped_after(out, 60)
        # Id 5's answer replaced by a marker: it must survive, unanswered
        # again; and a line cut short by the stop, dropped.
        with open(out) as f:
            kept = [line for line in f if json.loads(line)["id"] != 5]
        marker = json.dumps({"id": 5, "status": 200, "body": {"marker": True}}) + "\n"
        with open(out, "w") as f:
            f.writelines(kept + [marker, '{"id":60,"status":200,"bo'])
        source = results_file("cli-resume.in")
        with open(source, "wb") as f:
            f.write(self.lines(ITEMS))
        done = subprocess.run([CLI, "batch", "--resume", out, source], capture_output=True)
        self.assertEqual((done.returncode, done.stdout), (0, b""))
        with open(out) as f:
            answers = [json.loads(line) for line in f]
        self.assertEqual([a["id"] for a in answers[60:]], list(range(60, N)))
        self.assertEqual(sorted(a["id"] for a in answers), list(range(N)))
        self.assertEqual(answers[59], json.loads(marker))
        by_id = {a["id"]: a for a in answers}
        self.assertEqual([by_id[k] for k in range(N) if k != 5],
                         [a for a in SERIAL if a["id"] != 5])
        # The file is a study's results file too: nothing left to send.
        self.assertEqual(len(study.run(ITEMS, Client(binary="/nonexistent"), out=out)), N)

    def test_a_503_line_is_no_answer(self):
        out = results_file("cli-busy.ndjson")
        with open(out, "w") as f:
            f.write(json.dumps({"id": 0, "status": 503, "body": {}}) + "\n")
        done = subprocess.run([CLI, "batch", "--resume", out], input=self.lines(ITEMS[:2]))
        self.assertEqual(done.returncode, 0)
        self.assertEqual(ids_in(out), [0, 0, 1])

    def test_a_file_that_is_not_answers_is_refused(self):
        out = results_file("cli-bad.ndjson")
        with open(out, "w") as f:
            f.write("not an answer\n")
        done = subprocess.run([CLI, "batch", "--resume", out], input=self.lines(ITEMS[:2]),
                              capture_output=True)
        self.assertEqual(done.returncode, 2)
        self.assertIn(b"is not an answer line", done.stderr)
        with open(out) as f:
            self.assertEqual(f.read(), "not an answer\n")  # left as it was


class Building(unittest.TestCase):
    def test_grid_order_ids_and_nested_members(self):
        items = study.grid("response", {"omega": [1.0]},
                           **{"system.r": [0.1, 0.2], "system.mu": [0.1, 0.3, 0.5]})
        self.assertEqual([i["id"] for i in items], list(range(6)))
        self.assertEqual(items[1]["request"], {"omega": [1.0], "system": {"r": 0.1, "mu": 0.3}})
        self.assertEqual(items[5]["request"]["system"], {"r": 0.2, "mu": 0.5})

    def test_frame(self):
        table = study.frame(SERIAL[:4])
        self.assertEqual(list(table["id"]), [0, 1, 2, 3])
        self.assertEqual(list(table["omega_a"]), [a["body"]["omega_a"] for a in SERIAL[:4]])
        self.assertEqual(list(table["peak.y1"]), [a["body"]["peak"]["y1"] for a in SERIAL[:4]])


if __name__ == "__main__":
    tap.main(sys.modules[__name__])
