//! `cleft materials sf420` run as a binary, against REFERENCE.md (Materials: SF420 at 293 K,
//! σ = (4.5, 5.0, 0) MPa, t = 1000 s → E11p = 90.979, E22p = 121.679 MPa, rel 1e-4).

use std::process::Command;

fn cleft(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cleft"))
        .args(args)
        .output()
        .expect("run cleft")
}

#[test]
fn sf420_json_matches_reference_md_pseudoelastic_moduli() {
    let out = cleft(&[
        "materials",
        "sf420",
        "--temperature",
        "293",
        "--stress",
        "4.5,5.0,0",
        "--time",
        "1000",
        "--json",
    ]);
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
    assert!((get("E11p_MPa") / 90.979 - 1.0).abs() < 1e-4, "{v}");
    assert!((get("E22p_MPa") / 121.679 - 1.0).abs() < 1e-4, "{v}");
    for k in [
        "sigma_eff_MPa",
        "sigma0_MPa",
        "a_T",
        "a_sigma",
        "g2",
        "psi_s",
        "delta_D_per_MPa",
        "D11_per_MPa",
        "S22",
    ] {
        get(k);
    }
    let e66 = v["stiffness_MPa"][2][2].as_f64().expect("3×3 stiffness");
    assert!((e66 / 20.445 - 1.0).abs() < 1e-4, "{v}");
}

#[test]
fn sf420_table_is_printed_without_json() {
    let out = cleft(&[
        "materials",
        "sf420",
        "--temperature",
        "293",
        "--stress",
        "4.5,5.0,0",
        "--time",
        "1000",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("E11p") && text.contains("90.97"), "{text}");
}

#[test]
fn malformed_stress_exits_2_and_names_the_flag() {
    for bad in ["4.5,5.0", "4.5,abc,0", "1,2,3,4", "nan,0,0"] {
        let out = cleft(&[
            "materials",
            "sf420",
            "--temperature",
            "293",
            "--stress",
            bad,
            "--time",
            "1000",
        ]);
        assert_eq!(out.status.code(), Some(2), "--stress {bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--stress"), "--stress {bad}: {err}");
    }
    let out = cleft(&[
        "materials",
        "sf420",
        "--temperature",
        "-3",
        "--stress",
        "1,2,0",
        "--time",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--temperature"));
}
