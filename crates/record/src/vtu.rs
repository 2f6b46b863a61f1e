//! ParaView output: one VTK XML UnstructuredGrid (`.vtu`) per frame and a `.pvd` collection.
//!
//! Each `.vtu` holds the film triangles (VTK_TRIANGLE = 5) followed by the bars
//! (VTK_LINE = 3) in one piece. Arrays are `format="binary"`: base64 of an 8-byte
//! little-endian byte count (`header_type="UInt64"`) followed by the raw little-endian data,
//! encoded as one stream, uncompressed (fast to write; ParaView and meshio read it).
//! Cell arrays cover all cells: a film field has NaN (u8: 255) on the bar cells and a bar
//! field NaN on the triangles; a name given for both film and bars becomes one array. When
//! there are bars a `cell_kind` array (0 film, 1 bar) is added.
//!
//! Files: `DIR/BASE_000000.vtu`, `DIR/BASE_000001.vtu`, … and `DIR/BASE.pvd`, each written
//! to `*.partial` first and renamed; the `.pvd` is rewritten after every frame, so it always
//! lists exactly the finished frames.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::clock::{LogClock, MonotonicClock};
use crate::error::{RecordError, Result, check_len, io_err};
use crate::mesh::Topology;
use crate::partial::write_atomically;

/// The values of a named field, one entry per node / triangle / bar.
#[derive(Debug, Clone, Copy)]
pub enum FieldValues<'a> {
    /// One f64 per entity.
    Scalar(&'a [f64]),
    /// Three f64 per entity (a vector, or in-plane stress `(σ11, σ22, σ12)`).
    Triple(&'a [[f64; 3]]),
    /// One u8 per entity (wrinkle state, flags).
    U8(&'a [u8]),
}

impl FieldValues<'_> {
    fn len(&self) -> usize {
        match self {
            FieldValues::Scalar(v) => v.len(),
            FieldValues::Triple(v) => v.len(),
            FieldValues::U8(v) => v.len(),
        }
    }
    fn kind(&self) -> (&'static str, usize) {
        match self {
            FieldValues::Scalar(_) => ("Float64", 1),
            FieldValues::Triple(_) => ("Float64", 3),
            FieldValues::U8(_) => ("UInt8", 1),
        }
    }
    /// Appends entity `i`'s bytes, or the fill value (NaN / 255) for `None`.
    fn push(&self, i: Option<usize>, out: &mut Vec<u8>) {
        match (self, i) {
            (FieldValues::Scalar(v), Some(i)) => out.extend_from_slice(&v[i].to_le_bytes()),
            (FieldValues::Scalar(_), None) => out.extend_from_slice(&f64::NAN.to_le_bytes()),
            (FieldValues::Triple(v), Some(i)) => {
                for x in v[i] {
                    out.extend_from_slice(&x.to_le_bytes());
                }
            }
            (FieldValues::Triple(_), None) => {
                for _ in 0..3 {
                    out.extend_from_slice(&f64::NAN.to_le_bytes());
                }
            }
            (FieldValues::U8(v), Some(i)) => out.push(v[i]),
            (FieldValues::U8(_), None) => out.push(255),
        }
    }
}

/// A named field for [`VtuSeries::write_frame`].
#[derive(Debug, Clone, Copy)]
pub struct Field<'a> {
    pub name: &'a str,
    pub values: FieldValues<'a>,
}

impl<'a> Field<'a> {
    pub fn scalar(name: &'a str, v: &'a [f64]) -> Self {
        Self {
            name,
            values: FieldValues::Scalar(v),
        }
    }
    pub fn triple(name: &'a str, v: &'a [[f64; 3]]) -> Self {
        Self {
            name,
            values: FieldValues::Triple(v),
        }
    }
    pub fn u8(name: &'a str, v: &'a [u8]) -> Self {
        Self {
            name,
            values: FieldValues::U8(v),
        }
    }
}

/// Writes a ParaView time series of a mesh with fixed topology.
#[derive(Debug)]
pub struct VtuSeries {
    dir: PathBuf,
    base: String,
    n_nodes: usize,
    n_tri: usize,
    n_bars: usize,
    /// Base64 text of connectivity, offsets, types (and cell_kind): fixed for the run.
    cells_xml: String,
    cell_kind_xml: String,
    entries: Vec<(f64, String)>,
    clock: MonotonicClock,
    xml: String,
    raw: Vec<u8>,
}

