"""The files of crates/record read by the ecosystem's own readers, not by cleft.

The sample is written by the Rust example `crates/record/examples/write_sample.rs`
(`cargo run -p cleft-record --example write_sample -- DIR`, or taken from $CLEFT_SAMPLE_DIR);
every value in it is given by formulas documented there and recomputed here independently.
- the MCAP opens with the `mcap` package; `/hull` decodes with `foxglove-schemas-protobuf`;
- `/frame` decodes with numpy.frombuffer following docs/file-formats.md;
- the VTU series opens with meshio, the PVD with xml.etree.
Skipped only when cargo is unavailable.
"""

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

NT, NZ, FRAMES = 8, 3, 3
N_NODES, N_TRI, N_BARS = NT * NZ, 2 * NT * (NZ - 1), NT * (NZ - 1)


def positions(f):
    s = 1.0 + 0.01 * f
    n = np.arange(N_NODES)
    k, j = n // NT, n % NT
    th = 2 * np.pi * j / NT
    return np.column_stack([s * np.cos(th), s * np.sin(th), s * 0.5 * k])


def topology():
    tris, bars = [], []
    for k in range(NZ - 1):
        for j in range(NT):
            a, b = k * NT + j, k * NT + (j + 1) % NT
            c, d = a + NT, b + NT
            tris += [[a, b, d], [a, d, c]]
            bars.append([a, c])
    return np.array(tris), np.array(bars)


def stress(f):
    e = np.arange(N_TRI, dtype=float)
    return np.column_stack([1e6 * (e + 1) + f, 1e3 * e - 5e5, np.full(N_TRI, 10.0 * f)])


def messages(path, topic):
    from mcap.reader import make_reader

    with open(path, "rb") as fh:
        reader = make_reader(fh)
        return [(s, c, m) for s, c, m in reader.iter_messages(topics=[topic])]


def test_hull_decodes_as_foxglove_scene_update(sample_dir):
    from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

    msgs = messages(sample_dir / "sample.mcap", "/hull")
    assert len(msgs) == FRAMES
    for f, (schema, channel, m) in enumerate(msgs):
        assert schema.name == "foxglove.SceneUpdate" and schema.encoding == "protobuf"
        assert channel.message_encoding == "protobuf"
        scene = SceneUpdate()
        scene.ParseFromString(m.data)
        (entity,) = scene.entities
        assert entity.frame_id == "world"
        tri = entity.triangles[0]
        # coloured by major principal stress, one flat colour per triangle: 3 points each
        assert len(tri.points) // 3 == N_TRI and len(tri.colors) == len(tri.points)
        tris, _ = topology()
        pts = np.array([[p.x, p.y, p.z] for p in tri.points])
        np.testing.assert_array_equal(pts, positions(f)[tris.reshape(-1)])
        assert len(entity.lines[0].points) == 2 * N_BARS
        # log time = simulation time 0.1 f in ns
        assert m.log_time == round(0.1 * f * 1e9)


def test_frame_decodes_with_numpy_to_the_sample_values(sample_dir):
    msgs = messages(sample_dir / "sample.mcap", "/frame")
    assert len(msgs) == FRAMES
    for f, (schema, _, m) in enumerate(msgs):
        assert schema.name == "cleft.Frame"
        b = m.data
        assert b[:4] == b"CLFR"
        version, = np.frombuffer(b, "<u4", 1, 4)
        step, = np.frombuffer(b, "<u8", 1, 8)
        time, = np.frombuffer(b, "<f8", 1, 16)
        n_pos, n_stress, n_force, n_state = np.frombuffer(b, "<u4", 4, 24)
        assert (version, step, n_pos, n_stress, n_force, n_state) == (
            1, 10 * f, N_NODES, N_TRI, N_BARS, N_TRI)
        assert time == 0.1 * f
        off = 40
        pos = np.frombuffer(b, "<f8", 3 * n_pos, off).reshape(-1, 3)
        off += 24 * n_pos
        st = np.frombuffer(b, "<f8", 3 * n_stress, off).reshape(-1, 3)
        off += 24 * n_stress
        force = np.frombuffer(b, "<f8", n_force, off)
        off += 8 * n_force
        state = np.frombuffer(b, "u1", n_state, off)
        assert off + n_state == len(b)
        np.testing.assert_array_equal(pos, positions(f))
        np.testing.assert_array_equal(st, stress(f))
        np.testing.assert_array_equal(force, 100.0 * np.arange(N_BARS) + f)
        np.testing.assert_array_equal(state, (np.arange(N_TRI) + f) % 3)


