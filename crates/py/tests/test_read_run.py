"""cleft.read_run on the sample written by the Rust recorder (crates/record/examples/write_sample.rs).

Every value in the sample is given by formulas (documented in the example), recomputed here
independently, so this checks the decoder byte layout against the writer, not against itself.
The sample is produced with `cargo run -p cleft-record --example write_sample -- DIR`
(or taken from $CLEFT_SAMPLE_DIR if set); the tests are skipped only where cargo is missing.
"""

from pathlib import Path

import numpy as np
import pytest

import cleft
from cleft.errors import InputError

ROOT = Path(__file__).resolve().parents[3]
NT, NZ, FRAMES = 8, 3, 3


@pytest.fixture(scope="module")
def run(sample_dir):
    return cleft.read_run(sample_dir / "sample.mcap")


def expected_positions(f):
    s = 1.0 + 0.01 * f
    n = np.arange(NT * NZ)
    k, j = n // NT, n % NT
    th = 2 * np.pi * j / NT
    return np.column_stack([s * np.cos(th), s * np.sin(th), s * 0.5 * k])


def expected_topology():
    tris, bars = [], []
    for k in range(NZ - 1):
        for j in range(NT):
            a = k * NT + j
            b = k * NT + (j + 1) % NT
            c, d = a + NT, b + NT
            tris += [(a, b, d), (a, d, c)]
            bars.append((a, c))
    return np.array(tris), np.array(bars)


def test_read_run_topology_and_shapes(run):
    tris, bars = expected_topology()
    assert run.n_nodes == 24 and run.n_frames == FRAMES
    np.testing.assert_array_equal(run.triangles, tris)
    np.testing.assert_array_equal(run.bars, bars)
    assert run.positions.shape == (3, 24, 3) and run.positions.dtype == np.float64
    assert run.stresses.shape == (3, 32, 3)
    assert run.states.shape == (3, 32) and run.states.dtype == np.int8
    assert run.bar_forces.shape == (3, 16)


def test_read_run_frame_values_exact(run):
    np.testing.assert_array_equal(run.times, [0.0, 0.1, 0.2])
    np.testing.assert_array_equal(run.steps, [0, 10, 20])
    e = np.arange(32)
    for f in range(FRAMES):
        # Bit-exact: the file stores the same f64 the formula gives.
        np.testing.assert_array_equal(run.positions[f], expected_positions(f))
        stress = np.column_stack([1e6 * (e + 1.0) + f, 1e3 * e - 5e5, np.full(32, 10.0 * f)])
        np.testing.assert_array_equal(run.stresses[f], stress)
        np.testing.assert_array_equal(run.states[f], (e + f) % 3)
        np.testing.assert_array_equal(run.bar_forces[f], 100.0 * np.arange(16) + f)
    fr = run.frame(-1)
    assert fr["step"] == 20 and fr["positions"].shape == (24, 3)


def test_read_run_energies_metrics_summary(run):
    i = np.arange(5.0)
    en = run.energies
    np.testing.assert_array_equal(en["time"], 0.05 * i)
    np.testing.assert_array_equal(en["step"], 5 * np.arange(5))
    for key, factor in (("kinetic", 1.0), ("strain", 2.0), ("viscous", 0.5), ("external_work", 3.5)):
        np.testing.assert_array_equal(en[key], factor * i)
    np.testing.assert_array_equal(en["balance"], np.zeros(5))
    np.testing.assert_array_equal(run.metrics["volume_m3"], 3.0 + i)
    np.testing.assert_array_equal(run.metrics["CF6"], 0.1 * i)
    assert run.complete is True
    assert run.summary["frames"] == "3" and run.summary["sample"] == "write_sample example"


def test_read_run_every_second_frame(sample_dir):
    r = cleft.read_run(sample_dir / "sample.mcap", every=2)
    np.testing.assert_array_equal(r.steps, [0, 20])
    np.testing.assert_array_equal(r.positions[1], expected_positions(2))
    assert len(r.energies["time"]) == 5


