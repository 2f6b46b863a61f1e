//! From a design and a [`BalloonMesh`] to a solver [`Model`] (PHYSICS.md §2–6).
//!
//! - Film: one isotropic section (mixed wrinkling criterion, Miller–Hedgepeth) with the design's
//!   `E, ν, t, ρ_f`; triangles keep the mesh's reference coordinates (x = meridian), so the
//!   element frame's axis 1 is meridional and axis 2 hoop. Lumped masses `ρ_f t A0/3` per node.
//! - Tendons: bars with `EA` and `μ` times the mesh's tendon share (½ in a half-lobe sector,
//!   whose seam lies on a mirror plane), reference length = initial length, masses `μ L0/2`.
//! - Fittings: two rigid bodies on the axis at the disc centres, tying the rim nodes. Their own
//!   mass is the design's `[fittings] mass_kg` (the reference data give none: default 0, the
//!   tied rim nodes carry mass) unless [`BalloonOptions::fitting_mass_kg`] overrides it,
//!   divided by the mesh's copy count in a sector; inertia of a thin disc `m r²/4` about a
//!   diameter and `m r²/2` about the axis. Gravity acts on that mass.
//!
//! Node sets: `bottom_rim`, `top_rim`, `seams`; the sector adds nothing here (its mirror planes
//! are constraints, set by the procedure from [`BalloonMesh::mirror_normal`]).

use crate::error::Result;
use crate::geometry::{BalloonMesh, Design};
use crate::materials::{Cable, FilmLaw};
use crate::model::{FilmSection, Model, ModelBuilder, Tendon};
use crate::rigid::RigidBody;

/// Options of the model builder.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BalloonOptions {
    /// Own mass of each end fitting (kg, full fitting), overriding the design's
    /// `[fittings] mass_kg`; `None` (default) = the design's value.
    pub fitting_mass_kg: Option<f64>,
}

/// A balloon model: the mesh it came from, the solver model and which bodies are the fittings.
#[derive(Clone, Debug)]
pub struct Balloon {
    /// The mesh (full hull or sector); model node/triangle/bar indices equal the mesh's.
    pub mesh: BalloonMesh,
    /// The solver model.
    pub model: Model,
    /// Index of the bottom fitting in `model.bodies`.
    pub bottom: usize,
    /// Index of the top fitting in `model.bodies`.
    pub top: usize,
}

/// Builds the solver model of `mesh` with the film, tendons and fittings of `design`.
pub fn balloon_model(design: &Design, mesh: BalloonMesh, opts: BalloonOptions) -> Result<Balloon> {
    let mut b = ModelBuilder::new();
    for p in &mesh.nodes {
        b.add_node(*p);
    }
    let f = &design.film;
    let film = b.add_film(FilmSection::new(
        FilmLaw::isotropic(f.youngs_modulus_pa, f.poisson_ratio),
        f.thickness_m,
        f.density_kg_m3,
    ));
    for (t, r) in mesh.triangles.iter().zip(&mesh.reference) {
        b.add_triangle(*t, *r, film);
    }
    let share = mesh.tendon_share;
    let tendon = b.add_tendon(Tendon {
        cable: Cable {
            ea: design.tendon.ea_n * share,
        },
        mass_per_length: design.tendon.mass_per_length_kg_m * share,
    });
    for (bar, l0) in mesh.bars.iter().zip(&mesh.bar_length) {
        b.add_bar(*bar, *l0, tendon);
    }
    let m = opts.fitting_mass_kg.unwrap_or(design.fittings.mass_kg) / mesh.copies as f64;
    let r2 = mesh.fitting_radius * mesh.fitting_radius;
    let inertia = [
        [0.25 * m * r2, 0.0, 0.0],
        [0.0, 0.25 * m * r2, 0.0],
        [0.0, 0.0, 0.5 * m * r2],
    ];
    let bottom = b.add_body(RigidBody::new(
        "bottom fitting",
        mesh.bottom_centre,
        m,
        inertia,
        mesh.bottom_rim.clone(),
    ));
    let top = b.add_body(RigidBody::new(
        "top fitting",
        mesh.top_centre,
        m,
        inertia,
        mesh.top_rim.clone(),
    ));
    b.add_node_set("bottom_rim", mesh.bottom_rim.clone());
    b.add_node_set("top_rim", mesh.top_rim.clone());
    b.add_node_set("seams", mesh.seam_nodes());
    let model = b.build()?;
    Ok(Balloon {
        mesh,
        model,
        bottom: bottom as usize,
        top: top as usize,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Resolution, build_hull, build_sector};

    fn test48(mass_line: &str) -> Design {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/designs/test-48.toml"
        );
        let text = std::fs::read_to_string(path).unwrap();
        let text = text.replace("[test_load]", &format!("{mass_line}\n[test_load]"));
        Design::from_toml_str(&text, "test-48.toml").unwrap()
    }

    /// Physical mass of the model = film `ρ t Σ A0` + tendons `μ Σ L0` + two fittings, each
    /// summed independently from the mesh; the design's fitting mass is used unless the
    /// option overrides it, and a sector carries its share.
    #[test]
    fn fitting_mass_comes_from_the_design_or_the_override_and_adds_to_the_weight() {
        let res = Resolution::new(8, 2).unwrap();
        let d = test48("[fittings]\nmass_kg = 4.0");
        let mesh = build_hull(&d, res);
        let area: f64 = mesh
            .reference
            .iter()
            .map(|r| {
                0.5 * ((r[1][0] - r[0][0]) * (r[2][1] - r[0][1])
                    - (r[2][0] - r[0][0]) * (r[1][1] - r[0][1]))
                    .abs()
            })
            .sum();
        let tendon: f64 = mesh.bar_length.iter().sum();
        let distributed = d.film.density_kg_m3 * d.film.thickness_m * area
            + d.tendon.mass_per_length_kg_m * tendon;
        let total = |b: &Balloon| {
            b.model.node_mass.iter().sum::<f64>()
                + b.model.bodies.iter().map(|x| x.mass).sum::<f64>()
        };
        let b = balloon_model(&d, mesh.clone(), BalloonOptions::default()).unwrap();
        assert_eq!(b.model.bodies[b.bottom].mass, 4.0);
        assert_eq!(b.model.bodies[b.top].mass, 4.0);
        assert!((total(&b) - (distributed + 8.0)).abs() < 1e-9 * total(&b));
        let over = BalloonOptions {
            fitting_mass_kg: Some(0.0),
        };
        let b0 = balloon_model(&d, mesh, over).unwrap();
        assert_eq!(b0.model.bodies[b0.bottom].mass, 0.0);
        assert!((total(&b0) - distributed).abs() < 1e-9 * total(&b0));
        let sector = build_sector(&d, res).sector;
        let copies = sector.copies as f64;
        let bs = balloon_model(&d, sector, BalloonOptions::default()).unwrap();
        assert!((bs.model.bodies[bs.bottom].mass - 4.0 / copies).abs() < 1e-15);
    }
}
