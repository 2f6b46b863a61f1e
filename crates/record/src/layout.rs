//! The exact-number messages `cleft.Frame` and `cleft.Topology` (little-endian binary).
//!
//! `cleft.Frame` (40-byte header, then the arrays back to back, f64 arrays first so each
//! starts at a multiple of 8 bytes from the message start):
//!
//! | offset | type | field |
//! |---|---|---|
//! | 0  | 4 bytes | magic `CLFR` |
//! | 4  | u32 | layout version (1) |
//! | 8  | u64 | step |
//! | 16 | f64 | time \[s\] |
//! | 24 | u32 | n_pos (nodes) |
//! | 28 | u32 | n_stress (triangles, or 0) |
//! | 32 | u32 | n_bar_force (bars, or 0) |
//! | 36 | u32 | n_state (triangles, or 0) |
//! | 40 | f64 × 3·n_pos | positions x,y,z per node \[m\] |
//! | … | f64 × 3·n_stress | σ11, σ22, σ12 per triangle \[Pa\] |
//! | … | f64 × n_bar_force | bar axial force \[N\] |
//! | … | u8 × n_state | wrinkle state per triangle |
//!
//! `cleft.Topology` (24-byte header): magic `CLTP`, u32 version (1), u32 n_nodes,
//! u32 n_triangles, u32 n_bars, u32 reserved (0); then u32 × 3·n_triangles, u32 × 2·n_bars.

use crate::error::{RecordError, Result};
use crate::mesh::{Frame, Topology};

/// Layout version written in both headers.
pub const LAYOUT_VERSION: u32 = 1;
/// Byte length of the `cleft.Frame` header.
pub const FRAME_HEADER_LEN: usize = 40;
/// Byte length of the `cleft.Topology` header.
pub const TOPOLOGY_HEADER_LEN: usize = 24;

/// Schema text stored in the MCAP schema record of `/frame` (human-readable layout).
pub const FRAME_SCHEMA_TEXT: &str = "cleft.Frame v1, little-endian: \
magic 'CLFR'; u32 version; u64 step; f64 time; u32 n_pos; u32 n_stress; u32 n_bar_force; u32 n_state; \
f64[3*n_pos] positions; f64[3*n_stress] stress (s11,s22,s12); f64[n_bar_force] bar force; u8[n_state] state \
(0 taut, 1 wrinkled, 2 slack). See docs/file-formats.md.";
/// Schema text stored in the MCAP schema record of `/topology`.
pub const TOPOLOGY_SCHEMA_TEXT: &str = "cleft.Topology v1, little-endian: \
magic 'CLTP'; u32 version; u32 n_nodes; u32 n_triangles; u32 n_bars; u32 reserved; \
u32[3*n_triangles] triangles; u32[2*n_bars] bars. See docs/file-formats.md.";

