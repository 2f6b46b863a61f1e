"""The ``relaxation=`` argument of cleft.cleft_test and cleft.inflate (the CLI's
``--relaxation kinetic-damping|fire|lbfgs``): the default, a FIRE clefting test of the 48-lobe
test balloon checked against the measures' definitions, FIRE and L-BFGS each finding kinetic
damping's inflated equilibrium, and a bad value rejected naming the argument and the allowed values."""

from __future__ import annotations

from pathlib import Path

import pytest

import cleft

DESIGNS = Path(__file__).resolve().parents[3] / "data" / "designs"


def test_default_relaxation_is_kinetic_damping(test48_cleft):
    assert test48_cleft[0].summary["relaxation"] == "kinetic-damping"


def test_fire_clefting_test_converges_without_intersections(test48_fire_cleft):
    s = test48_fire_cleft.summary
    assert s["relaxation"] == "fire"
    assert s["converged"] is True and all(st["converged"] for st in s["steps"])
    assert s["intersections"] == 0
    assert s["V_sym_m3"] > 0 and s["V_cleft_m3"] > 0
    # CF6 is the percentage volume change of the two volumes (PHYSICS.md §9)
    assert s["CF6"] == pytest.approx(
        (s["V_cleft_m3"] / s["V_sym_m3"] - 1) * 100, rel=1e-9, abs=1e-12
    )
    assert s["clefted"] == (s["CF6"] > 0.8)


@pytest.mark.parametrize("other", ["fire", "lbfgs"])
def test_other_algorithms_and_kinetic_damping_inflate_to_the_same_volume(other):
    # two algorithms stopped at the same relative residual (1e-6) reach the same equilibrium
    kd = cleft.inflate(DESIGNS / "test-48.toml", resolution="12x2").summary
    o = cleft.inflate(DESIGNS / "test-48.toml", resolution="12x2", relaxation=other).summary
    assert (kd["relaxation"], o["relaxation"]) == ("kinetic-damping", other)
    assert kd["converged"] and o["converged"]
    assert kd["iterations"] != o["iterations"]  # the argument reached the solver
    assert o["volume_m3"] == pytest.approx(kd["volume_m3"], rel=1e-6)


@pytest.mark.parametrize("run", [cleft.cleft_test, cleft.inflate], ids=["cleft_test", "inflate"])
@pytest.mark.parametrize("bad", ["foo", "Fire", "kinetic_damping"])
def test_bad_relaxation_names_the_argument_and_the_allowed_values(run, bad):
    with pytest.raises(ValueError) as ei:
        run(DESIGNS / "test-48.toml", resolution="12x2", relaxation=bad)
    e = ei.value
    assert isinstance(e, cleft.InputError) and e.field == "relaxation"
    msg = str(e)
    assert "relaxation" in msg and repr(bad) in msg
    assert "'kinetic-damping'" in msg and "'fire'" in msg
