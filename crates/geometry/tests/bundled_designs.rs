//! The bundled design files of data/designs/ read, validate, and agree with data/balloons.csv.

use cleft_geometry::Design;
use std::path::PathBuf;

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data")
}

/// Rows of balloons.csv as (name, column → value).
fn balloons_csv() -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(data().join("balloons.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    lines
        .map(|l| {
            head.iter()
                .cloned()
                .zip(l.split(',').map(str::to_string))
                .collect()
        })
        .collect()
}

#[test]
fn every_bundled_design_loads() {
    let mut n = 0;
    for e in std::fs::read_dir(data().join("designs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let d = Design::load(&p).unwrap_or_else(|e| panic!("{e}"));
            for name in d.alternatives.keys() {
                d.with_alternative(name).unwrap();
            }
            n += 1;
        }
    }
    assert!(n >= 5);
}

#[test]
fn bundled_designs_match_balloons_csv() {
    for row in balloons_csv() {
        let name = &row["name"];
        let d = Design::load(data().join("designs").join(format!("{name}.toml"))).unwrap();
        let f = |k: &str| row[k].parse::<f64>().unwrap();
        assert_eq!(d.lobes, row["lobes"].parse::<usize>().unwrap(), "{name}");
        assert!((d.curve.length() - f("S0_m")).abs() < 1e-9, "{name}");
        assert_eq!(d.r_fit, f("r_fit_m"));
        assert_eq!(d.film.thickness_m, f("film_t_m"));
        assert_eq!(d.film.youngs_modulus_pa, f("film_E_Pa"));
        assert_eq!(d.film.poisson_ratio, f("film_nu"));
        assert_eq!(d.film.density_kg_m3, f("film_rho_kg_m3"));
        assert_eq!(d.tendon.ea_n, f("tendon_EA_N"));
        assert_eq!(d.tendon.mass_per_length_kg_m, f("tendon_mu_kg_m"));
        assert!(
            (d.alpha_eq().to_degrees() - f("alpha_eq_deg")).abs() < 1e-9
                || row["pattern"] == "flat facet",
            "{name}"
        );
        // The published crown diameters (independent of our formula's inputs) within 0.2%.
        let dm = d.crown_diameter();
        assert!(
            (dm / f("diameter_m") - 1.0).abs() < 2e-3,
            "{name}: D_max {dm} vs {}",
            f("diameter_m")
        );
        // Taylor height vs the published height (lobes and strain add a little): within 1.5%.
        assert!(
            (d.curve.height() / f("height_m") - 1.0).abs() < 1.5e-2,
            "{name}: height {}",
            d.curve.height()
        );
    }
}

#[test]
fn nasa_b1_alternative_is_cr_0_284() {
    let d = Design::load(data().join("designs/nasa-b1.toml")).unwrap();
    assert!((d.alpha_eq().to_degrees() - 98.1).abs() < 1e-9);
    let cr = d.with_alternative("constant-radius").unwrap();
    assert!((cr.rho_eq() - 0.284).abs() < 1e-12);
    assert!((cr.alpha_eq().to_degrees() - 96.8).abs() < 0.05);
}
