//! Defect 2: divergence stops the run with a clear error and leaves `latest` at the newest
//! finite checkpoint; evaluation and export refuse non-finite weights; a NaN distance never
//! indexes anything.

use std::collections::HashMap;
use std::path::Path;

use reachrl::io::tensors::{write_tensors, OwnedTensor, TensorFile};
use reachrl::train::Trainer;

use super::common::{cache, reachrl, trained, within, Tiny, LIMIT};

/// The parameters of the checkpoint `latest` names.
fn latest_params(run: &Path) -> Vec<f32> {
    let latest = std::fs::read_to_string(run.join("checkpoints/latest")).unwrap();
    let model = TensorFile::read(&run.join("checkpoints").join(latest.trim()).join("model.safetensors")).unwrap();
    let n = model.shape("params").unwrap()[0];
    model.f32("params", &[n]).unwrap()
}

#[test]
fn a_huge_learning_rate_stops_the_run_and_keeps_the_last_finite_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let cfg = Tiny::new().set("learning_rate", "100.0").set("total_steps", "40000").config();
    let mut t = Trainer::create(cfg, dir.path(), Some(&cache)).unwrap();
    let e = t.run(None, false).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("diverged at iteration") && e.contains("stays `latest`"), "no divergence error: {e:?}");
    let run = dir.path().join("tiny");
    if run.join("checkpoints/latest").exists() {
        assert!(latest_params(&run).iter().all(|v| v.is_finite()), "latest holds non-finite weights");
    }
}

#[test]
fn an_initial_log_std_of_100_is_refused() {
    for v in ["100.0", "-100.0"] {
        let text = Tiny::new().set("log_std_init", v).text().to_owned();
        let e = reachrl::config::TrainConfig::parse(&text, Path::new("tiny.toml")).err().map(|e| e.to_string());
        assert!(e.as_ref().is_some_and(|e| e.contains("ppo.log_std_init")), "log_std_init = {v}: {e:?}");
    }
}

/// A finished one-iteration run whose newest (and only) checkpoint has NaN weights.
fn nan_checkpoint(dir: &Path) -> std::path::PathBuf {
    let run = trained(Tiny::new().set("keep", "1"), dir, 1);
    let latest = std::fs::read_to_string(run.join("checkpoints/latest")).unwrap();
    let path = run.join("checkpoints").join(latest.trim()).join("model.safetensors");
    let model = TensorFile::read(&path).unwrap();
    let meta: HashMap<String, String> = model.metadata().unwrap();
    let tensors: Vec<OwnedTensor> = ["params", "adam.m", "adam.v"]
        .iter()
        .map(|name| {
            let n = model.shape(name).unwrap()[0];
            let mut v = model.f32(name, &[n]).unwrap();
            if *name == "params" {
                v.iter_mut().for_each(|x| *x = f32::NAN);
            }
            OwnedTensor::f32(name, vec![n], &v)
        })
        .collect();
    write_tensors(&path, &tensors, meta).unwrap();
    run
}

#[test]
fn export_and_eval_refuse_a_checkpoint_of_nan_weights() {
    let dir = tempfile::tempdir().unwrap();
    let run = nan_checkpoint(dir.path());
    let cache = cache(dir.path());
    let onnx = dir.path().join("actor.onnx");
    let mut c = reachrl(&cache);
    c.args(["export", "--checkpoint"]).arg(&run).arg("--onnx").arg(&onnx);
    let ran = within(c, LIMIT);
    assert!(!ran.success() && ran.stderr.contains("tensor 'params' holds NaN"), "{}", ran.stderr);
    assert!(!onnx.exists(), "no NaN model written");
    let mut c = reachrl(&cache);
    c.args(["eval", "--episodes", "8", "--failures", "--checkpoint"]).arg(&run);
    let ran = within(c, LIMIT);
    assert!(!ran.success() && ran.stderr.contains("tensor 'params' holds NaN"), "{}", ran.stderr);
    assert!(!ran.stderr.contains("panicked"), "{}", ran.stderr);
    let e = Trainer::resume(&run, Some(&cache)).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("tensor 'params' holds NaN"), "resume: {e:?}");
}
