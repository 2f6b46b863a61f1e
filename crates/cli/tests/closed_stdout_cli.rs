//! Results printed to a stdout whose reader has gone away (`cleft … | head -1`).

use std::process::{Command, Stdio};

/// Regression: `println!` panicked there (exit 101, "failed printing to stdout: Broken pipe",
/// with a backtrace). The reader is closed before the child starts, so its first write fails
/// for certain; the command must end quietly with 128 + SIGPIPE, as a tool the signal killed.
#[test]
fn a_closed_stdout_ends_the_command_quietly_not_with_a_panic() {
    let designs = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/designs/nasa-b1.toml"
    );
    for args in [
        vec![
            "materials",
            "sf420",
            "--temperature",
            "293",
            "--stress",
            "1,2,3",
            "--time",
            "1",
        ],
        vec!["design", designs],
        vec!["design", designs, "--json"],
    ] {
        let (reader, writer) = std::io::pipe().expect("a pipe");
        drop(reader);
        let out = Command::new(env!("CARGO_BIN_EXE_cleft"))
            .args(&args)
            .stdout(Stdio::from(writer))
            .stderr(Stdio::piped())
            .output()
            .expect("run cleft");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(141), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(err.is_empty(), "{args:?}: {err}");
    }
}
