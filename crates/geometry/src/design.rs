//! Balloon design files (TOML, `data/designs/*.toml`): reading, validation, derived quantities.
//!
//! Every field is checked; a rejected field is reported as [`DesignError::Field`] with the file,
//! the dotted field name, the value, the problem and how to fix it. Unknown keys are rejected
//! (`serde(deny_unknown_fields)`). Angles are in degrees in the file, radians in code.

use crate::criteria;
use crate::error::DesignError;
use crate::pattern::{LobePattern, arc_width, bulge_angle_from_width, bulge_radius, chord};
use crate::taylor::TaylorCurve;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// A lobe pattern as written in the file (`[pattern]`, `kind = ...`).
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum PatternSpec {
    /// `kind = "constant-angle"`, `alpha_eq_deg`.
    ConstantAngle {
        /// Bulge angle (degrees, 0 < α < 180).
        alpha_eq_deg: f64,
    },
    /// `kind = "constant-radius"`, `rho_eq_m`.
    ConstantRadius {
        /// Bulge radius (m), more than half the equatorial chord.
        rho_eq_m: f64,
    },
    /// `kind = "flat-facet"`.
    FlatFacet {},
    /// `kind = "hybrid"`: CR with `rho_eq_m`, angle floored at `alpha_floor_deg` near the poles.
    Hybrid {
        /// Bulge radius of the CR part (m).
        rho_eq_m: f64,
        /// Smallest bulge angle (degrees).
        alpha_floor_deg: f64,
    },
    /// `kind = "tabulated"`: gore width `width_m` at stations `s_m` (from the nadir).
    Tabulated {
        /// Stations (m), strictly increasing, covering the film between the fittings.
        s_m: Vec<f64>,
        /// Flat gore width at each station (m).
        width_m: Vec<f64>,
    },
}

/// Which stress-free reference the film triangles get (PHYSICS.md §2.2).
#[derive(Debug, Clone, Copy, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum ReferenceShape {
    /// Each triangle's initial lobed 3-D shape laid flat (default: the cut is designed so that
    /// the lobed shape is unstrained before pressure).
    #[default]
    InitialLobed,
    /// The flat gore `(s, w)`, `w ∈ [−d(s)/2, d(s)/2]` mapped onto the arc at `s`. Warning: its
    /// meridional fibres all have the tendon's length, which pre-strains the crown by 1–2%.
    FlatPattern,
}

/// `[film]`: isotropic (pseudo)elastic film.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Film {
    /// Thickness `t` (m).
    pub thickness_m: f64,
    /// Young's modulus `E` (Pa).
    pub youngs_modulus_pa: f64,
    /// Poisson ratio `ν` (−1 < ν < 1: plane stress needs `1 − ν² > 0`; pseudoelastic LLDPE has
    /// ν ≈ 0.68, above the 3-D limit of ½, which is legal for a membrane).
    pub poisson_ratio: f64,
    /// Density `ρ_f` (kg/m³).
    pub density_kg_m3: f64,
}

/// `[tendon]`: braided tendons on every seam.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Tendon {
    /// Axial stiffness `EA` (N).
    pub ea_n: f64,
    /// Mass per length `μ` (kg/m).
    pub mass_per_length_kg_m: f64,
}

/// `[test_load]`: the load of the symmetric inflation and the clefting test.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TestLoad {
    /// Differential pressure at the bottom fitting `Δp_D` (Pa).
    pub dp_bottom_pa: f64,
    /// Specific buoyancy of the lifting gas `b` (Pa/m = N/m³), `Δp(z) = Δp_D + b(z − z_D)`.
    pub gradient_pa_per_m: f64,
    /// Gravitational acceleration (m/s²); 0 switches gravity off.
    pub gravity_m_s2: f64,
}

