"""Ctrl-C during a run: KeyboardInterrupt reaches the caller after the solver has returned, and
the output folder holds a valid, finalised MCAP file whose summary says the run is incomplete.

Two ways in: a progress callback that raises KeyboardInterrupt (what a Ctrl-C inside the
callback looks like), and a real SIGINT sent to the process while the solver runs with the GIL
released (Python's handler only sets a flag; the observer's ``py.check_signals()`` raises it).
"""

from __future__ import annotations

import os
import signal
import threading
from pathlib import Path

import pytest

import cleft


def _assert_incomplete_run(folder):
    path = folder / "shear.mcap"
    assert path.is_file(), sorted(p.name for p in folder.iterdir())
    assert not (folder / "shear.mcap.partial").exists()
    run = cleft.read_run(path)  # a valid MCAP: summary section and footer present
    assert run.summary["complete"] == "false"
    assert run.summary["reason"] == "interrupted"
    assert run.complete is False
    assert run.summary["n_triangles"] == str(len(run.triangles))
    return run


def test_keyboard_interrupt_from_callback_leaves_incomplete_mcap(tmp_path):
    seen = []

    def ctrl_c(d):
        seen.append(d)
        # halfway through the hold step: several frames are already on file
        if d["step"] == "hold" and d["fraction"] >= 0.5:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        cleft.shear(triangles=200, method="explicit", out=tmp_path, progress=ctrl_c)
    run = _assert_incomplete_run(tmp_path)
    assert run.n_frames > 0
    # the recorded frames stop where the run was interrupted (hold ends at t = 5 s)
    assert 2.5 < run.times[-1] < 5.0
    # no force history for an incomplete run (it is written only for a finished one)
    assert not (tmp_path / "force_history.csv").exists()
    assert seen[-1]["step"] == "hold" and seen[-1]["event"] == "progress"


def test_sigint_while_solving_raises_keyboard_interrupt(tmp_path):
    # a run of a second or more (2 000 triangles explicit); SIGINT arrives while it steps: the
    # timer starts at the solver's first progress report, not at a fixed time from the call.
    timers = []

    def arm(d):
        if not timers and d["event"] == "progress":
            t = threading.Timer(0.05, os.kill, (os.getpid(), signal.SIGINT))
            timers.append(t)
            t.start()

    # Python's own Ctrl-C handler, whatever the test process inherited: a process started in
    # the background by a non-interactive shell begins with SIGINT ignored, and Python then
    # installs no handler (seen in a CI-like run under `nohup … &`)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt):
            cleft.shear(triangles=2000, method="explicit", out=tmp_path, progress=arm)
    finally:
        for t in timers:
            t.cancel()
        signal.signal(signal.SIGINT, previous)
    assert timers, "the solver reported no progress"
    _assert_incomplete_run(tmp_path)


def test_finished_run_is_complete(tmp_path):
    r = cleft.shear(triangles=200, out=tmp_path)
    run = cleft.read_run(tmp_path / "shear.mcap")
    assert run.complete and run.summary["complete"] == "true"
    assert float(run.summary["sigma1_mid_MPa"]) == pytest.approx(r.summary["sigma1_mid_MPa"], rel=1e-12)
    assert {p.name for p in r.files} == {"shear.mcap", "shear.pvd", "force_history.csv"}
    rows = (tmp_path / "force_history.csv").read_text().splitlines()
    assert rows[0].startswith("time_s,displacement_m,shear_force_N")
    assert len(rows) - 1 == len(r.history["time"])


DESIGN = Path(__file__).resolve().parents[3] / "data" / "designs" / "test-48.toml"


def test_keyboard_interrupt_during_inflation(tmp_path):
    def ctrl_c(d):
        if d["step"] == "gradient and gravity":
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        cleft.inflate(DESIGN, resolution="12x2", out=tmp_path, progress=ctrl_c)
    run = cleft.read_run(tmp_path / "inflate.mcap")
    assert run.summary["complete"] == "false" and run.summary["reason"] == "interrupted"
    assert run.summary["step.uniform pressure"].endswith("converged true")
    # the replicated hull is written only for a finished run
    assert not (tmp_path / "hull.mcap").exists()


def test_finished_inflation_files(tmp_path):
    r = cleft.inflate(DESIGN, resolution="12x2", out=tmp_path)
    assert {p.name for p in r.files} == {"inflate.mcap", "inflate.pvd", "hull.mcap", "hull.pvd"}
    run = cleft.read_run(tmp_path / "inflate.mcap")
    assert run.complete
    assert float(run.summary["volume_m3"]) == r.summary["volume_m3"]
    hull = cleft.read_run(tmp_path / "hull.mcap")
    assert hull.complete and len(hull.triangles) == r.summary["n_triangles"]
    assert abs(hull.positions[-1] - r.positions).max() == 0.0


def test_keyboard_interrupt_during_clefting_test(tmp_path):
    # Ctrl-C once the cleft is being seeded (the recorder is on the hull from there)
    def ctrl_c(d):
        if d["step"] == "seed cleft" and d["event"] == "progress" and d["iteration"] > 0:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        cleft.cleft_test(DESIGN, resolution="8x2", out=tmp_path, progress=ctrl_c)
    run = cleft.read_run(tmp_path / "cleft-test.mcap")
    assert run.summary["complete"] == "false" and run.summary["reason"] == "interrupted"
    assert not (tmp_path / "summary.json").exists()