def test_topology_energies_metrics_and_summary(sample_dir):
    from mcap.reader import make_reader

    (_, _, m), = messages(sample_dir / "sample.mcap", "/topology")
    b = m.data
    assert b[:4] == b"CLTP"
    _, n_nodes, n_tri, n_bars, _ = np.frombuffer(b, "<u4", 5, 4)
    tris = np.frombuffer(b, "<u4", 3 * n_tri, 24).reshape(-1, 3)
    bars = np.frombuffer(b, "<u4", 2 * n_bars, 24 + 12 * n_tri).reshape(-1, 2)
    t_exp, b_exp = topology()
    assert n_nodes == N_NODES
    np.testing.assert_array_equal(tris, t_exp)
    np.testing.assert_array_equal(bars, b_exp)

    en = [json.loads(m.data) for _, _, m in messages(sample_dir / "sample.mcap", "/energies")]
    assert [e["kinetic"] for e in en] == [0.0, 1.0, 2.0, 3.0, 4.0]
    assert [e["external_work"] for e in en] == [3.5 * i for i in range(5)]
    me = [json.loads(m.data) for _, _, m in messages(sample_dir / "sample.mcap", "/metrics")]
    assert [x["volume_m3"] for x in me] == [3.0 + i for i in range(5)]

    with open(sample_dir / "sample.mcap", "rb") as fh:
        meta = {r.name: dict(r.metadata) for r in make_reader(fh).iter_metadata()}
    assert meta["cleft.summary"]["complete"] == "true"
    assert meta["cleft.summary"]["frames"] == str(FRAMES)
    assert not (sample_dir / "sample.mcap.partial").exists()


def test_vtu_opens_with_meshio_and_pvd_lists_the_frames(sample_dir):
    import meshio

    root = ET.parse(sample_dir / "sample.pvd").getroot()
    sets = root.findall("./Collection/DataSet")
    assert [float(d.get("timestep")) for d in sets] == [0.0, 0.1, 0.2]
    tris, bars = topology()
    for f, d in enumerate(sets):
        mesh = meshio.read(sample_dir / d.get("file"))
        np.testing.assert_array_equal(mesh.points, positions(f))
        cells = {c.type: c.data for c in mesh.cells}
        np.testing.assert_array_equal(cells["triangle"], tris)
        np.testing.assert_array_equal(cells["line"], bars)
        # cell data arrive per cell block: [triangles, lines]
        st_tri, st_bar = mesh.cell_data["stress"]
        np.testing.assert_array_equal(st_tri, stress(f))
        assert np.isnan(st_bar).all()
        f_tri, f_bar = mesh.cell_data["force"]
        assert np.isnan(f_tri).all()
        np.testing.assert_array_equal(f_bar, 100.0 * np.arange(N_BARS) + f)
        np.testing.assert_array_equal(mesh.cell_data["state"][0], (np.arange(N_TRI) + f) % 3)
        s = 1.0 + 0.01 * f
        np.testing.assert_allclose(mesh.point_data["displacement"],
                                   positions(f) * (1 - 1 / s), rtol=0, atol=1e-15)


def test_figures_are_pngs(sample_dir):
    for name in ["heatmap.png", "lines.png"]:
        head = (sample_dir / name).read_bytes()[:24]
        assert head[:8] == b"\x89PNG\r\n\x1a\n"
        w, h = np.frombuffer(head, ">u4", 2, 16)
        assert (w, h) == (960, 600)
