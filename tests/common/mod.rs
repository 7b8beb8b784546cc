//! Helpers shared by the end-to-end tests (each test binary uses some of them).
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

/// The built `hydroelastic` binary, ready for arguments.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hydroelastic"))
}

/// An empty folder `hydroelastic-<prefix>-<name>-<pid>` under the system's temporary
/// folder, emptied first if a previous run left it.
pub fn temp_dir(prefix: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "hydroelastic-{prefix}-{name}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The case text with its mDBC boundary at h = 2 dx and 4 wall layers replaced by plain
/// DBC at h = 1.3 dx with 2 layers: about three times as fast on the CPU, and the form
/// whose whole step runs on the GPU. Panics if the case did not have that form, so a
/// changed case file cannot leave a test silently on mDBC.
pub fn with_plain_dbc(text: &str) -> String {
    let plain = text
        .replace("h_coefficient = 2.0\nboundary = \"mdbc\"\n", "")
        .replace("layers = 4 ", "layers = 2 ");
    assert!(
        !plain.contains("mdbc") && plain.contains("layers = 2 "),
        "the case did not have mDBC at h = 2 dx with 4 layers:\n{plain}"
    );
    plain
}

/// Runs `cmd`, which must fail without a panic, and returns its standard error;
/// `what` names the input in the assertion messages.
pub fn refused(cmd: &mut Command, what: &str) -> String {
    let o = cmd.output().unwrap();
    assert!(!o.status.success(), "{what} accepted");
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!err.contains("panicked"), "{what}: {err}");
    err
}

/// The text of a shipped case with its `[reference]` table's path, relative to
/// `cases/`, made absolute: a copy written elsewhere still finds its table, which
/// `check` and `sweep` read and compare with the hull. Panics if the case names no
/// table there.
pub fn with_shipped_reference(text: &str) -> String {
    let from = "csv = \"reference/";
    assert!(text.contains(from), "no `{from}` in\n{text}");
    let cases = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("cases");
    text.replace(from, &format!("csv = \"{}/reference/", cases.display()))
}
