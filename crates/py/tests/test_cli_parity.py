"""The same scenario through the CLI (``cleft shear|inflate|cleft-test ... --json``) and through
Python (``cleft.shear/inflate/cleft_test(...).summary``) gives identical summaries: the same
keys and the same values, bit for bit, except the wall-clock timings ``wall_s``. The summaries
are built by the core (``ShearResult::summary``, ``Inflation::summary_json``, the serialised
``CleftTestSummary``); the
solver is deterministic (the same bits for any thread count and build profile), so any difference
is a difference in what the two doors run.

The binary is ``$CLEFT_BIN`` (``scripts/test-all`` sets it), default ``target/release/cleft``;
it is built with ``cargo build --release -p cleft-cli`` if missing.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

import cleft

ROOT = Path(__file__).resolve().parents[3]
# wall-clock timings: the run time, and the element and contact stages' own time per step
TIMINGS = {"wall_s", "element_force_s", "time_s", "broad_s"}


@pytest.fixture(scope="module")
def cli() -> Path:
    exe = Path(os.environ.get("CLEFT_BIN", ROOT / "target" / "release" / "cleft"))
    if not exe.is_file():
        subprocess.run(
            ["cargo", "build", "--release", "-p", "cleft-cli"], cwd=ROOT, check=True
        )
    assert exe.is_file(), f"{exe} was not built"
    return exe


def cli_summary(exe: Path, args: list[str], cwd: Path, command: str = "shear") -> dict:
    p = subprocess.run(
        [str(exe), command, *args, "--json"], cwd=cwd, capture_output=True, text=True
    )
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def without_timings(v):
    """The value with every timing of ``TIMINGS`` removed, at any depth (per-step tables have them
    too)."""
    if isinstance(v, dict):
        return {k: without_timings(x) for k, x in v.items() if k not in TIMINGS}
    if isinstance(v, list):
        return [without_timings(x) for x in v]
    return v


def assert_identical(a: dict, b: dict) -> None:
    assert set(a) == set(b), f"keys differ: {set(a) ^ set(b)}"
    a, b = without_timings(a), without_timings(b)
    for k in sorted(a):
        assert a[k] == b[k], f"{k}: CLI {a[k]!r} vs Python {b[k]!r}"


@pytest.mark.parametrize(
    "args, kwargs",
    [
        (
            ["--material", "isotropic", "--method", "quasi-static", "--triangles", "600"],
            dict(material="isotropic", method="quasi-static", triangles=600),
        ),
        (
            ["--material", "isotropic", "--method", "explicit", "--triangles", "200"],
            dict(material="isotropic", method="explicit", triangles=200),
        ),
        (
            ["--material", "sf420", "--test", "b", "--increments", "1",
             "--method", "quasi-static", "--triangles", "64"],
            dict(material="sf420", test="b", increments=1, method="quasi-static", triangles=64),
        ),
    ],
    ids=["isotropic-quasi-static", "isotropic-explicit", "sf420-b-1"],
)
def test_cli_and_python_give_identical_summaries(cli, args, kwargs, tmp_path):
    # run the CLI from the repository root, where it finds data/sf420_shear_tests.csv
    a = cli_summary(cli, args, ROOT)
    b = cleft.shear(**kwargs).summary
    assert_identical(a, b)
    # and the values are the physics, not just equal: the isotropic σ1 is the tension-field one
    if kwargs["material"] == "isotropic":
        assert b["sigma1_mid_MPa"] == pytest.approx(41.855, rel=5e-3)


def test_defaults_are_the_same(cli, tmp_path):
    # no method/increments/test flags: both doors must choose the same defaults
    a = cli_summary(cli, ["--triangles", "200"], ROOT)
    b = cleft.shear(triangles=200).summary
    assert_identical(a, b)


@pytest.mark.parametrize(
    "args, kwargs",
    [
        (["--resolution", "12x2"], dict(resolution="12x2")),
        (
            ["--resolution", "8x2", "--dp-bottom", "15", "--gradient", "0.3", "--gravity", "0",
             "--hold", "1"],
            dict(resolution="8x2", dp_bottom=15.0, gradient=0.3, gravity=0.0, hold=1),
        ),
        (["--resolution", "8x2", "--contact", "on"], dict(resolution="8x2", contact=True)),
    ],
    ids=["test-48-sector", "test-48-overrides-hold", "test-48-contact-on"],
)
def test_inflate_cli_and_python_give_identical_summaries(cli, args, kwargs):
    design = ROOT / "data" / "designs" / "test-48.toml"
    a = cli_summary(cli, [str(design), *args], ROOT, command="inflate")
    b = cleft.inflate(design, **kwargs).summary
    assert_identical(a, b)
    assert b["converged"] and b["volume_m3"] > 0
    assert b["contact"] == kwargs.get("contact", False) and b["intersections"] == 0


def test_cleft_test_cli_and_python_give_identical_summaries(cli, test48_cleft):
    # the Python run is the shared 12x2 test-48 clefting test of conftest.py
    help_ = subprocess.run([str(cli), "cleft-test", "--help"], capture_output=True, text=True)
    if help_.returncode != 0:
        pytest.skip(f"{cli} has no `cleft-test` command (rebuild it: cargo build --release -p cleft-cli)")
    design = ROOT / "data" / "designs" / "test-48.toml"
    a = cli_summary(cli, [str(design), "--resolution", "12x2"], ROOT, command="cleft-test")
    b = test48_cleft[0].summary
    assert_identical(a, b)
    assert b["converged"] and b["clefted"] == (b["CF6"] > 0.8)


def test_cleft_test_with_fire_cli_and_python_give_identical_summaries(cli, test48_fire_cleft):
    # `--relaxation fire` and `relaxation="fire"` run the same test (shared run: conftest.py)
    design = ROOT / "data" / "designs" / "test-48.toml"
    a = cli_summary(
        cli, [str(design), "--resolution", "12x2", "--relaxation", "fire"], ROOT,
        command="cleft-test",
    )
    b = test48_fire_cleft.summary
    assert_identical(a, b)
    assert b["relaxation"] == "fire" and b["converged"]
