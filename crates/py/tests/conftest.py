"""Shared fixtures of the Python tests."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
DESIGNS = ROOT / "data" / "designs"


@pytest.fixture(scope="session")
def sample_dir(tmp_path_factory):
    """The run files of crates/record/examples/write_sample.rs: $CLEFT_SAMPLE_DIR (scripts/test-all
    writes it once), else written here with cargo; skipped only where cargo is missing."""
    pre = os.environ.get("CLEFT_SAMPLE_DIR")
    if pre and (Path(pre) / "sample.mcap").exists():
        return Path(pre)
    if shutil.which("cargo") is None:
        pytest.skip("cargo is not available to build and run the write_sample example")
    out = tmp_path_factory.mktemp("sample")
    subprocess.run(
        ["cargo", "run", "-q", "-p", "cleft-record", "--example", "write_sample", "--", str(out)],
        cwd=ROOT,
        check=True,
        timeout=900,
    )
    return out


@pytest.fixture(scope="session")
def test48_cleft(tmp_path_factory):
    """One clefting test of the 48-lobe test balloon at 12x2 (the coarsest mesh on which every
    step converges quickly; a few seconds), with an output folder and a recorded progress
    callback; used by test_procedures.py and test_cli_parity.py. Returns (result, progress
    dicts, output folder)."""
    import cleft

    out = tmp_path_factory.mktemp("cleft-test")
    seen: list = []
    r = cleft.cleft_test(DESIGNS / "test-48.toml", resolution="12x2", out=out, progress=seen.append)
    return r, seen, out


@pytest.fixture(scope="session")
def test48_fire_cleft():
    """The clefting test of ``test48_cleft`` with every quasi-static step relaxed by FIRE
    (``relaxation="fire"``, the CLI's ``--relaxation fire``); used by test_relaxation.py and
    test_cli_parity.py."""
    import cleft

    return cleft.cleft_test(DESIGNS / "test-48.toml", resolution="12x2", relaxation="fire")
