//! The results shipped in `results/` load and evaluate without retraining: the README's main
//! command on the best shipped Panda agent reproduces the figures stored beside it, with
//! Agents 5 and 6 on the same test episodes; the shipped sweeps rebuild their tables.

use std::process::Command;

const EXE: &str = env!("CARGO_BIN_EXE_reachrl");

#[test]
fn the_readme_main_command_evaluates_the_best_shipped_panda_agent_beside_agents_5_and_6() {
    let run = format!("{}/results/best/panda-reach", env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    assert!(readme.contains("cargo run --release -- eval --checkpoint results/best/panda-reach --switching --baseline"));
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("eval.json");
    let out = Command::new(EXE)
        .args(["eval", "--checkpoint", &run, "--switching", "--baseline", "--json"])
        .arg(&json)
        .args(["--cache-dir"])
        .arg(dir.path().join("cache"))
        .output()
        .unwrap();
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{stderr}");
    for agent in ["3", "3/Sw", "5", "6"] {
        assert!(
            stdout.lines().any(|l| l.starts_with(&format!("| panda | {agent} "))),
            "no row for agent {agent}:\n{stdout}"
        );
    }
    // The figures stored when the run finished, evaluated again now (the bf16 products may run
    // on other matrix units here, so allow a few episodes either way).
    let stored: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{run}/eval.json")).unwrap()).unwrap();
    let now: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    for part in ["policy", "switching"] {
        for key in ["sr_1cm", "sr_5cm"] {
            let (a, b) = (stored[part][key].as_f64().unwrap(), now[part][key].as_f64().unwrap());
            assert!((a - b).abs() <= 0.01, "{part} {key}: stored {a}, now {b}");
        }
    }
}

/// `report` with `args` (run from the repository root, writing to a temporary folder) rebuilds
/// the committed `tables`: every line after the first (which names the runs directory as given).
fn report_rebuilds(args: &[&str], tables: &str) {
    let root = env!("CARGO_MANIFEST_DIR");
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(EXE)
        .current_dir(root)
        .arg("report")
        .args(args)
        .arg("--out")
        .arg(dir.path().join("report"))
        .arg("--cache-dir")
        .arg(dir.path().join("cache"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let body = |text: String| text.lines().skip(1).map(str::to_owned).collect::<Vec<_>>();
    let rebuilt = body(std::fs::read_to_string(dir.path().join("report/tables.md")).unwrap());
    let committed = body(std::fs::read_to_string(format!("{root}/{tables}")).unwrap());
    for (i, (a, b)) in committed.iter().zip(&rebuilt).enumerate() {
        assert_eq!(a, b, "{tables} line {}: committed vs rebuilt", i + 2);
    }
    assert_eq!(committed.len(), rebuilt.len(), "{tables}: line count");
}

/// `reachrl report --runs-dir results/sweep --best-dir results/best` rebuilds, from the shipped
/// files alone, the tables committed beside them (`results/sweep/tables.md`; after shipping runs,
/// rebuild it with the same command and copy the report's `tables.md` there).
#[test]
fn the_shipped_runs_rebuild_the_committed_tables() {
    report_rebuilds(&["--runs-dir", "results/sweep", "--best-dir", "results/best"], "results/sweep/tables.md");
}

/// `reachrl report --profile thesis-code --runs-dir results/thesis-code --seeds-dir
/// results/thesis-code-seeds` rebuilds the tables of the runs trained under the thesis-code
/// profile (`results/thesis-code/tables.md`), each cell default (`results/sweep`) / thesis-code
/// / thesis, mean ± half the range where a run has further seeds.
#[test]
fn the_thesis_code_runs_rebuild_their_committed_tables() {
    report_rebuilds(
        &["--profile", "thesis-code", "--runs-dir", "results/thesis-code", "--seeds-dir", "results/thesis-code-seeds"],
        "results/thesis-code/tables.md",
    );
}

/// `docs/thesis_tables.md` ends with `results/sweep/tables.md`'s tables under "## The tables"
/// (all but its title and first line), so the page cannot fall behind a rebuilt report.
#[test]
fn the_tables_page_shows_the_committed_tables() {
    let root = env!("CARGO_MANIFEST_DIR");
    let page = std::fs::read_to_string(format!("{root}/docs/thesis_tables.md")).unwrap();
    let tables = std::fs::read_to_string(format!("{root}/results/sweep/tables.md")).unwrap();
    let shown = page.split_once("\n## The tables\n").expect("docs/thesis_tables.md has \"## The tables\"").1;
    let lines = |text: &str, skip: usize| {
        let mut l: Vec<String> = text.lines().skip(skip).map(|l| l.trim_end().to_owned()).collect();
        while l.last().is_some_and(|l| l.is_empty()) {
            l.pop();
        }
        l
    };
    let (shown, committed) = (lines(shown, 1), lines(&tables, 4));
    for (i, (a, b)) in shown.iter().zip(&committed).enumerate() {
        assert_eq!(a, b, "docs/thesis_tables.md's tables, line {} after the heading: copy results/sweep/tables.md's lines after its first four there", i + 2);
    }
    assert_eq!(shown.len(), committed.len(), "docs/thesis_tables.md's tables: line count");
}
