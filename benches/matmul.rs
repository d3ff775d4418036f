//! Criterion bench of the networks' matrix products at the PPO chunk's shapes (256 rows,
//! 3 × 128 hidden): forward `X·Wᵀ`, the weight gradient `dZᵀ·X` and the input gradient `dZ·W`,
//! on every kernel this processor has. `reachrl bench --ppo` times the whole update.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use reachrl::policy::matmul::{gemm, Kernel, View};

fn products(c: &mut Criterion) {
    let (rows, width) = (256, 128);
    let x: Vec<f32> = (0..rows * width).map(|i| ((i * 37 % 101) as f32 - 50.0) / 50.0).collect();
    let w: Vec<f32> = (0..width * width).map(|i| ((i * 53 % 97) as f32 - 48.0) / 480.0).collect();
    let mut out = vec![0.0; rows * width];
    let mut g = c.benchmark_group("matmul 256×128·128×128");
    g.throughput(Throughput::Elements((2 * rows * width * width) as u64));
    for kernel in [Kernel::Fp32, Kernel::Avx512Bf16, Kernel::Amx].into_iter().filter(|k| k.available()) {
        let (xv, wv) = (View::rows(&x, rows, width), View::rows(&w, width, width));
        g.bench_function(format!("forward X·Wᵀ, {}", kernel.name()), |b| {
            b.iter(|| gemm(kernel, 1.0, xv, wv.t(), 0.0, &mut out))
        });
        let mut gw = vec![0.0; width * width];
        g.bench_function(format!("weight gradient dZᵀ·X, {}", kernel.name()), |b| {
            b.iter(|| gemm(kernel, 1.0, xv.t(), xv, 1.0, &mut gw))
        });
        g.bench_function(format!("input gradient dZ·W, {}", kernel.name()), |b| {
            b.iter(|| gemm(kernel, 1.0, xv, wv, 0.0, &mut out))
        });
    }
    g.finish();
}

criterion_group!(benches, products);
criterion_main!(benches);
