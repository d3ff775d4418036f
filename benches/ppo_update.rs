//! Criterion bench of the PPO update: one epoch over a 100 × 1000-sample rollout (Panda reach
//! sizes, minibatch 2048) on 1 and 2 threads, in fp32 and bf16. `reachrl bench --ppo` prints the 10-epoch figure.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use reachrl::bench::UpdateBench;
use reachrl::policy::matmul::Precision;

fn update(c: &mut Criterion) {
    let mut g = c.benchmark_group("ppo update");
    g.throughput(Throughput::Elements(100_000));
    g.sample_size(10);
    for precision in [Precision::Fp32, Precision::Bf16] {
        for threads in [1, 2] {
            let mut b = UpdateBench::new(100, 1000, 1, 2048, threads, precision);
            let name = format!("1 epoch, 100k samples, {threads} threads, {}", precision.kernel().name());
            g.bench_function(name, |bench| bench.iter(|| b.run()));
        }
    }
    g.finish();
}

criterion_group!(benches, update);
criterion_main!(benches);