/// `[fittings]` (optional): the two rigid end fittings' own properties.
///
/// The reference data (`balloons.csv`) give the fitting radius but no mass, so the default is
/// a massless fitting whose tied rim nodes carry the film's and tendons' lumped mass. A real
/// fitting (a metal ring with its load tapes, a payload hook) weighs kilograms; in the
/// clefting test the released bottom fitting's weight is what holds it down against the
/// tendons, so give it when it is known.
#[derive(Debug, Clone, Copy, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Fittings {
    /// Own mass of each end fitting (kg); default 0.
    #[serde(default)]
    pub mass_kg: f64,
}

/// The file as written.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DesignFile {
    /// Short name.
    pub name: String,
    /// Free text: where the numbers come from, which pattern is the default and why.
    #[serde(default)]
    pub description: String,
    /// Number of lobes (gores, tendons) `n`.
    pub lobes: i64,
    /// Unstressed tendon length pole to pole `S0` (m); give this or `r_m`.
    pub s0_m: Option<f64>,
    /// Equatorial tendon radius `R` (m); give this or `s0_m`.
    pub r_m: Option<f64>,
    /// End-fitting radius (m).
    pub r_fit_m: f64,
    /// The default lobe pattern.
    pub pattern: PatternSpec,
    /// Other patterns for the same balloon, chosen by name (`--pattern NAME`).
    #[serde(default)]
    pub alternative_patterns: BTreeMap<String, PatternSpec>,
    /// Stress-free reference of the film (default `initial-lobed`).
    #[serde(default)]
    pub reference: ReferenceShape,
    /// Film properties.
    pub film: Film,
    /// Tendon properties.
    pub tendon: Tendon,
    /// End fittings (optional table; default: massless).
    #[serde(default)]
    pub fittings: Fittings,
    /// Test load.
    pub test_load: TestLoad,
}

/// A validated design.
#[derive(Debug, Clone)]
pub struct Design {
    /// Short name.
    pub name: String,
    /// Free text from the file.
    pub description: String,
    /// Where it was read from (for messages).
    pub source: String,
    /// Number of lobes `n` (≥ 3).
    pub lobes: usize,
    /// The Taylor curve of the tendons.
    pub curve: TaylorCurve,
    /// End-fitting radius (m).
    pub r_fit: f64,
    /// The active lobe pattern.
    pub pattern: LobePattern,
    /// Name of the active pattern (`default` or an alternative's name).
    pub pattern_name: String,
    /// The alternatives of the file, validated.
    pub alternatives: BTreeMap<String, LobePattern>,
    /// Reference shape of the film.
    pub reference: ReferenceShape,
    /// Film.
    pub film: Film,
    /// Tendons.
    pub tendon: Tendon,
    /// End fittings.
    pub fittings: Fittings,
    /// Test load.
    pub load: TestLoad,
}

/// Closed-form figures of a design (what `cleft design` prints).
#[derive(Debug, Clone, Serialize)]
pub struct DesignSummary {
    /// Design name.
    pub name: String,
    /// Active pattern (`kind`).
    pub pattern: String,
    /// Which pattern of the file (`default` or an alternative).
    pub pattern_name: String,
    /// Number of lobes.
    pub lobes: usize,
    /// Tendon length pole to pole (m).
    pub s0_m: f64,
    /// Equatorial tendon radius (m).
    pub r_tendon_m: f64,
    /// Crown diameter `D_max` (m).
    pub d_max_m: f64,
    /// Taylor height (m).
    pub height_m: f64,
    /// Volume of the Taylor surface of revolution (m³), no lobes.
    pub volume_taylor_m3: f64,
    /// Bulge angle at the equator (degrees).
    pub bulge_angle_eq_deg: f64,
    /// Bulge radius at the equator (m).
    pub bulge_radius_eq_m: f64,
    /// Flat gore width at the equator (m).
    pub gore_width_eq_m: f64,
    /// Chord between tendons at the equator (m).
    pub chord_eq_m: f64,
    /// Calladine `n·α_eq^2.5`.
    pub calladine: f64,
    /// Farley CF.
    pub farley_cf: f64,
    /// Farley Σ_F at the test gradient and the Taylor volume.
    pub farley_sigma_f: f64,
    /// CF5 = CF/Σ_F.
    pub farley_cf5: f64,
    /// Arc length of the film from the nadir to the bottom fitting rim (m).
    pub s_fitting_m: f64,
    /// Film weight per area γ_f = ρ_f g t (N/m²).
    pub film_weight_n_m2: f64,
}

