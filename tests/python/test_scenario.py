# SPDX-License-Identifier: BSD-3-Clause
"""run_scenario against finger_sim: the same bytes, the same messages."""

import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import fingersmc
from fingersmc import _options

from conftest import require

# Settings whose trace files must equal finger_sim's byte for byte.
SETTINGS = [{}, {"controller": "pid"}, {"fault_mu": 2e-3, "integrator": "erk"},
            {"integrator": "etd", "etd_steps": 4}]


def cli_args(options):
    """finger_sim's arguments for run_scenario's keywords."""
    return _options.command_line("test", fingersmc._core.sim_option_infos(), (), options)


def run_cli(finger_sim, args, tmp_path):
    out = tmp_path / "cli.csv"
    p = subprocess.run([str(finger_sim), "--quiet", "--out", str(out), *args], capture_output=True, text=True)
    return p, out


@pytest.mark.parametrize("options", SETTINGS, ids=["default", "pid", "fault_erk", "etd_4_steps"])
def test_trace_file_equals_finger_sim(options, finger_sim, tmp_path):
    p, cli_file = run_cli(finger_sim, cli_args(options), tmp_path)
    assert p.returncode == 0, p.stderr
    trace = fingersmc.run_scenario(**options)
    py_file = tmp_path / "py.csv"
    trace.to_csv(py_file)
    assert py_file.read_bytes() == cli_file.read_bytes()
    assert len(trace) == len(cli_file.read_text().splitlines()) - 1


def test_trace_api():
    trace = fingersmc.run_scenario(duration=0.05, fault_time=0.02)
    assert trace.columns == tuple(fingersmc._core.TRACE_HEADER.split(","))
    assert len(trace) == 51
    t = trace["t"]
    assert t.dtype == np.float64 and t.shape == (51,) and t[1] == 0.001
    assert trace.rows.shape == (51, 28)
    assert trace.max_error_deg.shape == (3,) and trace.summary["fault_from_s"] == 0.02
    assert trace.solver["samples"] == 50
    assert "theta_1" in trace and list(trace)[0] == "t"
    with pytest.raises(KeyError, match="not a trace column"):
        trace["theta_4"]
    with pytest.raises(ValueError):
        trace["t"][0] = 1.0  # read-only: to_csv writes the run as computed
    pd = require("pandas")
    frame = trace.to_pandas()
    assert isinstance(frame, pd.DataFrame) and list(frame.columns) == list(trace.columns)
    assert np.array_equal(frame["theta_2"].to_numpy(), trace["theta_2"])


def test_array_and_sequence_values_equal_text():
    a = fingersmc.run_scenario(duration=0.02, gamma=np.array([300.0, 400.0, 500.0]), gravity=(0, -9.81))
    b = fingersmc.run_scenario(duration=0.02, gamma="300,400,500", gravity="0,-9.81")
    assert np.array_equal(a.rows, b.rows)


def bad_values(info):
    """A value of each kind the option's parser must refuse."""
    if info["choices"]:
        return ["no-such-name"]
    if info["is_path"]:
        return ["/nonexistent/ref.csv"]
    values = ["abc"]
    if info["domain"].startswith((">", "0..")) or ".." in info["domain"]:
        values.append("-1")
    if "," in info["metavar"]:
        values.append("1,2,3,4,5")
    return values


def option_cases():
    from fingersmc import _scenario

    for info in _options.usable(fingersmc._core.sim_option_infos(), _scenario.EXCLUDED):
        if info["switch"]:
            continue
        for value in bad_values(info):
            yield pytest.param(info["key"], value, id=f"{info['key']}={value}")


@pytest.mark.parametrize("key,value", list(option_cases()))
def test_bad_value_message_equals_finger_sim(key, value, finger_sim, tmp_path):
    p, _ = run_cli(finger_sim, [f"--{key}={value}"], tmp_path)
    assert p.returncode == 2, p.stderr
    with pytest.raises(ValueError) as e:
        fingersmc.run_scenario(**{_options.keyword(key): value})
    assert p.stderr == f"finger_sim: {e.value}\n"
    assert "\n" not in str(e.value)