/// Appends a `cleft.Frame` message to `out` (cleared first; capacity is reused).
pub fn encode_frame(frame: &Frame<'_>, out: &mut Vec<u8>) {
    out.clear();
    let len = FRAME_HEADER_LEN
        + 8 * (3 * frame.positions.len() + 3 * frame.stress.len() + frame.bar_force.len())
        + frame.state.len();
    out.reserve(len);
    out.extend_from_slice(b"CLFR");
    out.extend_from_slice(&LAYOUT_VERSION.to_le_bytes());
    out.extend_from_slice(&frame.step.to_le_bytes());
    out.extend_from_slice(&frame.time.to_le_bytes());
    for n in [
        frame.positions.len(),
        frame.stress.len(),
        frame.bar_force.len(),
        frame.state.len(),
    ] {
        out.extend_from_slice(&(n as u32).to_le_bytes());
    }
    for p in frame.positions.iter().chain(frame.stress) {
        for v in p {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    for v in frame.bar_force {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(frame.state);
    debug_assert_eq!(out.len(), len);
}

/// Appends a `cleft.Topology` message to `out` (cleared first).
pub fn encode_topology(topo: &Topology<'_>, out: &mut Vec<u8>) {
    out.clear();
    out.extend_from_slice(b"CLTP");
    for n in [
        LAYOUT_VERSION as usize,
        topo.n_nodes,
        topo.triangles.len(),
        topo.bars.len(),
        0,
    ] {
        out.extend_from_slice(&(n as u32).to_le_bytes());
    }
    for t in topo.triangles {
        for v in t {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    for b in topo.bars {
        for v in b {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
}

/// An owned, decoded `cleft.Frame`.
#[derive(Debug, Clone, PartialEq)]
pub struct DecodedFrame {
    pub step: u64,
    pub time: f64,
    pub positions: Vec<[f64; 3]>,
    pub stress: Vec<[f64; 3]>,
    pub bar_force: Vec<f64>,
    pub state: Vec<u8>,
}

/// An owned, decoded `cleft.Topology`.
#[derive(Debug, Clone, PartialEq)]
pub struct DecodedTopology {
    pub n_nodes: usize,
    pub triangles: Vec<[u32; 3]>,
    pub bars: Vec<[u32; 2]>,
}

struct Reader<'b> {
    buf: &'b [u8],
    pos: usize,
    what: &'static str,
}

impl<'b> Reader<'b> {
    fn take(&mut self, n: usize) -> Result<&'b [u8]> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.buf.len());
        match end {
            Some(end) => {
                let s = &self.buf[self.pos..end];
                self.pos = end;
                Ok(s)
            }
            None => Err(RecordError::Decode {
                what: self.what,
                reason: format!(
                    "message has {} bytes, needs at least {}",
                    self.buf.len(),
                    self.pos.saturating_add(n)
                ),
            }),
        }
    }
    fn u32(&mut self) -> Result<u32> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().unwrap()))
    }
    fn u64(&mut self) -> Result<u64> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    fn magic(&mut self, m: &[u8; 4]) -> Result<()> {
        let got = self.take(4)?;
        if got != m {
            return Err(RecordError::Decode {
                what: self.what,
                reason: format!("magic is {got:?}, expected {m:?}"),
            });
        }
        let v = self.u32()?;
        if v != LAYOUT_VERSION {
            return Err(RecordError::Decode {
                what: self.what,
                reason: format!("layout version {v}, this reader knows {LAYOUT_VERSION}"),
            });
        }
        Ok(())
    }
}

/// Decodes a `cleft.Frame` message (the inverse of [`encode_frame`], bit-exact).
pub fn decode_frame(buf: &[u8]) -> Result<DecodedFrame> {
    let mut r = Reader {
        buf,
        pos: 0,
        what: "cleft.Frame",
    };
    r.magic(b"CLFR")?;
    let step = r.u64()?;
    let time = r.f64()?;
    let (np, ns, nb, nst) = (
        r.u32()? as usize,
        r.u32()? as usize,
        r.u32()? as usize,
        r.u32()? as usize,
    );
    let mut triple = |n: usize| -> Result<Vec<[f64; 3]>> {
        (0..n).map(|_| Ok([r.f64()?, r.f64()?, r.f64()?])).collect()
    };
    let positions = triple(np)?;
    let stress = triple(ns)?;
    let bar_force = (0..nb).map(|_| r.f64()).collect::<Result<Vec<_>>>()?;
    let state = r.take(nst)?.to_vec();
    Ok(DecodedFrame {
        step,
        time,
        positions,
        stress,
        bar_force,
        state,
    })
}

/// Decodes a `cleft.Topology` message.
pub fn decode_topology(buf: &[u8]) -> Result<DecodedTopology> {
    let mut r = Reader {
        buf,
        pos: 0,
        what: "cleft.Topology",
    };
    r.magic(b"CLTP")?;
    let n_nodes = r.u32()? as usize;
    let nt = r.u32()? as usize;
    let nb = r.u32()? as usize;
    let _reserved = r.u32()?;
    let triangles = (0..nt)
        .map(|_| Ok([r.u32()?, r.u32()?, r.u32()?]))
        .collect::<Result<Vec<_>>>()?;
    let bars = (0..nb)
        .map(|_| Ok([r.u32()?, r.u32()?]))
        .collect::<Result<Vec<_>>>()?;
    Ok(DecodedTopology {
        n_nodes,
        triangles,
        bars,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_round_trip_is_bit_exact() {
        let pos = [[0.1, -2.5, 1e-300], [f64::MAX, 3.0, -0.0]];
        let stress = [[1.5e6, -3.0, 0.125]];
        let force = [12.75, -0.5];
        let state = [2u8];
        let f = Frame {
            stress: &stress,
            state: &state,
            bar_force: &force,
            ..Frame::new(0.375, 42, &pos)
        };
        let mut buf = Vec::new();
        encode_frame(&f, &mut buf);
        assert_eq!(buf.len(), 40 + 8 * (6 + 3 + 2) + 1);
        let d = decode_frame(&buf).unwrap();
        assert_eq!(d.step, 42);
        assert_eq!(d.time.to_bits(), 0.375f64.to_bits());
        for (a, b) in d.positions.iter().flatten().zip(pos.iter().flatten()) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        assert_eq!(d.stress, stress.to_vec());
        assert_eq!(d.bar_force, force.to_vec());
        assert_eq!(d.state, state.to_vec());
        // a truncated message is an error naming the layout, never a panic
        let e = decode_frame(&buf[..buf.len() - 1]).unwrap_err().to_string();
        assert!(e.contains("cleft.Frame"), "{e}");
    }

    #[test]
    fn topology_round_trip() {
        let tris = [[0, 1, 2], [2, 1, 3]];
        let bars = [[0, 3]];
        let t = Topology {
            n_nodes: 4,
            triangles: &tris,
            bars: &bars,
        };
        let mut buf = Vec::new();
        encode_topology(&t, &mut buf);
        assert_eq!(buf.len(), 24 + 4 * 6 + 4 * 2);
        let d = decode_topology(&buf).unwrap();
        assert_eq!(d.n_nodes, 4);
        assert_eq!(d.triangles, tris.to_vec());
        assert_eq!(d.bars, bars.to_vec());
    }
}
