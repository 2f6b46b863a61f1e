//! `cleft design` run as a binary: the bundled nasa-b4 against REFERENCE.md (crown diameter
//! 27.508 m for CA 55°, Calladine 181), and every bad field rejected naming it, exit code 2.

use std::path::PathBuf;
use std::process::Command;

fn cleft(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cleft"))
        .args(args)
        .output()
        .expect("run cleft")
}

fn designs() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/designs")
}

#[test]
fn design_json_of_nasa_b4_matches_reference_md() {
    let f = designs().join("nasa-b4.toml");
    let out = cleft(&["design", f.to_str().unwrap(), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let get = |k: &str| {
        v[k].as_f64()
            .unwrap_or_else(|| panic!("key {k} missing in {v}"))
    };
    assert!((get("D_max_m") / 27.508 - 1.0).abs() < 1e-3, "{v}");
    assert!((get("calladine") / 181.0 - 1.0).abs() < 1e-2, "{v}");
    assert!((get("R_tendon_m") - 35.93 / 2.622058).abs() < 1e-3, "{v}");
    assert!((get("height_m") / (2.0 * 0.599070 * get("R_tendon_m")) - 1.0).abs() < 1e-4);
    assert!((get("volume_taylor_m3") / (2.745812 * get("R_tendon_m").powi(3)) - 1.0).abs() < 1e-4);
    for k in [
        "bulge_radius_eq_m",
        "farley_cf",
        "farley_cf5",
        "volume_lobed_m3",
    ] {
        assert!(get(k).is_finite() && get(k) > 0.0, "{k}");
    }
}

#[test]
fn design_table_and_alternative_pattern_of_nasa_b1() {
    let f = designs().join("nasa-b1.toml");
    let out = cleft(&[
        "design",
        f.to_str().unwrap(),
        "--pattern",
        "constant-radius",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((v["bulge_radius_eq_m"].as_f64().unwrap() - 0.284).abs() < 1e-12);
    // REFERENCE.md: unstrained CR hull on a fine mesh 6856.2 m³
    assert!(
        (v["volume_lobed_m3"].as_f64().unwrap() / 6856.2 - 1.0).abs() < 2e-4,
        "{v}"
    );
    let out = cleft(&["design", f.to_str().unwrap()]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("Calladine") && text.contains("D_max"),
        "{text}"
    );
    let out = cleft(&["design", f.to_str().unwrap(), "--pattern", "nope"]);
    assert_eq!(out.status.code(), Some(2));
}

/// Writes nasa-b4.toml with one replacement into a temp dir, runs `cleft design` on it.
fn run_bad(tag: &str, from: &str, to: &str) -> (Option<i32>, String) {
    let good = std::fs::read_to_string(designs().join("nasa-b4.toml")).unwrap();
    assert!(good.contains(from), "{from}");
    let dir = std::env::temp_dir().join(format!("cleft-design-cli-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(&path, good.replacen(from, to, 1)).unwrap();
    let out = cleft(&["design", path.to_str().unwrap()]);
    let _ = std::fs::remove_dir_all(&dir);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn negative_thickness_is_rejected_naming_the_field() {
    let (code, err) = run_bad("t", "thickness_m = 1.3e-5", "thickness_m = -1.3e-5");
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("film.thickness_m") && err.contains("bad.toml"),
        "{err}"
    );
}

#[test]
fn poisson_ratio_of_one_or_more_is_rejected_naming_the_field() {
    for (tag, v) in [("nu1", "1.0"), ("nu2", "1.5")] {
        let (code, err) = run_bad(
            tag,
            "poisson_ratio = 0.678",
            &format!("poisson_ratio = {v}"),
        );
        assert_eq!(code, Some(2), "{err}");
        assert!(err.contains("film.poisson_ratio"), "{err}");
    }
}

#[test]
fn bulge_angle_of_180_degrees_or_more_is_rejected_naming_the_field() {
    for (tag, v) in [("a180", "180"), ("a200", "200.5")] {
        let (code, err) = run_bad(tag, "alpha_eq_deg = 55", &format!("alpha_eq_deg = {v}"));
        assert_eq!(code, Some(2), "{err}");
        assert!(err.contains("pattern.alpha_eq_deg"), "{err}");
    }
}

#[test]
fn negative_fitting_mass_is_rejected_naming_the_field() {
    let (code, err) = run_bad("fm", "[test_load]", "[fittings]\nmass_kg = -2\n[test_load]");
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("fittings.mass_kg"), "{err}");
}

#[test]
fn zero_lobes_is_rejected_naming_the_field() {
    let (code, err) = run_bad("n0", "lobes = 200", "lobes = 0");
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("`lobes`"), "{err}");
}

#[test]
fn unknown_key_is_rejected_naming_it() {
    let (code, err) = run_bad(
        "unk",
        "r_fit_m = 0.406",
        "r_fit_m = 0.406\nfitting_colour = \"red\"",
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("fitting_colour"), "{err}");
    let (code, err) = run_bad("unk2", "ea_n = 85e3", "ea_n = 85e3\nstiffness = 1");
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("stiffness"), "{err}");
}

#[test]
fn missing_file_is_bad_input() {
    let out = cleft(&["design", "/nonexistent/x.toml"]);
    assert_eq!(out.status.code(), Some(2));
}