def test_every_option_is_a_keyword():
    from fingersmc import _scenario

    doc = fingersmc.run_scenario.__doc__
    for info in fingersmc._core.sim_option_infos():
        if info["key"] in _scenario.EXCLUDED or info["key"].startswith("pil"):
            assert f"\n    {_options.keyword(info['key'])} " not in doc
        else:
            assert f"\n    {_options.keyword(info['key'])} " in doc, info["key"]
    assert "Default: 0.001 (1 kHz, spec 7)" in doc


def test_keyword_errors():
    with pytest.raises(TypeError, match="unexpected keyword argument 'no_such'"):
        fingersmc.run_scenario(no_such=1)
    with pytest.raises(TypeError, match="does not take 'out'"):
        fingersmc.run_scenario(out="x.csv")
    with pytest.raises(ValueError, match=r"^--no-fault: expected True or False"):
        fingersmc.run_scenario(no_fault="yes")
    with pytest.raises(ValueError, match=r"^--dt: "):
        fingersmc.run_scenario(dt=-1.0)


def test_malformed_reference_names_file_line_field(finger_sim, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t_s,mcp_deg,pip_deg,dip_deg\n0,1,2,3\n0.1,1,x,3\n")
    p, _ = run_cli(finger_sim, [f"--reference={bad}"], tmp_path)
    assert p.returncode == 2
    with pytest.raises(ValueError) as e:
        fingersmc.run_scenario(reference=bad)
    assert p.stderr == f"finger_sim: {e.value}\n"
    assert str(e.value).startswith(f"{bad}:3: ") and "pip_deg" in str(e.value)


def test_failed_run_raises_simulation_error(finger_sim, tmp_path):
    # Without the equivalent-control filter the paper SMC's loop diverges.
    p, out = run_cli(finger_sim, ["--filter-tau=0"], tmp_path)
    assert p.returncode == 1 and not out.exists()
    with pytest.raises(fingersmc.SimulationError) as e:
        fingersmc.run_scenario(filter_tau=0)
    assert isinstance(e.value, RuntimeError)
    assert p.stderr == f"finger_sim: simulation failed: {e.value}\n"
    assert "diverged" in str(e.value)


def test_unwritable_trace_raises_oserror(tmp_path):
    trace = fingersmc.run_scenario(duration=0.01)
    with pytest.raises(OSError):
        trace.to_csv(tmp_path / "no" / "such" / "dir" / "t.csv")


def test_runs_release_the_gil():
    """A Python thread keeps counting while a run is in C++ (the call itself,
    without run_scenario's Python around it), at a good part of the rate it
    counts while the main thread sleeps."""
    count = [0]
    stop = threading.Event()

    def counter():
        while not stop.is_set():
            count[0] += 1

    def counted(f):
        before, start = count[0], time.perf_counter()
        f()
        return count[0] - before, time.perf_counter() - start

    old = sys.getswitchinterval()
    sys.setswitchinterval(1e-4)
    thread = threading.Thread(target=counter)
    thread.start()
    try:
        during, elapsed = counted(lambda: fingersmc._core.run_scenario_args(["--dt=0.0002"]))
        idle, idle_s = counted(lambda: time.sleep(elapsed))
    finally:
        stop.set()
        thread.join()
        sys.setswitchinterval(old)
    # With the GIL held the counter stands still for the whole run (one
    # switch interval at most); released, it counts all along.
    rate, idle_rate = during / elapsed, idle / idle_s
    assert rate > 0.25 * idle_rate, f"{rate:.3g} counts/s during the run, {idle_rate:.3g} while sleeping"


def test_example_fig8(source_dir, tmp_path):
    require("matplotlib")
    out = tmp_path / "fig8.png"
    p = subprocess.run(
        [sys.executable, str(source_dir / "docs" / "examples" / "fig8.py"), "--out", str(out)],
        capture_output=True, text=True, cwd=tmp_path, timeout=120,
    )
    assert p.returncode == 0, p.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10000
    assert "max tracking error" in p.stdout