impl VtuSeries {
    /// Prepares `DIR/BASE_*.vtu` and `DIR/BASE.pvd` (the folder is created if missing).
    /// Timesteps in the `.pvd` are simulation times made monotonic as in [`LogClock`]
    /// (a step restarting at t = 0 continues after the previous one).
    pub fn create(dir: impl AsRef<Path>, base: &str, topology: Topology<'_>) -> Result<Self> {
        topology.validate()?;
        let dir = dir.as_ref().to_path_buf();
        std::fs::create_dir_all(&dir).map_err(io_err(&dir))?;
        let (nt, nb) = (topology.triangles.len(), topology.bars.len());
        let mut raw = Vec::new();
        let mut cells_xml = String::new();
        raw.clear();
        for c in topology.triangles.iter().flatten() {
            raw.extend_from_slice(&(*c as i64).to_le_bytes());
        }
        for c in topology.bars.iter().flatten() {
            raw.extend_from_slice(&(*c as i64).to_le_bytes());
        }
        data_array(&mut cells_xml, "Int64", Some("connectivity"), 1, &raw);
        raw.clear();
        for i in 0..nt {
            raw.extend_from_slice(&(3 * (i as i64 + 1)).to_le_bytes());
        }
        for i in 0..nb {
            raw.extend_from_slice(&(3 * nt as i64 + 2 * (i as i64 + 1)).to_le_bytes());
        }
        data_array(&mut cells_xml, "Int64", Some("offsets"), 1, &raw);
        raw.clear();
        raw.extend(std::iter::repeat_n(5u8, nt));
        raw.extend(std::iter::repeat_n(3u8, nb));
        data_array(&mut cells_xml, "UInt8", Some("types"), 1, &raw);
        let mut cell_kind_xml = String::new();
        if nb > 0 {
            raw.clear();
            raw.extend(std::iter::repeat_n(0u8, nt));
            raw.extend(std::iter::repeat_n(1u8, nb));
            data_array(&mut cell_kind_xml, "UInt8", Some("cell_kind"), 1, &raw);
        }
        Ok(Self {
            dir,
            base: base.to_string(),
            n_nodes: topology.n_nodes,
            n_tri: nt,
            n_bars: nb,
            cells_xml,
            cell_kind_xml,
            entries: Vec::new(),
            clock: MonotonicClock::new(LogClock::default()),
            xml: String::new(),
            raw,
        })
    }

    /// Uses `clock` for the `.pvd` timesteps (e.g. [`LogClock::Step`] for relaxations).
    pub fn with_clock(mut self, clock: LogClock) -> Self {
        self.clock = MonotonicClock::new(clock);
        self
    }

    /// The collection file `DIR/BASE.pvd`.
    pub fn pvd_path(&self) -> PathBuf {
        self.dir.join(format!("{}.pvd", self.base))
    }

    /// Frames written so far.
    pub fn frames_written(&self) -> usize {
        self.entries.len()
    }

