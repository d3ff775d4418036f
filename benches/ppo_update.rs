//! Criterion bench of the PPO update: one epoch over a 100 × 1000-sample rollout (Panda reach
//! sizes, minibatch 2048) on 1 and 2 threads. `reachrl bench --ppo` prints the 10-epoch figure.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use reachrl::bench::UpdateBench;

fn update(c: &mut Criterion) {
    let mut g = c.benchmark_group("ppo update");
    g.throughput(Throughput::Elements(100_000));
    g.sample_size(10);
    for threads in [1, 2] {
        let mut b = UpdateBench::new(100, 1000, 1, 2048, threads);
        g.bench_function(format!("1 epoch, 100k samples, {threads} threads"), |bench| bench.iter(|| b.run()));
    }
    g.finish();
}

criterion_group!(benches, update);
criterion_main!(benches);
