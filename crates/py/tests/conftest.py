"""Shared fixtures of the Python tests."""

from __future__ import annotations

from pathlib import Path

import pytest

DESIGNS = Path(__file__).resolve().parents[3] / "data" / "designs"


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
