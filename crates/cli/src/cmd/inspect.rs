//! `cleft inspect RUN.mcap` and `cleft export-vtk RUN.mcap`: what a run file holds, and its frames
//! as a VTU series for ParaView.

use std::path::{Path, PathBuf};

use clap::Args;
use cleft_core::contact::count_intersections;
use cleft_core::record::{Field, RecordError, Topology, VtuSeries, scan_run};

use crate::error;
use crate::stdout::outln;

/// Arguments of `cleft inspect`.
#[derive(Args, Debug)]
pub struct InspectArgs {
    /// The run file (`.mcap`) written by any cleft procedure.
    pub file: PathBuf,
    /// Print a JSON summary instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `cleft export-vtk`.
#[derive(Args, Debug)]
pub struct ExportVtkArgs {
    /// The run file (`.mcap`).
    pub file: PathBuf,
    /// Output folder for `BASE_NNNNNN.vtu` and `BASE.pvd` (default: beside the run file).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write every N-th frame only (the last frame is always written).
    #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
    pub every: usize,
}

fn check_file(path: &std::path::Path) -> anyhow::Result<()> {
    if !path.is_file() {
        return Err(error::input(format!(
            "{}: no such run file (pass the .mcap file a cleft run wrote; a killed run leaves NAME.mcap.partial)",
            path.display()
        )));
    }
    Ok(())
}

/// Bad input: a run file that cannot be read. The reader's file errors name the path already;
/// the others (a message that does not decode) get it in front.
fn unreadable(path: &Path, e: RecordError) -> anyhow::Error {
    match e {
        RecordError::Read { .. } | RecordError::McapRead { .. } => {
            error::input(format!("not a readable cleft run file: {e}"))
        }
        _ => error::input(format!(
            "{}: not a readable cleft run file: {e}",
            path.display()
        )),
    }
}

/// Prints frame count, the energies at the end and the number of intersecting film triangle
/// pairs in the last frame (PHYSICS.md §8: exact triangle–triangle test, pairs sharing a node
/// excluded).
pub fn run_inspect(a: InspectArgs) -> anyhow::Result<()> {
    check_file(&a.file)?;
    let scan = scan_run(&a.file, |_, _| Ok(())).map_err(|e| unreadable(&a.file, e))?;
    let intersections = match (&scan.topology, &scan.last_frame) {
        (Some(t), Some(f)) if f.positions.len() == t.n_nodes => {
            Some(count_intersections(&f.positions, &t.triangles))
        }
        _ => None,
    };
    let summary = scan
        .metadata
        .get("cleft.summary")
        .cloned()
        .unwrap_or_default();
    let out = serde_json::json!({
        "file": a.file.display().to_string(),
        "complete": scan.complete(),
        "truncated": scan.truncated,
        "frames": scan.n_frames,
        "n_nodes": scan.topology.as_ref().map(|t| t.n_nodes),
        "n_triangles": scan.topology.as_ref().map(|t| t.triangles.len()),
        "n_bars": scan.topology.as_ref().map(|t| t.bars.len()),
        "last_time": scan.last_frame.as_ref().map(|f| f.time),
        "last_step": scan.last_frame.as_ref().map(|f| f.step),
        "energies": scan.last_energies,
        "metrics": scan.last_metrics,
        "intersections": intersections,
        "summary": summary,
    });
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    outln!("run file      {}", a.file.display());
    outln!(
        "complete      {}",
        if scan.complete() {
            "yes"
        } else if scan.truncated {
            "no: the file ends inside a record (a run still writing, or killed); read as far as it is intact"
        } else {
            "no (interrupted or unfinished)"
        }
    );
    if let Some(t) = &scan.topology {
        outln!(
            "mesh          {} nodes, {} film triangles, {} bars",
            t.n_nodes,
            t.triangles.len(),
            t.bars.len()
        );
    }
    outln!("frames        {}", scan.n_frames);
    if let Some(f) = &scan.last_frame {
        outln!("last frame    step {}, t = {:.6e} s", f.step, f.time);
    }
    if let Some(serde_json::Value::Object(e)) = &scan.last_energies {
        outln!("energies at the end (J):");
        for (k, v) in e {
            if k != "time" && k != "step" {
                outln!("  {k:<14}{}", v);
            }
        }
    }
    match intersections {
        Some(n) => {
            outln!("intersections {n} (intersecting pairs of film triangles in the last frame)")
        }
        None => outln!("intersections n/a (no frame or topology recorded)"),
    }
    Ok(())
}

/// Writes the frames of a run file as a VTU series with a `.pvd` collection.
pub fn run_export_vtk(a: ExportVtkArgs) -> anyhow::Result<()> {
    check_file(&a.file)?;
    if a.every == 0 {
        return Err(error::input("--every must be at least 1"));
    }
    let base = a
        .file
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("run")
        .to_string();
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| a.file.parent().map(PathBuf::from).unwrap_or_default());
    // (without --out, the run file's own folder, which exists)
    super::create_out_dir(Some(&out))?;
    // First pass for the topology and frame count, second pass to write.
    let first = scan_run(&a.file, |_, _| Ok(())).map_err(|e| unreadable(&a.file, e))?;
    let topo = first.topology.ok_or_else(|| {
        error::input(format!(
            "{}: the run file has no /topology message",
            a.file.display()
        ))
    })?;
    let last = first.n_frames.saturating_sub(1);
    let topology = Topology {
        n_nodes: topo.n_nodes,
        triangles: &topo.triangles,
        bars: &topo.bars,
    };
    let mut series = VtuSeries::create(&out, &base, topology)?;
    let mut written = 0usize;
    scan_run(&a.file, |i, f| {
        if i % a.every == 0 || i == last {
            let mut film: Vec<Field> = Vec::new();
            if f.stress.len() == topo.triangles.len() {
                film.push(Field::triple("stress", &f.stress));
            }
            if f.state.len() == topo.triangles.len() {
                film.push(Field::u8("state", &f.state));
            }
            let bars: Vec<Field> = if f.bar_force.len() == topo.bars.len() && !topo.bars.is_empty()
            {
                vec![Field::scalar("force", &f.bar_force)]
            } else {
                vec![]
            };
            series.write_frame(f.time, f.step, &f.positions, &[], &film, &bars)?;
            written += 1;
        }
        Ok(())
    })?;
    let pvd = series.finish()?;
    outln!("wrote {written} frames: {}", pvd.display());
    Ok(())
}
