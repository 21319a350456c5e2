//! Builds and installs the Python package into a venv under `target/`, as a user would
//! (`pip install ./crates/arkad-py`), and runs the pytest suite of this folder with it.
//!
//! Without `python3 -m venv` or without the package index the test prints "skipped: …" and
//! passes; with `ARKAD_REQUIRE_PYTHON=1` (set by `.ci/run`) it fails instead. The nested
//! cargo build always gets its own `CARGO_TARGET_DIR` (the outer cargo holds the lock on its
//! target directory while tests run) and the `pyext` profile (release without LTO).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// pytest, pinned so that the suite runs the same way on every machine.
const PYTEST: &str = "pytest==9.0.2";
/// Network timeout of each pip request (s), so that a machine without the index gives up soon.
const PIP_TIMEOUT: &str = "30";

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Skips (prints why and returns) unless `ARKAD_REQUIRE_PYTHON=1`, which turns it into a failure.
fn skip(why: &str) {
    if std::env::var("ARKAD_REQUIRE_PYTHON").is_ok_and(|v| v == "1") {
        panic!("ARKAD_REQUIRE_PYTHON=1 but {why}");
    }
    println!("skipped: {why}");
}

fn run(cmd: &mut Command) -> Output {
    cmd.output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"))
}

fn show(out: &Output) -> String {
    format!(
        "{}\n--- stdout ---\n{}\n--- stderr ---\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

#[test]
fn pytest_suite() {
    let root = workspace();
    let base = root.join("target/python");
    let venv = base.join("venv");
    let python = venv.join("bin/python");
    if !python.exists() {
        let made = Command::new("python3")
            .args(["-m", "venv"])
            .arg(&venv)
            .output();
        match made {
            Ok(o) if o.status.success() => {}
            Ok(o) => return skip(&format!("python3 -m venv failed: {}", show(&o))),
            Err(e) => return skip(&format!("python3 not found: {e}")),
        }
    }
    let pip = |args: &[&str]| {
        let mut c = Command::new(&python);
        c.args([
            "-m",
            "pip",
            "--disable-pip-version-check",
            "--timeout",
            PIP_TIMEOUT,
            "--retries",
            "1",
        ])
        .args(args);
        c
    };
    // Every cargo build below (pip's through maturin, and the CLI's) gets its own target
    // directory and none of the outer cargo's flags (module docs).
    let in_own_target = |mut c: Command| -> Command {
        c.current_dir(&root)
            .env("CARGO_TARGET_DIR", base.join("cargo"))
            .env_remove("CARGO_BUILD_TARGET_DIR")
            .env_remove("RUSTFLAGS")
            .env_remove("CARGO_ENCODED_RUSTFLAGS");
        c
    };
    // pytest and numpy first: a failure here is the package index, not the package.
    let deps = run(pip(&["install", "-q", PYTEST, "numpy"]).current_dir(&root));
    if !deps.status.success() {
        return skip(&format!(
            "the package index is unreachable: {}",
            show(&deps)
        ));
    }
    // The README's install line; --force-reinstall because the version does not change
    // between builds.
    let install = run(&mut in_own_target(pip(&[
        "install",
        "-q",
        "--no-deps",
        "--force-reinstall",
        "./crates/arkad-py",
    ])));
    assert!(
        install.status.success(),
        "pip install ./crates/arkad-py failed: {}",
        show(&install)
    );
    // The `arkad` command of the same sources and profile, for the tests that compare the
    // package's answers with the command's (the outer cargo's binary may not be built).
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut build = Command::new(cargo);
    build.args([
        "build",
        "-q",
        "--profile",
        "pyext",
        "-p",
        "arkad-cli",
        "--bin",
        "arkad",
    ]);
    let cli = run(&mut in_own_target(build));
    assert!(
        cli.status.success(),
        "cargo build of arkad failed: {}",
        show(&cli)
    );
    let tests = run(Command::new(&python)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
        .arg(root.join("crates/arkad-py/tests"))
        .current_dir(&root)
        .env("ARKAD_BIN", base.join("cargo/pyext/arkad")));
    println!("{}", String::from_utf8_lossy(&tests.stdout));
    assert!(tests.status.success(), "pytest failed: {}", show(&tests));
}
