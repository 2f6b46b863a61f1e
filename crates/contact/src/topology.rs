//! Mesh topology used by the contact search: unique edges and the masks derived from the
//! per-triangle "active" flags and the per-node exclusions.

use crate::ContactError;

/// Checks that every triangle names three distinct nodes below `n_nodes`.
pub fn validate_mesh(n_nodes: usize, triangles: &[[u32; 3]]) -> Result<(), ContactError> {
    for (i, t) in triangles.iter().enumerate() {
        for &n in t {
            if n as usize >= n_nodes {
                return Err(ContactError::NodeOutOfRange {
                    triangle: i,
                    node: n,
                    n_nodes,
                });
            }
        }
        if t[0] == t[1] || t[0] == t[2] {
            return Err(ContactError::RepeatedNode {
                triangle: i,
                node: t[0],
            });
        }
        if t[1] == t[2] {
            return Err(ContactError::RepeatedNode {
                triangle: i,
                node: t[1],
            });
        }
    }
    Ok(())
}

/// Unique undirected edges `[a, b]` with `a < b`, sorted, and for each edge the triangles
/// using it (`edge_tris[e]`, at most two entries kept, `u32::MAX` when absent; a non-manifold
/// edge keeps its first two).
pub fn unique_edges(triangles: &[[u32; 3]]) -> (Vec<[u32; 2]>, Vec<[u32; 2]>) {
    let mut all: Vec<(u32, u32, u32)> = Vec::with_capacity(3 * triangles.len());
    for (i, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            all.push((a.min(b), a.max(b), i as u32));
        }
    }
    all.sort_unstable();
    let mut edges = Vec::new();
    let mut tris: Vec<[u32; 2]> = Vec::new();
    for (a, b, t) in all {
        if edges.last() == Some(&[a, b]) {
            let last = tris.last_mut().expect("edge present");
            if last[1] == u32::MAX {
                last[1] = t;
            }
        } else {
            edges.push([a, b]);
            tris.push([t, u32::MAX]);
        }
    }
    (edges, tris)
}

/// For each triangle the global ids (into the sorted `edges` of [`unique_edges`]) of its
/// local edges: local edge `k` joins corners `k` and `k + 1 (mod 3)`.
pub fn triangle_edges(triangles: &[[u32; 3]], edges: &[[u32; 2]]) -> Vec<[u32; 3]> {
    triangles
        .iter()
        .map(|t| {
            [0, 1, 2].map(|k| {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                edges
                    .binary_search(&[a.min(b), a.max(b)])
                    .expect("every triangle edge is in the unique edge list") as u32
            })
        })
        .collect()
}

/// Which primitives take part, from the masks (see [`crate::SelfContact::set_triangle_active`]).
pub struct Masks {
    /// Ids of nodes tested as contact vertices (on an active triangle, not excluded), ascending.
    pub vertices: Vec<u32>,
    /// `edge_on[e]`: edge `e` takes part in edge–edge pairs (on an active triangle, no
    /// excluded end).
    pub edge_on: Vec<bool>,
}

pub fn masks(
    n_nodes: usize,
    triangles: &[[u32; 3]],
    edges: &[[u32; 2]],
    edge_tris: &[[u32; 2]],
    tri_active: &[bool],
    node_excluded: &[bool],
) -> Masks {
    let mut on_active = vec![false; n_nodes];
    for (t, tri) in triangles.iter().enumerate() {
        if tri_active[t] {
            for &n in tri {
                on_active[n as usize] = true;
            }
        }
    }
    let vertices = (0..n_nodes)
        .filter(|&n| on_active[n] && !node_excluded[n])
        .map(|n| n as u32)
        .collect();
    let edge_ids: Vec<u32> = edges
        .iter()
        .zip(edge_tris)
        .enumerate()
        .filter(|(_, (e, ts))| {
            let active = ts.iter().any(|&t| t != u32::MAX && tri_active[t as usize]);
            active && !node_excluded[e[0] as usize] && !node_excluded[e[1] as usize]
        })
        .map(|(i, _)| i as u32)
        .collect();
    let mut edge_on = vec![false; edges.len()];
    for &e in &edge_ids {
        edge_on[e as usize] = true;
    }
    Masks { vertices, edge_on }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_triangles_have_five_edges() {
        let (e, t) = unique_edges(&[[0, 1, 2], [2, 1, 3]]);
        assert_eq!(e, vec![[0, 1], [0, 2], [1, 2], [1, 3], [2, 3]]);
        assert_eq!(t[2], [0, 1]);
        assert_eq!(t[0], [0, u32::MAX]);
    }

    #[test]
    fn bad_meshes_are_rejected_with_the_index() {
        assert_eq!(
            validate_mesh(3, &[[0, 1, 2], [0, 1, 7]]),
            Err(ContactError::NodeOutOfRange {
                triangle: 1,
                node: 7,
                n_nodes: 3
            })
        );
        assert_eq!(
            validate_mesh(3, &[[0, 2, 2]]),
            Err(ContactError::RepeatedNode {
                triangle: 0,
                node: 2
            })
        );
    }
}