fn field_err(
    file: &str,
    field: &str,
    value: impl std::fmt::Display,
    problem: &str,
    fix: &str,
) -> DesignError {
    DesignError::Field {
        file: file.to_string(),
        field: field.to_string(),
        value: value.to_string(),
        problem: problem.to_string(),
        fix: fix.to_string(),
    }
}

/// A number as an error message shows it: Rust's shortest round-trip decimal, in exponent form
/// outside `1e-4 ≤ |v| < 1e16` (plain `{}` never uses an exponent, so `-1e-310` would print
/// over 300 digits). The design loader's messages use it, and the CLI's for its numeric flags.
pub fn message_number(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || !a.is_finite() || (1e-4..1e16).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Checks `lo < v < hi` (and finiteness).
fn check_range(
    file: &str,
    field: &str,
    v: f64,
    lo: f64,
    hi: f64,
    fix: &str,
) -> Result<(), DesignError> {
    check_interval(file, field, v, (lo, false), hi, fix)
}

/// `0 ≤ v < hi`, finite: the fields where 0 is allowed and means "none" or "off" (fitting mass,
/// buoyancy gradient, gravity). Their lower bound is inclusive, which [`check_range`]'s open
/// interval cannot say; a tiny negative bound there (`-1e-300`, as these fields once had)
/// printed its 300 digits in the message.
fn check_non_negative(
    file: &str,
    field: &str,
    v: f64,
    hi: f64,
    fix: &str,
) -> Result<(), DesignError> {
    check_interval(file, field, v, (0.0, true), hi, fix)
}

/// `lo < v < hi`, or `lo ≤ v < hi` when `closed`, and finite; the message says which.
fn check_interval(
    file: &str,
    field: &str,
    v: f64,
    (lo, closed): (f64, bool),
    hi: f64,
    fix: &str,
) -> Result<(), DesignError> {
    let shown = message_number(v);
    if !v.is_finite() {
        return Err(field_err(
            file,
            field,
            shown,
            "must be a finite number",
            fix,
        ));
    }
    let above = if closed { v >= lo } else { v > lo };
    if !(above && v < hi) {
        let open_above = hi.is_infinite();
        let (lo, hi) = (message_number(lo), message_number(hi));
        let problem = match (closed, open_above) {
            (true, true) => format!("must be at least {lo}"),
            (true, false) => format!("must be at least {lo} and less than {hi}"),
            (false, true) => format!("must be greater than {lo}"),
            (false, false) => format!("must lie strictly between {lo} and {hi}"),
        };
        return Err(field_err(file, field, shown, &problem, fix));
    }
    Ok(())
}

impl Design {
    /// Reads and validates a design file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DesignError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| DesignError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text, &file)
    }

    /// Parses and validates TOML text; `file` names the source in messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, DesignError> {
        let raw: DesignFile = toml::from_str(text).map_err(|e| DesignError::Parse {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        Self::from_file(raw, file)
    }

    /// Validates a parsed file.
    pub fn from_file(raw: DesignFile, file: &str) -> Result<Self, DesignError> {
        if raw.lobes < 3 {
            return Err(field_err(
                file,
                "lobes",
                raw.lobes,
                "a balloon needs at least 3 lobes",
                "set lobes to the number of gores (tendons), e.g. 200",
            ));
        }
        let lobes = raw.lobes as usize;
        let curve = match (raw.s0_m, raw.r_m) {
            (Some(s0), None) => {
                check_range(
                    file,
                    "s0_m",
                    s0,
                    0.0,
                    f64::INFINITY,
                    "give the unstressed tendon length pole to pole in metres, e.g. 35.45",
                )?;
                TaylorCurve::from_length(s0)
            }
            (None, Some(r)) => {
                check_range(
                    file,
                    "r_m",
                    r,
                    0.0,
                    f64::INFINITY,
                    "give the equatorial tendon radius in metres, e.g. 13.52",
                )?;
                TaylorCurve::from_radius(r)
            }
            (Some(_), Some(_)) => {
                return Err(field_err(
                    file,
                    "s0_m",
                    "(with r_m)",
                    "s0_m and r_m both given; they fix the same size",
                    "keep one of s0_m (tendon length) and r_m (equatorial radius)",
                ));
            }
            (None, None) => {
                return Err(field_err(
                    file,
                    "s0_m",
                    "(missing)",
                    "the balloon size is missing",
                    "add s0_m = <tendon length pole to pole, m> (or r_m = <equatorial radius, m>)",
                ));
            }
        };
        check_range(
            file,
            "r_fit_m",
            raw.r_fit_m,
            0.0,
            0.5 * curve.radius,
            "give the end-fitting radius in metres, well below the equatorial radius (0.406 in the NASA balloons)",
        )?;

        let f = &raw.film;
        check_range(
            file,
            "film.thickness_m",
            f.thickness_m,
            0.0,
            f64::INFINITY,
            "give the film thickness in metres (positive), e.g. 1.3e-5",
        )?;
        check_range(
            file,
            "film.youngs_modulus_pa",
            f.youngs_modulus_pa,
            0.0,
            f64::INFINITY,
            "give Young's modulus in Pa (positive), e.g. 2.5e8",
        )?;
        check_range(
            file,
            "film.poisson_ratio",
            f.poisson_ratio,
            -1.0,
            1.0,
            "plane stress needs -1 < nu < 1 (pseudoelastic film may exceed 0.5, e.g. 0.678)",
        )?;
        check_range(
            file,
            "film.density_kg_m3",
            f.density_kg_m3,
            0.0,
            f64::INFINITY,
            "give the film density in kg/m^3 (positive), e.g. 920",
        )?;
        let t = &raw.tendon;
        check_range(
            file,
            "tendon.ea_n",
            t.ea_n,
            0.0,
            f64::INFINITY,
            "give the tendon axial stiffness EA in N (positive), e.g. 85e3",
        )?;
        check_range(
            file,
            "tendon.mass_per_length_kg_m",
            t.mass_per_length_kg_m,
            0.0,
            f64::INFINITY,
            "give the tendon mass per length in kg/m (positive), e.g. 0.006",
        )?;
        check_non_negative(
            file,
            "fittings.mass_kg",
            raw.fittings.mass_kg,
            1e6,
            "give each end fitting's own mass in kg, >= 0 (0 = massless, the default)",
        )?;
        let l = &raw.test_load;
        check_range(
            file,
            "test_load.dp_bottom_pa",
            l.dp_bottom_pa,
            -1e6,
            1e6,
            "give the differential pressure at the bottom fitting in Pa, e.g. 10",
        )?;
        check_non_negative(
            file,
            "test_load.gradient_pa_per_m",
            l.gradient_pa_per_m,
            1e6,
            "give the specific buoyancy b >= 0 in Pa/m, e.g. 0.162 (0 for uniform pressure)",
        )?;
        check_non_negative(
            file,
            "test_load.gravity_m_s2",
            l.gravity_m_s2,
            1e3,
            "give gravity >= 0 in m/s^2, e.g. 9.81 (0 switches it off)",
        )?;

        let mut d = Design {
            name: raw.name.clone(),
            description: raw.description.clone(),
            source: file.to_string(),
            lobes,
            curve,
            r_fit: raw.r_fit_m,
            pattern: LobePattern::FlatFacet,
            pattern_name: "default".into(),
            alternatives: BTreeMap::new(),
            reference: raw.reference,
            film: raw.film,
            tendon: raw.tendon,
            fittings: raw.fittings,
            load: raw.test_load,
        };
        d.pattern = d.validate_pattern(&raw.pattern, "pattern")?;
        for (name, spec) in &raw.alternative_patterns {
            let p = d.validate_pattern(spec, &format!("alternative_patterns.{name}"))?;
            d.alternatives.insert(name.clone(), p);
        }
        Ok(d)
    }

    /// The same design with the named alternative pattern active.
    pub fn with_alternative(&self, name: &str) -> Result<Self, DesignError> {
        if name == "default" {
            return Ok(self.clone());
        }
        let p = self
            .alternatives
            .get(name)
            .ok_or_else(|| DesignError::UnknownAlternative {
                file: self.source.clone(),
                name: name.to_string(),
                available: std::iter::once("default".to_string())
                    .chain(self.alternatives.keys().cloned())
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
        let mut d = self.clone();
        d.pattern = p.clone();
        d.pattern_name = name.to_string();
        Ok(d)
    }

    fn validate_pattern(
        &self,
        spec: &PatternSpec,
        prefix: &str,
    ) -> Result<LobePattern, DesignError> {
        let file = self.source.as_str();
        let c_eq = chord(self.curve.radius, self.lobes);
        let p = match spec {
            PatternSpec::ConstantAngle { alpha_eq_deg } => {
                check_range(
                    file,
                    &format!("{prefix}.alpha_eq_deg"),
                    *alpha_eq_deg,
                    0.0,
                    180.0,
                    "the bulge angle is in degrees, 0 < alpha < 180 (e.g. 98.1); 180 or more is not an arc over the chord",
                )?;
                LobePattern::ConstantAngle {
                    alpha_eq: alpha_eq_deg.to_radians(),
                }
            }
            PatternSpec::ConstantRadius { rho_eq_m } => {
                check_range(
                    file,
                    &format!("{prefix}.rho_eq_m"),
                    *rho_eq_m,
                    0.5 * c_eq,
                    f64::INFINITY,
                    &format!(
                        "the bulge radius must exceed half the equatorial chord ({:.5} m), else the bulge angle reaches 180 degrees",
                        0.5 * c_eq
                    ),
                )?;
                LobePattern::ConstantRadius { rho_eq: *rho_eq_m }
            }
            PatternSpec::FlatFacet {} => LobePattern::FlatFacet,
            PatternSpec::Hybrid {
                rho_eq_m,
                alpha_floor_deg,
            } => {
                check_range(
                    file,
                    &format!("{prefix}.rho_eq_m"),
                    *rho_eq_m,
                    0.5 * c_eq,
                    f64::INFINITY,
                    &format!(
                        "the bulge radius must exceed half the equatorial chord ({:.5} m)",
                        0.5 * c_eq
                    ),
                )?;
                check_range(
                    file,
                    &format!("{prefix}.alpha_floor_deg"),
                    *alpha_floor_deg,
                    0.0,
                    180.0,
                    "the polar angle floor is in degrees, 0 < alpha < 180",
                )?;
                LobePattern::Hybrid {
                    rho_eq: *rho_eq_m,
                    alpha_floor: alpha_floor_deg.to_radians(),
                }
            }
            PatternSpec::Tabulated { s_m, width_m } => {
                let fs = format!("{prefix}.s_m");
                let fw = format!("{prefix}.width_m");
                if s_m.len() < 2 || s_m.len() != width_m.len() {
                    return Err(field_err(
                        file,
                        &fw,
                        format!("{} values", width_m.len()),
                        &format!(
                            "needs at least 2 values and as many as {fs} ({})",
                            s_m.len()
                        ),
                        "give one width per station",
                    ));
                }
                for i in 0..s_m.len() {
                    if !s_m[i].is_finite() || (i > 0 && s_m[i] <= s_m[i - 1]) {
                        return Err(field_err(
                            file,
                            &format!("{fs}[{i}]"),
                            message_number(s_m[i]),
                            "stations must be finite and strictly increasing",
                            "sort the table by s and remove duplicates",
                        ));
                    }
                    if !(width_m[i].is_finite() && width_m[i] > 0.0) {
                        return Err(field_err(
                            file,
                            &format!("{fw}[{i}]"),
                            message_number(width_m[i]),
                            "widths must be positive",
                            "give the flat gore width in metres",
                        ));
                    }
                }
                let (sb, st) = self.film_range();
                if s_m[0] > sb + 1e-9 || *s_m.last().unwrap() < st - 1e-9 {
                    return Err(field_err(
                        file,
                        &fs,
                        format!(
                            "[{} .. {}]",
                            message_number(s_m[0]),
                            message_number(*s_m.last().unwrap())
                        ),
                        &format!(
                            "the table must cover the film between the fittings, s = {sb:.4} .. {st:.4} m"
                        ),
                        "extend the table to both fittings",
                    ));
                }
                // The width must make an arc (c ≤ d < πc/2) everywhere on the film: check on a fine
                // sampling plus every table station inside the film.
                let mut probes: Vec<f64> = (0..=400)
                    .map(|i| sb + (st - sb) * i as f64 / 400.0)
                    .collect();
                probes.extend(s_m.iter().copied().filter(|s| *s >= sb && *s <= st));
                for s in probes {
                    let c = chord(self.curve.r(s), self.lobes);
                    let w = crate::pattern::interpolate(s_m, width_m, s);
                    if bulge_angle_from_width(c, w).is_none() {
                        return Err(field_err(
                            file,
                            &fw,
                            format!("{w:.5} at s = {s:.4} m"),
                            &format!(
                                "the width must be at least the chord ({c:.5} m) and below pi/2 times it (a bulge below 180 degrees)"
                            ),
                            "correct the width table near that station",
                        ));
                    }
                }
                LobePattern::Tabulated {
                    s: s_m.clone(),
                    width: width_m.clone(),
                }
            }
        };
        Ok(p)
    }

    /// Arc lengths `(s_bottom, s_top)` of the fitting rims (where the tendon radius is `r_fit`).
    pub fn film_range(&self) -> (f64, f64) {
        let sb = self.curve.s_at_radius(self.r_fit);
        (sb, self.curve.length() - sb)
    }

    /// Chord at station `s`.
    pub fn chord(&self, s: f64) -> f64 {
        chord(self.curve.r(s), self.lobes)
    }

    /// Bulge angle at station `s` (rad); validated designs always have one on the film.
    pub fn bulge_angle(&self, s: f64) -> f64 {
        self.pattern
            .bulge_angle(s, self.chord(s), self.lobes)
            .unwrap_or(crate::pattern::MIN_BULGE_ANGLE)
    }

    /// Bulge angle at the equator (rad).
    pub fn alpha_eq(&self) -> f64 {
        self.bulge_angle(0.5 * self.curve.length())
    }

    /// Bulge radius at the equator (m).
    pub fn rho_eq(&self) -> f64 {
        bulge_radius(self.chord(0.5 * self.curve.length()), self.alpha_eq())
    }

    /// Flat gore width `d(s)` at station `s` (m).
    pub fn gore_width(&self, s: f64) -> f64 {
        arc_width(self.chord(s), self.bulge_angle(s))
    }

    /// Crown diameter `D_max`.
    pub fn crown_diameter(&self) -> f64 {
        criteria::crown_diameter(
            self.curve.radius,
            self.lobes,
            self.rho_eq(),
            self.alpha_eq(),
        )
    }

    /// Film weight per area `γ_f = ρ_f g t` (N/m²).
    pub fn film_weight(&self) -> f64 {
        self.film.density_kg_m3 * self.load.gravity_m_s2 * self.film.thickness_m
    }

    /// The closed-form summary.
    pub fn summary(&self) -> DesignSummary {
        let a = self.alpha_eq();
        let cf = criteria::farley_cf(self.lobes, a);
        let v = self.curve.volume();
        let sig = criteria::farley_sigma(self.film_weight(), self.load.gradient_pa_per_m, v);
        let seq = 0.5 * self.curve.length();
        DesignSummary {
            name: self.name.clone(),
            pattern: self.pattern.name().into(),
            pattern_name: self.pattern_name.clone(),
            lobes: self.lobes,
            s0_m: self.curve.length(),
            r_tendon_m: self.curve.radius,
            d_max_m: self.crown_diameter(),
            height_m: self.curve.height(),
            volume_taylor_m3: v,
            bulge_angle_eq_deg: a.to_degrees(),
            bulge_radius_eq_m: self.rho_eq(),
            gore_width_eq_m: self.gore_width(seq),
            chord_eq_m: self.chord(seq),
            calladine: criteria::calladine(self.lobes, a),
            farley_cf: cf,
            farley_sigma_f: sig,
            farley_cf5: criteria::farley_cf5(cf, sig),
            s_fitting_m: self.film_range().0,
            film_weight_n_m2: self.film_weight(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) const GOOD: &str = r#"
name = "t"
lobes = 200
s0_m = 35.93
r_fit_m = 0.406
[pattern]
kind = "constant-angle"
alpha_eq_deg = 55
[alternative_patterns.cr]
kind = "constant-radius"
rho_eq_m = 0.3
[film]
thickness_m = 1.3e-5
youngs_modulus_pa = 2.5e8
poisson_ratio = 0.678
density_kg_m3 = 920
[tendon]
ea_n = 85e3
mass_per_length_kg_m = 0.006
[test_load]
dp_bottom_pa = 10
gradient_pa_per_m = 0.162
gravity_m_s2 = 9.81
"#;

    fn bad(from: &str, to: &str) -> String {
        assert!(GOOD.contains(from));
        let e = Design::from_toml_str(&GOOD.replace(from, to), "x.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.toml"), "{e}");
        e
    }

    #[test]
    fn good_file_reads_and_reproduces_reference_ca55_crown_diameter() {
        let d = Design::from_toml_str(GOOD, "x.toml").unwrap();
        assert!((d.crown_diameter() - 27.508).abs() < 27.508e-3);
        let cr = d.with_alternative("cr").unwrap();
        assert!((cr.rho_eq() - 0.3).abs() < 1e-12);
        assert!(
            d.with_alternative("nope")
                .unwrap_err()
                .to_string()
                .contains("cr")
        );
    }

    #[test]
    fn fittings_table_is_optional_and_its_mass_is_checked() {
        let d = Design::from_toml_str(GOOD, "x.toml").unwrap();
        assert_eq!(d.fittings.mass_kg, 0.0, "no [fittings] table = massless");
        let with = GOOD.replace("[test_load]", "[fittings]\nmass_kg = 12.5\n[test_load]");
        let d = Design::from_toml_str(&with, "x.toml").unwrap();
        assert_eq!(d.fittings.mass_kg, 12.5);
        let neg = GOOD.replace("[test_load]", "[fittings]\nmass_kg = -1\n[test_load]");
        let e = Design::from_toml_str(&neg, "x.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("x.toml") && e.contains("fittings.mass_kg"),
            "{e}"
        );
        let typo = GOOD.replace("[test_load]", "[fittings]\nmass = 1\n[test_load]");
        let e = Design::from_toml_str(&typo, "x.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("mass"), "{e}");
    }

    #[test]
    fn each_bad_field_is_named() {
        assert!(bad("thickness_m = 1.3e-5", "thickness_m = -1.3e-5").contains("film.thickness_m"));
        assert!(bad("poisson_ratio = 0.678", "poisson_ratio = 1.0").contains("film.poisson_ratio"));
        assert!(
            bad("poisson_ratio = 0.678", "poisson_ratio = -1.2").contains("film.poisson_ratio")
        );
        assert!(bad("alpha_eq_deg = 55", "alpha_eq_deg = 180").contains("pattern.alpha_eq_deg"));
        assert!(bad("lobes = 200", "lobes = 0").contains("lobes"));
        assert!(
            bad("rho_eq_m = 0.3", "rho_eq_m = 0.1").contains("alternative_patterns.cr.rho_eq_m")
        );
        assert!(bad("ea_n = 85e3", "ea_n = 0").contains("tendon.ea_n"));
        assert!(bad("r_fit_m = 0.406", "r_fit_m = 0").contains("r_fit_m"));
        assert!(
            bad("gradient_pa_per_m = 0.162", "gradient_pa_per_m = -1")
                .contains("test_load.gradient_pa_per_m")
        );
        assert!(bad("s0_m = 35.93", "s0_m = 35.93\nr_m = 13").contains("s0_m"));
    }

    /// Regression: the fields where 0 means "off" were checked as `v > -1e-300`, and a negative
    /// value's message printed that bound with its 300 digits (and a tiny value its own: the
    /// messages now show such numbers in exponent form).
    #[test]
    fn zero_is_allowed_where_it_means_off_and_a_negative_value_reads_at_least_0() {
        for (from, to, field) in [
            (
                "gravity_m_s2 = 9.81",
                "gravity_m_s2 = -9.81",
                "test_load.gravity_m_s2",
            ),
            (
                "gradient_pa_per_m = 0.162",
                "gradient_pa_per_m = -0.162",
                "test_load.gradient_pa_per_m",
            ),
            (
                "[test_load]",
                "[fittings]\nmass_kg = -1e-310\n[test_load]",
                "fittings.mass_kg",
            ),
        ] {
            let e = bad(from, to);
            assert!(e.contains(field), "{e}");
            assert!(e.contains("must be at least 0 and less than"), "{e}");
            assert!(e.len() < 300, "{} characters: {e}", e.len());
        }
        assert!(
            bad("[test_load]", "[fittings]\nmass_kg = -1e-310\n[test_load]")
                .contains("`fittings.mass_kg` = -1e-310:")
        );
        for (from, to) in [
            ("gravity_m_s2 = 9.81", "gravity_m_s2 = 0"),
            ("gravity_m_s2 = 9.81", "gravity_m_s2 = -0.0"),
            ("gradient_pa_per_m = 0.162", "gradient_pa_per_m = 0"),
            ("[test_load]", "[fittings]\nmass_kg = 0\n[test_load]"),
        ] {
            let text = GOOD.replace(from, to);
            assert!(Design::from_toml_str(&text, "x.toml").is_ok(), "{to}");
        }
    }

    #[test]
    fn unknown_keys_are_rejected_with_their_name() {
        assert!(bad("r_fit_m = 0.406", "r_fit_m = 0.406\nlobe_count = 3").contains("lobe_count"));
        assert!(bad("density_kg_m3 = 920", "density_kg_m3 = 920\ncolour = 1").contains("colour"));
        assert!(bad("alpha_eq_deg = 55", "alpha_eq_deg = 55\nrho_eq_m = 1").contains("rho_eq_m"));
        assert!(
            bad("kind = \"constant-angle\"", "kind = \"constant-angel\"")
                .contains("constant-angel")
        );
    }

    #[test]
    fn tabulated_width_from_a_ca_design_reproduces_it() {
        let d = Design::from_toml_str(GOOD, "x.toml").unwrap();
        let (sb, st) = d.film_range();
        let s: Vec<f64> = (0..=200)
            .map(|i| sb + (st - sb) * i as f64 / 200.0)
            .collect();
        let w: Vec<f64> = s.iter().map(|&x| d.gore_width(x)).collect();
        let fmt = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:.15e}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let text = GOOD.replace(
            "kind = \"constant-angle\"\nalpha_eq_deg = 55",
            &format!(
                "kind = \"tabulated\"\ns_m = [{}]\nwidth_m = [{}]",
                fmt(&s),
                fmt(&w)
            ),
        );
        let t = Design::from_toml_str(&text, "x.toml").unwrap();
        for &x in &s[1..200] {
            assert!((t.bulge_angle(x) - 55f64.to_radians()).abs() < 1e-6);
        }
        // a width narrower than the chord is rejected, naming the field
        let narrow = text.replace(&format!("{:.15e}]", w[200]), "1e-4]");
        let e = Design::from_toml_str(&narrow, "x.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("pattern.width_m"), "{e}");
    }
}
