//! Stress fields, tendon forces and strain energies.

use crate::balloon::Balloon;
use crate::element::FilmOut;
use crate::solver::Simulation;
use serde::Serialize;

/// Strain energy of the whole hull (J), split film/tendon.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StrainEnergy {
    /// Film.
    pub film_j: f64,
    /// Tendons.
    pub tendon_j: f64,
    /// Sum.
    pub total_j: f64,
}

/// Strain energy at the last force evaluation, scaled to the whole hull (a sector's bars carry
/// half a tendon, so × copies counts every tendon once).
pub fn strain_energy(b: &Balloon, sim: &Simulation) -> StrainEnergy {
    let c = b.mesh.copies as f64;
    let film_j = sim.fields.tri.iter().map(|t| t.energy).sum::<f64>() * c;
    let tendon_j = sim.fields.bar.iter().map(|t| t.energy).sum::<f64>() * c;
    StrainEnergy {
        film_j,
        tendon_j,
        total_j: film_j + tendon_j,
    }
}

/// True (Cauchy) stress per film triangle in the local meridional/hoop frame,
/// `(σ_meridional, σ_hoop)` in Pa (the mesh's reference x axis is the meridian).
pub fn stress_fields(sim: &Simulation) -> Vec<[f64; 2]> {
    sim.element_stresses()
        .iter()
        .map(|s| [s.cauchy_local[0], s.cauchy_local[1]])
        .collect()
}

/// Film strain energy per unit reference area of every triangle at the last force evaluation,
/// J/m²: `W_e / A0_e` with `W_e = A0·t·½S:E` the element's energy. Unlike the energy per
/// triangle it does not follow the mesh's grading (slivers at the fittings, wide triangles at
/// the equator), so a map of it shows where the film is strained.
pub fn strain_energy_density(sim: &Simulation) -> Vec<f64> {
    let mut out = vec![0.0; sim.fields.tri.len()];
    strain_energy_density_into(&sim.fields.tri, &sim.model.triangles.area0, &mut out);
    out
}

/// [`strain_energy_density`] of the film results `tri` with reference areas `area0` (m²), into
/// `out` (J/m², one per triangle): the recorder's VTU field, without allocating per frame.
pub fn strain_energy_density_into(tri: &[FilmOut], area0: &[f64], out: &mut [f64]) {
    for ((d, t), a) in out.iter_mut().zip(tri).zip(area0) {
        *d = t.energy / a;
    }
}

/// Where along every tendon each bar of [`tendon_forces`] sits: the unstressed length from the
/// tendon's bottom end to the bar's middle, `s_k = Σ_{j<k} L0_j + L0_k/2` (m), one value per
/// bar in the same order. The x axis of a tendon-force plot: it is the same for the symmetric
/// and the clefted state (a material coordinate), and unlike the bar's index it reads in metres
/// at any resolution.
pub fn tendon_stations(b: &Balloon) -> Vec<Vec<f64>> {
    let mut per_seam = vec![Vec::new(); b.mesh.seams.len()];
    let mut run = vec![0.0; b.mesh.seams.len()];
    for (i, &l0) in b.model.bars.l0.iter().enumerate() {
        let seam = b.mesh.bar_seam[i] as usize;
        per_seam[seam].push(run[seam] + 0.5 * l0);
        run[seam] += l0;
    }
    per_seam
}

/// Axial force (N) along every tendon, bottom to top, one value per bar; in a sector the
/// half-tendon's force is doubled back to the whole tendon's.
pub fn tendon_forces(b: &Balloon, sim: &Simulation) -> Vec<Vec<f64>> {
    let mut per_seam = vec![Vec::new(); b.mesh.seams.len()];
    for (i, bar) in sim.fields.bar.iter().enumerate() {
        per_seam[b.mesh.bar_seam[i] as usize].push(bar.axial / b.mesh.tendon_share);
    }
    per_seam
}
