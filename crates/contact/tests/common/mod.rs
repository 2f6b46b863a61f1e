//! Mesh builders shared by the integration tests and the benchmark.
#![allow(dead_code)]

pub type P = [f64; 3];

/// A small deterministic generator (splitmix64) so tests do not depend on crate versions.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// A structured grid of `nx × ny` cells (two triangles each, alternating diagonals) of
/// spacing `h`, mapped through `map(u, v) -> position` with `(u, v)` the grid coordinates.
pub fn grid(nx: usize, ny: usize, h: f64, map: impl Fn(f64, f64) -> P) -> (Vec<P>, Vec<[u32; 3]>) {
    let mut pos = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            pos.push(map(i as f64 * h, j as f64 * h));
        }
    }
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut tris = Vec::with_capacity(2 * nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if (i + j) % 2 == 0 {
                tris.push([a, b, c]);
                tris.push([a, c, d]);
            } else {
                tris.push([a, b, d]);
                tris.push([b, c, d]);
            }
        }
    }
    (pos, tris)
}

/// Appends mesh `b` to mesh `a` (node ids of `b` shifted).
pub fn merge(a: &mut (Vec<P>, Vec<[u32; 3]>), b: (Vec<P>, Vec<[u32; 3]>)) {
    let off = a.0.len() as u32;
    a.0.extend(b.0);
    a.1.extend(b.1.into_iter().map(|t| t.map(|i| i + off)));
}

/// A square-ish sheet of `2·n × m` cells of spacing `h`, folded in half about the line
/// u = n·h so that the upper half lies `sep` above the lower one (the fold column is raised to
/// `sep/2`), with a small deterministic jitter of ±`jitter` in z. Every node of the upper half
/// sits over the lower half: many proximity pairs when `sep` is below the contact gap.
pub fn folded_sheet(
    n: usize,
    m: usize,
    h: f64,
    sep: f64,
    jitter: f64,
    seed: u64,
) -> (Vec<P>, Vec<[u32; 3]>) {
    let fold = n as f64 * h;
    let mut mesh = grid(2 * n, m, h, |u, v| {
        if u < fold - 1e-12 * h {
            [u, v, 0.0]
        } else if u > fold + 1e-12 * h {
            // Offset the upper layer by a third of a cell in v so vertices do not sit exactly
            // above vertices.
            [2.0 * fold - u, v + h / 3.0, sep]
        } else {
            [fold + 0.25 * h, v + h / 6.0, 0.5 * sep]
        }
    });
    let mut rng = Rng(seed);
    for p in mesh.0.iter_mut() {
        p[2] += rng.uniform(-jitter, jitter);
    }
    mesh
}

/// Triangles per folded sheet of `2·n × m` cells.
pub fn folded_triangles(n: usize, m: usize) -> usize {
    4 * n * m
}

/// Contact forces (one evaluation, default options, constant stiffness `k`) and the stats.
pub fn forces_once(
    pos: &[P],
    tris: &[[u32; 3]],
    gap: f64,
    k: f64,
) -> (Vec<P>, cleft_contact::ContactStats) {
    let opts = cleft_contact::ContactOptions {
        stiffness: cleft_contact::Stiffness::Constant(k),
        ..cleft_contact::ContactOptions::default()
    };
    let mut c = cleft_contact::SelfContact::new(pos.len(), tris, gap, opts).unwrap();
    let mut f = vec![[0.0; 3]; pos.len()];
    let s = c.compute(pos, &mut f).unwrap();
    (f, s)
}

/// [`forces_once`] with the vertex rule given (constant stiffness `k`).
pub fn forces_with_rule(
    pos: &[P],
    tris: &[[u32; 3]],
    gap: f64,
    k: f64,
    rule: cleft_contact::VertexRule,
) -> (Vec<P>, cleft_contact::ContactStats) {
    let opts = cleft_contact::ContactOptions {
        stiffness: cleft_contact::Stiffness::Constant(k),
        vertex_rule: rule,
        ..cleft_contact::ContactOptions::default()
    };
    let mut c = cleft_contact::SelfContact::new(pos.len(), tris, gap, opts).unwrap();
    let mut f = vec![[0.0; 3]; pos.len()];
    let s = c.compute(pos, &mut f).unwrap();
    (f, s)
}

/// A bent crease for the bend-weight tests (gap 4 cm). Edge E (nodes 0, 1): a free edge along
/// x (one vertical face, corner 2 below it). Edge F (nodes 3, 4): 1 m long, crossing E at 10°
/// in the plane z = 0.036 (within the gap), between two faces 2.5 cm wide (corners 5 and 6),
/// folded by `beta_deg` about F.
pub fn crease(beta_deg: f64) -> (Vec<P>, Vec<[u32; 3]>) {
    let (s10, c10) = 10f64.to_radians().sin_cos();
    let mid = [0.51, 0.0, 0.036];
    let dir = [c10, s10, 0.0];
    let perp = [-s10, c10, 0.0];
    let h = 0.025;
    let (sb, cb) = beta_deg.to_radians().sin_cos();
    let at = |t: f64, u: f64, z: f64| {
        [
            mid[0] + t * dir[0] + u * perp[0],
            mid[1] + t * dir[1] + u * perp[1],
            mid[2] + z,
        ]
    };
    let pos = vec![
        [0.0, 0.0, 0.0],
        [1.02, 0.0, 0.0],
        [0.5, 0.0, -0.3],
        at(-0.5, 0.0, 0.0),
        at(0.5, 0.0, 0.0),
        at(0.1, h, 0.0),
        at(-0.1, -h * cb, h * sb),
    ];
    let tris = vec![[0, 1, 2], [3, 4, 5], [4, 3, 6]];
    (pos, tris)
}
