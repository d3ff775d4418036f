//! A run says the precision it really trains in, and resumes on the machine that wrote it, as
//! often as it is stopped: a bf16 run on a processor without bf16 units trains bf16 in software,
//! and its config, checkpoints and every resume agree on bf16.

use reachrl::policy::matmul::{Kernel, Precision};
use reachrl::train::Trainer;

use super::common::{cache, Tiny};

#[test]
fn a_bf16_run_resumes_again_and_again_in_bf16() {
    let kernel = Precision::Bf16.kernel();
    reachrl::host::ran_on(true, &format!("bf16 resumes on {}", kernel.name()));
    assert_eq!(kernel.precision(), Precision::Bf16, "bf16 never quietly becomes fp32");
    let dir = tempfile::tempdir().unwrap();
    let tiny = Tiny::new().set("total_steps", "1600");
    let cfg = reachrl::config::TrainConfig { precision: Some(Precision::Bf16), ..tiny.config() };
    let run = dir.path().join("tiny");
    let mut t = Trainer::create(cfg, dir.path(), Some(&cache(dir.path()))).unwrap();
    t.run(Some(1), false).unwrap();
    drop(t);
    for iteration in 2..=4 {
        let mut t = Trainer::resume(&run, Some(&cache(dir.path()))).expect("resumes in bf16");
        assert_eq!((t.policy.cfg.precision, t.policy.ac.kernel), (Some(Precision::Bf16), kernel));
        t.run(Some(1), false).unwrap();
        assert_eq!(t.policy.trained.iteration, iteration);
        let latest = std::fs::read_to_string(run.join("checkpoints/latest")).unwrap();
        let json = std::fs::read_to_string(run.join("checkpoints").join(latest.trim()).join("trainer.json")).unwrap();
        assert!(json.contains(r#""precision": "bf16""#) || json.contains(r#""precision":"bf16""#), "{json}");
    }
    assert!(std::fs::read_to_string(run.join("config.toml")).unwrap().contains("precision = \"bf16\""));
}

#[test]
fn the_software_kernel_computes_bf16_products() {
    use reachrl::policy::matmul::{gemm, View};
    // 1 + 2⁻⁹ rounds to 1 in bf16: the product of the rounded operands is 1, fp32's is not.
    let (a, b) = ([1.0 + 2f32.powi(-9)], [1.0f32]);
    let (mut soft, mut full) = ([0.0f32], [0.0f32]);
    gemm(Kernel::Bf16Software, 1.0, View::rows(&a, 1, 1), View::rows(&b, 1, 1), 0.0, &mut soft);
    gemm(Kernel::Fp32, 1.0, View::rows(&a, 1, 1), View::rows(&b, 1, 1), 0.0, &mut full);
    assert_eq!((soft[0], full[0]), (1.0, a[0]));
}

/// Exact resume stores the curriculum's f64 figures in `trainer.json`: JSON must give back the
/// very same numbers (the parser's correctly rounded mode), on values like the one that once
/// came back one unit in the last place off.
#[test]
fn json_gives_back_every_f64_exactly() {
    let mut x = 0x9e37_79b9_7f4a_7c15u64;
    let mut values = vec![47.653481957968324f64, 39.95686904527247, 1e-300, 5e-324, f64::MAX];
    for _ in 0..20_000 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        values.push(f64::from_bits(x >> 2) % 1e6);
    }
    for v in values.into_iter().filter(|v| v.is_finite()) {
        let back: f64 = serde_json::from_str(&serde_json::to_string(&v).unwrap()).unwrap();
        assert_eq!(back.to_bits(), v.to_bits(), "{v:?} came back as {back:?}");
    }
}
