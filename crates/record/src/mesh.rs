//! The plain-slice inputs of every writer: topology once, then frames of numbers.

use crate::error::{RecordError, Result, check_len};

/// Wrinkle state codes used in [`Frame::state`] (one `u8` per film triangle).
pub mod wrinkle_state {
    /// Both principal stresses positive (or the law's taut branch).
    pub const TAUT: u8 = 0;
    /// Uniaxial tension: one principal direction carries load, the other is wrinkled.
    pub const WRINKLED: u8 = 1;
    /// No tension in any direction.
    pub const SLACK: u8 = 2;
}

/// `(b − a) × (c − a)` of triangle `a, b, c`: twice its area, along its normal (outward for the
/// counter-clockwise order of [`Topology::triangles`]).
pub fn edge_cross(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    let (u, v) = (
        [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
        [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
    );
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}

/// The mesh connectivity, fixed for a run: film triangles and bars (tendons, cords), each
/// given by zero-based node indices into the position array.
#[derive(Debug, Clone, Copy)]
pub struct Topology<'a> {
    /// Number of nodes (length of every [`Frame::positions`]).
    pub n_nodes: usize,
    /// Film triangles, counter-clockwise seen from outside (the normal points outward).
    pub triangles: &'a [[u32; 3]],
    /// Bars as node pairs; may be empty.
    pub bars: &'a [[u32; 2]],
}

impl Topology<'_> {
    /// Checks that every index is below `n_nodes`.
    pub fn validate(&self) -> Result<()> {
        for (i, t) in self.triangles.iter().enumerate() {
            for &n in t {
                if n as usize >= self.n_nodes {
                    return Err(RecordError::NodeIndex {
                        what: "triangle",
                        index: i,
                        node: n,
                        n_nodes: self.n_nodes,
                    });
                }
            }
        }
        for (i, b) in self.bars.iter().enumerate() {
            for &n in b {
                if n as usize >= self.n_nodes {
                    return Err(RecordError::NodeIndex {
                        what: "bar",
                        index: i,
                        node: n,
                        n_nodes: self.n_nodes,
                    });
                }
            }
        }
        Ok(())
    }
}

/// One recorded instant. Any of `stress`, `state`, `bar_force` may be empty (not recorded);
/// when given they must have one entry per triangle / bar of the [`Topology`].
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// Simulation time \[s\] (fictitious time for quasi-static relaxation).
    pub time: f64,
    /// Step or iteration index.
    pub step: u64,
    /// Current node positions \[m\], one per node.
    pub positions: &'a [[f64; 3]],
    /// In-plane stress of each film triangle \[Pa\] as `(σ11, σ22, σ12)` in the element's
    /// local frame, in the solver's stress measure (the recorder only takes invariants).
    pub stress: &'a [[f64; 3]],
    /// Wrinkle state of each film triangle, codes of [`wrinkle_state`].
    pub state: &'a [u8],
    /// Axial force of each bar \[N\].
    pub bar_force: &'a [f64],
    /// Optional per-node scalar for [`HullColoring::NodeScalar`](crate::HullColoring::NodeScalar) (e.g. Δr).
    pub node_scalar: &'a [f64],
    /// Optional per-triangle scalar for [`HullColoring::ElementScalar`](crate::HullColoring::ElementScalar).
    pub element_scalar: &'a [f64],
}

impl<'a> Frame<'a> {
    /// A frame with positions only; set the other fields with struct update syntax.
    pub fn new(time: f64, step: u64, positions: &'a [[f64; 3]]) -> Self {
        Self {
            time,
            step,
            positions,
            stress: &[],
            state: &[],
            bar_force: &[],
            node_scalar: &[],
            element_scalar: &[],
        }
    }

    /// Checks every given slice against the topology's counts.
    pub fn validate(&self, topo: &Topology<'_>) -> Result<()> {
        let nt = topo.triangles.len();
        check_len(
            "Frame.positions",
            self.positions.len(),
            topo.n_nodes,
            "node",
        )?;
        for (name, len, n, per) in [
            ("Frame.stress", self.stress.len(), nt, "triangle"),
            ("Frame.state", self.state.len(), nt, "triangle"),
            (
                "Frame.bar_force",
                self.bar_force.len(),
                topo.bars.len(),
                "bar",
            ),
            (
                "Frame.node_scalar",
                self.node_scalar.len(),
                topo.n_nodes,
                "node",
            ),
            (
                "Frame.element_scalar",
                self.element_scalar.len(),
                nt,
                "triangle",
            ),
        ] {
            if len != 0 {
                check_len(name, len, n, per)?;
            }
        }
        Ok(())
    }
}

/// Major principal value of an in-plane tensor `(s11, s22, s12)`:
/// `σ1 = (s11+s22)/2 + sqrt(((s11−s22)/2)² + s12²)`.
#[inline]
pub fn major_principal(s: [f64; 3]) -> f64 {
    let c = 0.5 * (s[0] + s[1]);
    let r = (0.25 * (s[0] - s[1]).powi(2) + s[2] * s[2]).sqrt();
    c + r
}

/// Energies of one step \[J\], written to `/energies`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Energies {
    /// Simulation time \[s\].
    pub time: f64,
    /// Step or iteration index.
    pub step: u64,
    /// Kinetic energy.
    pub kinetic: f64,
    /// Strain energy of film and bars.
    pub strain: f64,
    /// Energy dissipated by viscosity and damping so far.
    pub viscous: f64,
    /// Work of the external loads so far.
    pub external_work: f64,
    /// Balance `kinetic + strain + viscous − external_work` (≈ 0 when energy is conserved).
    pub balance: f64,
}
