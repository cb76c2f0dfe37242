# SPDX-License-Identifier: BSD-3-Clause
"""sweep against finger_sweep: the same rows to the byte without a client,
on a 2-process Dask LocalCluster and with one of its workers killed."""

import os
import signal
import subprocess
import threading
import time

import pytest

import fingersmc
from fingersmc import _options, _sweep

from conftest import require

# 200 short runs (the fault inside the window): the whole sweep's cost stays
# a few CPU seconds.
SWEEP = {"runs": 200, "seed": 7, "duration": 0.25, "fault_time": "0.1,0.2"}
CHUNK = 5  # 40 tasks: some finish before the killed worker goes


def sweep_cli(finger_sweep, tmp_path, options, name="cli.csv"):
    out = tmp_path / name
    options = dict({"threads": 2}, **options)
    args = _options.command_line("test", fingersmc._core.sweep_option_infos(), (), options)
    p = subprocess.run([str(finger_sweep), "--quiet", "--out", str(out), *args],
                       capture_output=True, text=True, timeout=300)
    return p, out


@pytest.fixture(scope="module")
def expected(finger_sweep, tmp_path_factory):
    """finger_sweep's file of SWEEP."""
    p, out = sweep_cli(finger_sweep, tmp_path_factory.mktemp("sweep"), SWEEP)
    assert p.returncode == 0, p.stderr
    return out.read_text()


def test_sweep_equals_finger_sweep(expected, tmp_path):
    result = fingersmc.sweep(threads=2, out=tmp_path / "py.csv", **SWEEP)
    assert (tmp_path / "py.csv").read_text() == expected
    assert result.csv_text() == expected
    assert len(result) == 200 and result.columns == tuple(expected.split("\n", 1)[0].split(","))
    assert list(result["run"]) == list(range(200))
    assert result["max_error_deg_2"].dtype.kind == "f" and set(result["status"]) == {"ok"}
    frame = result.to_pandas() if _has("pandas") else None
    if frame is not None:
        assert list(frame["run"]) == list(range(200))


def _has(module):
    try:
        require(module)
        return True
    except pytest.skip.Exception:
        return False


def head(expected, runs):
    """The file of the sweep's first `runs` runs (run i depends only on the seed and i)."""
    return "".join(line + "\n" for line in expected.splitlines()[: runs + 1])


def test_halves_concatenated_equal_the_whole(expected):
    halves = [fingersmc.sweep(threads=2, **dict(SWEEP, runs=40, first_run=k)) for k in (0, 40)]
    assert halves[0].lines + halves[1].lines == head(expected, 80).splitlines()[1:]


def test_checked_refuses_missing_or_repeated_runs():
    rows = [f"{i},x" for i in range(6)]
    assert _sweep.checked([(3, rows[3:]), (0, rows[:3])], 0, 6) == rows
    with pytest.raises(RuntimeError, match=r"missing \[2\]"):
        _sweep.checked([(0, rows[:2]), (3, rows[3:])], 0, 6)
    with pytest.raises(RuntimeError, match=r"more than once \[2\]"):
        _sweep.checked([(0, rows[:3]), (2, rows[2:])], 0, 6)


@pytest.mark.parametrize(
    "options",
    [{"runs": "abc"}, {"seed": -1}, {"model_error": 1.5}, {"fault_mu": "2,1"}, {"bounds": [1, 2]},
     {"controller": "lqr"}, {"threads": 0}, {"runs": 2, "rtol": 2}],
    ids=lambda o: ",".join(o),
)
def test_bad_value_message_equals_finger_sweep(options, finger_sweep, tmp_path):
    options = dict({"duration": 0.01, "runs": 1}, **options)
    p, out = sweep_cli(finger_sweep, tmp_path, options)
    assert p.returncode == 2 and not out.exists(), p.stderr
    with pytest.raises(ValueError) as e:
        fingersmc.sweep(**options)
    assert p.stderr == f"finger_sweep: {e.value}\n"


def test_sweep_keywords():
    with pytest.raises(TypeError, match="does not take 'shard'"):
        fingersmc.sweep(shard="1/2")
    with pytest.raises(TypeError, match="unexpected keyword argument 'fault_mus'"):
        fingersmc.sweep(fault_mus=1)
    assert "\n    fault_mu (NM|MIN,MAX): " in fingersmc.sweep.__doc__


@pytest.fixture(scope="module")
def client():
    distributed = require("distributed")
    with distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1, host="127.0.0.1",
                                  dashboard_address=None, worker_dashboard_address=None) as cluster:
        with distributed.Client(cluster, timeout="60s") as c:
            c.wait_for_workers(2, timeout=60)
            yield c


def test_dask_sweep_equals_finger_sweep(client, expected):
    assert all(addr.startswith("tcp://127.0.0.1:") for addr in client.nthreads())
    assert fingersmc.sweep(client=client, **SWEEP).csv_text() == expected
    # Another chunking (the last chunk shorter) over fewer runs.
    assert fingersmc.sweep(client=client, chunk_size=7, **dict(SWEEP, runs=50)).csv_text() == head(expected, 50)


def _finished_chunks(dask_scheduler=None):
    return sum(1 for ts in dask_scheduler.tasks.values()
               if str(ts.key).startswith("fingersmc-sweep-") and ts.state == "memory")


def test_dask_sweep_survives_a_killed_worker(client, expected):
    client.wait_for_workers(2, timeout=60)
    pids = client.run(os.getpid)
    result, failure = {}, {}

    def run():
        try:
            result["sweep"] = fingersmc.sweep(client=client, chunk_size=CHUNK, **SWEEP)
        except BaseException as e:  # noqa: BLE001 (reported by the assertion below)
            failure["error"] = e

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 120
    done = 0
    while time.monotonic() < deadline and done < 3:
        time.sleep(0.05)
        done = client.run_on_scheduler(_finished_chunks)
    victim = sorted(pids)[0]
    os.kill(pids[victim], signal.SIGKILL)
    thread.join(timeout=240)
    assert not thread.is_alive(), "the sweep did not end after the worker was killed"
    assert not failure, failure
    assert 3 <= done < 200 // CHUNK, f"killed after {done} of {200 // CHUNK} chunks"
    assert result["sweep"].csv_text() == expected
    # The worker was really lost (its nanny started a new process).
    client.wait_for_workers(2, timeout=60)
    assert pids[victim] not in client.run(os.getpid).values()