    /// Writes the next `.vtu` and rewrites the `.pvd`; returns the `.vtu` path.
    ///
    /// `point_fields` have one entry per node, `film_fields` one per triangle, `bar_fields`
    /// one per bar.
    pub fn write_frame(
        &mut self,
        time: f64,
        step: u64,
        positions: &[[f64; 3]],
        point_fields: &[Field<'_>],
        film_fields: &[Field<'_>],
        bar_fields: &[Field<'_>],
    ) -> Result<PathBuf> {
        check_len("positions", positions.len(), self.n_nodes, "node")?;
        for f in point_fields {
            check_len(
                &format!("point field `{}`", f.name),
                f.values.len(),
                self.n_nodes,
                "node",
            )?;
        }
        for f in film_fields {
            check_len(
                &format!("film field `{}`", f.name),
                f.values.len(),
                self.n_tri,
                "triangle",
            )?;
        }
        for f in bar_fields {
            check_len(
                &format!("bar field `{}`", f.name),
                f.values.len(),
                self.n_bars,
                "bar",
            )?;
        }
        let name = format!("{}_{:06}.vtu", self.base, self.entries.len());
        let path = self.dir.join(&name);
        let x = &mut self.xml;
        let raw = &mut self.raw;
        x.clear();
        let _ = write!(
            x,
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n<FieldData>\n"
        );
        raw.clear();
        raw.extend_from_slice(&time.to_le_bytes());
        data_array_tuples(x, "Float64", "TimeValue", raw);
        raw.clear();
        raw.extend_from_slice(&(step as f64).to_le_bytes());
        data_array_tuples(x, "Float64", "Step", raw);
        let _ = write!(
            x,
            "</FieldData>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n<PointData>\n",
            self.n_nodes,
            self.n_tri + self.n_bars
        );
        for f in point_fields {
            let (ty, nc) = f.values.kind();
            raw.clear();
            for i in 0..self.n_nodes {
                f.values.push(Some(i), raw);
            }
            data_array(x, ty, Some(f.name), nc, raw);
        }
        x.push_str("</PointData>\n<CellData>\n");
        // film fields (with the bar field of the same name, if any), then bar-only fields
        for f in film_fields {
            let bar = bar_fields.iter().find(|b| b.name == f.name);
            if let Some(b) = bar
                && b.values.kind() != f.values.kind()
            {
                return Err(RecordError::Length {
                    field: format!(
                        "cell field `{}` (film and bar values must have the same type and components)",
                        f.name
                    ),
                    expected: f.values.kind().1,
                    got: b.values.kind().1,
                    per: "cell",
                });
            }
            let (ty, nc) = f.values.kind();
            raw.clear();
            for i in 0..self.n_tri {
                f.values.push(Some(i), raw);
            }
            for i in 0..self.n_bars {
                match bar {
                    Some(b) => b.values.push(Some(i), raw),
                    None => f.values.push(None, raw),
                }
            }
            data_array(x, ty, Some(f.name), nc, raw);
        }
        for b in bar_fields
            .iter()
            .filter(|b| !film_fields.iter().any(|f| f.name == b.name))
        {
            let (ty, nc) = b.values.kind();
            raw.clear();
            for _ in 0..self.n_tri {
                b.values.push(None, raw);
            }
            for i in 0..self.n_bars {
                b.values.push(Some(i), raw);
            }
            data_array(x, ty, Some(b.name), nc, raw);
        }
        x.push_str(&self.cell_kind_xml);
        x.push_str("</CellData>\n<Points>\n");
        raw.clear();
        for p in positions {
            for v in p {
                raw.extend_from_slice(&v.to_le_bytes());
            }
        }
        data_array(x, "Float64", Some("Points"), 3, raw);
        x.push_str("</Points>\n<Cells>\n");
        x.push_str(&self.cells_xml);
        x.push_str("</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
        write_atomically(&path, x.as_bytes())?;

        let t = self.clock.seconds(time, step);
        self.entries.push((t, name));
        self.write_pvd()?;
        Ok(path)
    }

    fn write_pvd(&mut self) -> Result<()> {
        let pvd = self.pvd_path();
        let x = &mut self.xml;
        x.clear();
        x.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n");
        for (t, file) in &self.entries {
            let _ = writeln!(
                x,
                "<DataSet timestep=\"{t:?}\" group=\"\" part=\"0\" file=\"{}\"/>",
                xml_escape(file)
            );
        }
        x.push_str("</Collection>\n</VTKFile>\n");
        write_atomically(&pvd, x.as_bytes())
    }

    /// Rewrites the `.pvd` (already valid after every frame) and returns its path.
    pub fn finish(mut self) -> Result<PathBuf> {
        self.write_pvd()?;
        Ok(self.pvd_path())
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `<DataArray … format="binary">` with base64(u64 byte count ‖ data).
fn data_array(x: &mut String, ty: &str, name: Option<&str>, components: usize, data: &[u8]) {
    x.push_str("<DataArray type=\"");
    x.push_str(ty);
    x.push('"');
    if let Some(n) = name {
        let _ = write!(x, " Name=\"{}\"", xml_escape(n));
    }
    if components != 1 {
        let _ = write!(x, " NumberOfComponents=\"{components}\"");
    }
    x.push_str(" format=\"binary\">");
    base64_header_and_data(x, data);
    x.push_str("</DataArray>\n");
}

fn data_array_tuples(x: &mut String, ty: &str, name: &str, data: &[u8]) {
    let _ = write!(
        x,
        "<DataArray type=\"{ty}\" Name=\"{name}\" NumberOfTuples=\"1\" format=\"binary\">"
    );
    base64_header_and_data(x, data);
    x.push_str("</DataArray>\n");
}

const B64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 (RFC 4648, padded) of `len as u64 LE` followed by `data`, as one stream.
fn base64_header_and_data(out: &mut String, data: &[u8]) {
    let header = (data.len() as u64).to_le_bytes();
    let mut it = header.iter().chain(data.iter()).copied();
    out.reserve((data.len() + 8).div_ceil(3) * 4);
    while let Some(a) = it.next() {
        let b = it.next();
        let c = it.next();
        let n = (a as u32) << 16 | (b.unwrap_or(0) as u32) << 8 | c.unwrap_or(0) as u32;
        out.push(B64[(n >> 18) as usize & 63] as char);
        out.push(B64[(n >> 12) as usize & 63] as char);
        out.push(if b.is_some() {
            B64[(n >> 6) as usize & 63] as char
        } else {
            '='
        });
        out.push(if c.is_some() {
            B64[n as usize & 63] as char
        } else {
            '='
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b64(data: &[u8]) -> String {
        let mut s = String::new();
        base64_header_and_data(&mut s, data);
        s
    }

    #[test]
    fn base64_matches_pythons_base64_of_header_and_data() {
        // expected strings from Python: base64.b64encode(struct.pack('<Q', len(d)) + d)
        assert_eq!(b64(b"f"), "AQAAAAAAAABm");
        assert_eq!(b64(b""), "AAAAAAAAAAA=");
        assert_eq!(b64(b"fo"), "AgAAAAAAAABmbw==");
        assert_eq!(b64(b"foobar"), "BgAAAAAAAABmb29iYXI=");
    }
}
