//! Defect 8: printing into a closed pipe (`reachrl robot --robot panda | head -1`) ends the
//! program quietly, as other command-line tools do, instead of panicking.

use std::process::Stdio;

use super::common::{reachrl, PLANAR2};

#[test]
fn a_closed_stdout_ends_the_program_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let commands: [&[&str]; 3] = [
        &["robot", "--robot", "panda"],
        &["fk", "--robot", "panda", "--q", "0,0,0,-1,0,1,0"],
        &["eval", "--robot", PLANAR2, "--samples", "2000", "--episodes", "4"],
    ];
    for args in commands {
        let mut c = reachrl(&dir.path().join("cache"));
        let mut child = c.args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        // The reader goes away before the first line is printed.
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked") && !stderr.contains("failed printing"), "{args:?}: {stderr}");
    }
}
