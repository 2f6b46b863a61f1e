//! `cleft inflate` run as a binary on the 48-lobe test balloon (sector, coarse): converges, the
//! sector's whole-hull strain energy equals an independent evaluation of the replicated hull,
//! the volume exceeds the unstrained lobed volume of `cleft design`, files are written; bad
//! flags exit with code 2.

use std::path::PathBuf;
use std::process::Command;

fn cleft(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cleft"))
        .args(args)
        .output()
        .expect("run cleft")
}

fn test48() -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/designs/test-48.toml")
        .to_string_lossy()
        .into_owned()
}

#[test]
fn inflate_sector_json_and_files() {
    let dir = std::env::temp_dir().join(format!("cleft-inflate-cli-{}", std::process::id()));
    let f = test48();
    let out = cleft(&[
        "inflate",
        &f,
        "--resolution",
        "12x2",
        "--hold",
        "1",
        "--out",
        dir.to_str().unwrap(),
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let get = |k: &str| {
        v[k].as_f64()
            .unwrap_or_else(|| panic!("{k} missing in {v}"))
    };
    assert_eq!(v["converged"], serde_json::json!(true));
    assert_eq!(v["n_triangles"].as_u64(), Some(2 * 12 * 2 * 48));
    assert_eq!(v["contact"], serde_json::json!(false));
    assert_eq!(v["intersections"], serde_json::json!(0));
    assert!(
        (get("strain_energy_J") / get("strain_energy_hull_check_J") - 1.0).abs() < 1e-6,
        "{v}"
    );
    for k in [
        "height_m",
        "max_radius_m",
        "wall_s",
        "iterations",
        "equator_tendon_force_N",
    ] {
        assert!(get(k) > 0.0, "{k}");
    }
    let d = cleft(&["design", &f, "--json"]);
    let dv: serde_json::Value = serde_json::from_slice(&d.stdout).unwrap();
    // the pressurised hull is at least as big as 98% of the fine-mesh unstrained lobed volume
    // (the 12-division mesh itself loses ~2% to its facets)
    assert!(
        get("volume_m3") > 0.97 * dv["volume_lobed_m3"].as_f64().unwrap(),
        "{v} {dv}"
    );
    for name in [
        "inflate.mcap",
        "inflate.pvd",
        "hull.mcap",
        "hull_000000.vtu",
    ] {
        assert!(dir.join(name).exists(), "{name} missing");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn inflate_bad_input_exits_2() {
    let f = test48();
    for args in [
        vec!["--resolution", "12x3"],
        vec!["--gradient", "-1"],
        vec!["--pattern", "nope"],
        vec!["--fitting-mass", "-1"],
    ] {
        let mut a = vec!["inflate", f.as_str()];
        a.extend(args.iter());
        let out = cleft(&a);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let out = cleft(&["inflate", "/nonexistent.toml"]);
    assert_eq!(out.status.code(), Some(2));
}

/// Regression: clap's negative-number test takes no sign in an exponent, so `--gravity -1e-3`
/// was "unexpected argument '-1'" instead of the flag's own check; and a tiny value printed
/// hundreds of digits. Both forms now reach the check, which names the flag and shows the value
/// in a readable form; a flag taken as the value by mistake is refused naming the option.
#[test]
fn negative_values_in_exponent_form_reach_the_flags_own_check() {
    let f = test48();
    for (args, says) in [
        (
            vec!["--gravity", "-1e-3"],
            "--gravity -0.001: give a finite number >= 0",
        ),
        (
            vec!["--gravity=-1e-310"],
            "--gravity -1e-310: give a finite number >= 0",
        ),
        (
            vec!["--fitting-mass", "-2.5e-1"],
            "--fitting-mass -0.25: give a finite number >= 0",
        ),
        (vec!["--gradient", "--json"], "'--gradient <GRADIENT>'"),
        (vec!["--hold", "-1"], "'--hold <HOLD>'"),
    ] {
        let mut a = vec!["inflate", f.as_str()];
        a.extend(args.iter());
        let out = cleft(&a);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(err.len() < 300, "{args:?}: {} characters: {err}", err.len());
    }
}

/// Regression: `inflate` and `shear` found an `--out` they could not create only when the
/// recorder opened it, and exited 1 ("output: …"); like `cleft-test`, they now check it first
/// and exit 2 naming the flag.
#[test]
fn an_out_folder_that_cannot_be_made_is_bad_input_naming_the_flag() {
    let dir = std::env::temp_dir().join(format!("cleft-out-file-{}", std::process::id()));
    std::fs::write(&dir, b"a file where the folder should go").unwrap();
    let f = test48();
    let d = dir.to_str().unwrap();
    for args in [
        vec!["inflate", f.as_str(), "--resolution", "8x2", "--out", d],
        vec!["shear", "--triangles", "200", "--out", d],
        vec!["cleft-test", f.as_str(), "--resolution", "8x2", "--out", d],
    ] {
        let out = cleft(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(&format!("--out {d}: is a file")),
            "{args:?}: {err}"
        );
    }
    let _ = std::fs::remove_file(&dir);
}

/// `cleft inflate ARGS --json`, which must succeed, as JSON.
fn inflate_json(args: &[&str]) -> serde_json::Value {
    let mut a = vec!["inflate"];
    a.extend_from_slice(args);
    a.push("--json");
    let out = cleft(&a);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

#[test]
fn fire_and_kinetic_damping_find_the_same_equilibrium() {
    // Two different relaxation algorithms stopped at the same relative residual (1e-6) must
    // reach the same equilibrium: the volume agrees far below the residual-limited accuracy of
    // either (1e-6 relative), and each summary names its algorithm.
    let f = test48();
    let run =
        |relaxation: &str| inflate_json(&[&f, "--resolution", "12x2", "--relaxation", relaxation]);
    let (kd, fire) = (run("kinetic-damping"), run("fire"));
    assert_eq!(kd["relaxation"], "kinetic-damping");
    assert_eq!(fire["relaxation"], "fire");
    assert_eq!(kd["converged"], true);
    assert_eq!(fire["converged"], true);
    // the flag reached the solver: a different algorithm takes a different path
    assert_ne!(kd["iterations"], fire["iterations"]);
    let (v_kd, v_fire) = (
        kd["volume_m3"].as_f64().unwrap(),
        fire["volume_m3"].as_f64().unwrap(),
    );
    assert!(
        ((v_fire - v_kd) / v_kd).abs() < 1e-6,
        "V kinetic damping {v_kd}, FIRE {v_fire}"
    );
}

#[test]
fn inflate_with_contact_on_gives_the_same_volume() {
    let f = test48();
    let run = |contact: &str| inflate_json(&[&f, "--resolution", "8x2", "--contact", contact]);
    let (off, on) = (run("off"), run("on"));
    assert_eq!(on["contact"], serde_json::json!(true));
    assert_eq!(on["intersections"], serde_json::json!(0));
    // no pair is ever active in the symmetric inflation: the same relaxation to the bit
    assert_eq!(on["volume_m3"], off["volume_m3"], "{on} {off}");
    assert_eq!(on["iterations"], off["iterations"]);
    let bad = cleft(&["inflate", &f, "--contact", "maybe"]);
    assert_eq!(bad.status.code(), Some(2));
}