def test_read_run_truncated_partial_keeps_intact_data(sample_dir, tmp_path):
    """A killed run leaves PATH.partial without summary section: read what was flushed."""
    data = (sample_dir / "sample.mcap").read_bytes()
    from mcap.records import DataEnd
    from mcap.stream_reader import StreamReader

    # Cut right after the data section (where a killed writer would stop before its summary).
    with open(sample_dir / "sample.mcap", "rb") as fh:
        sr = StreamReader(fh)
        for rec in sr.records:
            if isinstance(rec, DataEnd):
                cut = fh.tell()
                break
    p = tmp_path / "run.mcap.partial"
    p.write_bytes(data[: cut - 1])
    r = cleft.read_run(p)
    assert r.complete is False
    assert r.n_frames == FRAMES
    np.testing.assert_array_equal(r.positions[2], expected_positions(2))
    # Cut inside the header/schemas: nothing intact, a clear error naming the file.
    p.write_bytes(data[:200])
    with pytest.raises(InputError, match="run.mcap.partial"):
        cleft.read_run(p)


def test_read_run_bad_files(tmp_path):
    with pytest.raises(InputError, match="missing.mcap"):
        cleft.read_run(tmp_path / "missing.mcap")
    p = tmp_path / "junk.mcap"
    p.write_bytes(b"not an mcap file at all")
    with pytest.raises(InputError, match="junk.mcap"):
        cleft.read_run(p)


def test_decode_frame_rejects_wrong_layout():
    from cleft.runs import decode_frame

    with pytest.raises(InputError, match="/frame"):
        decode_frame(b"CLFR" + b"\x00" * 10)
    with pytest.raises(InputError, match="magic"):
        decode_frame(b"XXXX" + b"\x01\x00\x00\x00" + b"\x00" * 32)


def test_read_run_then_theta_z_map(run):
    """The reader's arrays go straight into the plots (what examples/theta_z_stress_map.py does)."""
    import matplotlib

    matplotlib.use("Agg")
    fig = cleft.plot.theta_z_map(run.positions[-1], run.stresses[-1, :, 0], run.triangles)
    arr = np.asarray(fig.axes[0].collections[0].get_array())
    assert arr.max() == run.stresses[-1, :, 0].max()
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_principal_stresses(run):
    p = run.principal_stresses()
    assert p.shape == (3, 32, 2)
    # Triangle 0, frame 2: (1e6 + 2, −5e5, 20); principal values by the closed form.
    s11, s22, s12 = 1e6 + 2, -5e5, 20.0
    r = np.hypot((s11 - s22) / 2, s12)
    np.testing.assert_allclose(p[2, 0], [(s11 + s22) / 2 + r, (s11 + s22) / 2 - r], rtol=1e-15)
    # Invariants: σ1 + σ2 = trace, σ1·σ2 = determinant.
    s = run.stresses
    np.testing.assert_allclose(p.sum(-1), s[..., 0] + s[..., 1], rtol=1e-12)
    np.testing.assert_allclose(p.prod(-1), s[..., 0] * s[..., 1] - s[..., 2] ** 2, rtol=1e-9)


def test_example_theta_z_stress_map(sample_dir, tmp_path):
    """examples/theta_z_stress_map.py draws the map from a run file (exit 0) and rejects a
    missing file with exit code 2."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("tz_example", ROOT / "examples" / "theta_z_stress_map.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out = tmp_path / "map.png"
    assert mod.main([str(sample_dir / "sample.mcap"), "--out", str(out)]) == 0
    assert out.stat().st_size > 5000
    assert mod.main([str(sample_dir / "sample.mcap"), "--component", "sigma1", "--method", "grid",
                     "--out", str(out)]) == 0
    assert mod.main([str(sample_dir / "sample.mcap"), "--min-max", "--out", str(out)]) == 0
    assert mod.main([str(tmp_path / "none.mcap")]) == 2
    assert mod.main([str(sample_dir / "sample.mcap"), "--frame", "7"]) == 2
