//! The shear test recorded through `RecordObserver`: the MCAP opens with the Python `mcap`
//! reader and its `/hull` scene decodes with `foxglove-schemas-protobuf`; the VTU opens with
//! meshio. Needs the project's `.venv` (created by `scripts/test-all`); without it the Python
//! half is reported as skipped and only the Rust-side checks run.

use cleft_core::procedure::shear::{ShearConfig, ShearMethod, rectangle_model, run_shear};
use cleft_core::record_observer::{RecordObserver, RecordOptions};

#[test]
fn shear_mcap_and_vtu_are_readable() {
    // Removed when the test ends, whichever way it ends.
    let tmp = tempfile::TempDir::with_prefix("cleft-shear-record-").unwrap();
    let dir = tmp.path().join("run");
    let cfg = ShearConfig::isotropic(300, ShearMethod::Explicit);
    let (model, _, _) = rectangle_model(&cfg).unwrap();
    let mut rec = RecordObserver::create(
        &dir,
        "shear",
        &model,
        RecordOptions {
            vtu_every: 10,
            ..Default::default()
        },
    )
    .unwrap();
    let (_sim, _r) = run_shear(&cfg, &mut rec).unwrap();
    assert!(rec.frames() >= 40, "frames {}", rec.frames());
    let paths = rec.finish(true, "").unwrap();
    let mcap = dir.join("shear.mcap");
    assert!(paths.contains(&mcap) && mcap.exists());
    let py = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../.venv/bin/python");
    if !py.exists() {
        eprintln!(
            "SKIPPED python half: {} missing (run scripts/test-all)",
            py.display()
        );
        return;
    }
    let script = format!(
        r#"
import glob, meshio
from mcap.reader import make_reader
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
n = 0
with open(r"{m}", "rb") as f:
    for s, c, msg in make_reader(f).iter_messages(topics=["/hull"]):
        u = SceneUpdate(); u.ParseFromString(msg.data); n += 1
        assert len(u.entities) >= 1 and len(u.entities[0].triangles) >= 1
assert n >= 40, n
vtus = sorted(glob.glob(r"{d}/shear_*.vtu"))
m = meshio.read(vtus[-1])
assert m.points.shape[0] == {nn}, m.points.shape
assert "sigma1" in m.cell_data
print("ok", n, len(vtus))
"#,
        m = mcap.display(),
        d = dir.display(),
        nn = model.n_nodes()
    );
    let out = std::process::Command::new(py)
        .arg("-c")
        .arg(script)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "python: {}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
