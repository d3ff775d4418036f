//! The Python package (`python/`): built as a wheel with maturin, installed into the Python
//! interpreter `REACHRL_PYTHON` names, and its own tests (`python/tests`) run there with pytest.
//! Without that variable the test skips visibly, unless `CI` is set: `.ci/run` makes a venv with
//! maturin, pytest, numpy, gymnasium, onnxruntime and tbparse and sets it. The program's binary is
//! passed as `REACHRL_BIN` (the TensorBoard test trains with it).

use std::path::Path;
use std::process::Command;

fn run(what: &str, cmd: &mut Command) {
    let out = cmd.output().unwrap_or_else(|e| panic!("{what}: cannot start: {e}"));
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{what} failed ({}):\n{text}", out.status);
    eprintln!(
        "{what}:\n{}",
        text.lines().rev().take(15).collect::<Vec<_>>().into_iter().rev().collect::<Vec<_>>().join("\n")
    );
}

#[test]
fn the_python_package_builds_installs_and_passes_its_tests() {
    let Some(python) = std::env::var_os("REACHRL_PYTHON") else {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI is set but REACHRL_PYTHON is not: .ci/run sets it to a venv's python with maturin and pytest"
        );
        eprintln!("SKIPPED: set REACHRL_PYTHON to a Python with maturin, pytest, numpy and gymnasium to test python/");
        return;
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let wheels = tempfile::tempdir().unwrap();
    run(
        "maturin build",
        Command::new(&python)
            .args(["-m", "maturin", "build", "--release", "--quiet", "--manifest-path", "python/Cargo.toml", "--out"])
            .arg(wheels.path())
            .current_dir(root),
    );
    let wheel = std::fs::read_dir(wheels.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|x| x == "whl"))
        .expect("maturin wrote a wheel");
    let name = wheel.file_name().unwrap().to_string_lossy().into_owned();
    assert!(name.contains("abi3"), "{name}: an abi3 wheel (one for every Python ≥ 3.9)");
    run(
        "pip install",
        Command::new(&python).args(["-m", "pip", "install", "--quiet", "--force-reinstall", "--no-deps"]).arg(&wheel),
    );
    // Run from the tests' folder, so `import reachrl` is the installed wheel, not the sources.
    run(
        "pytest",
        Command::new(&python)
            .args(["-m", "pytest", "-q", "-rs", "."])
            .env("REACHRL_BIN", env!("CARGO_BIN_EXE_reachrl"))
            .current_dir(root.join("python/tests")),
    );
}
