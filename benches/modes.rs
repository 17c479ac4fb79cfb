//! Criterion benchmarks of many modes (issue 27): 300 modes of 2,000 elements and 20 of
//! 10,000 on the seed span. Figures and the commands are in benches/README.md.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use vbi::samples::seed_mesh;
use vbi::BridgeSystem;
use vbi::{modes, ModeParams};

fn many_modes(c: &mut Criterion) {
    let mut g = c.benchmark_group("many_modes");
    g.sample_size(10);
    for (elements, count) in [(2_000, 300), (10_000, 20)] {
        let mesh = seed_mesh(elements);
        let sys = BridgeSystem::assemble(&mesh);
        let params = ModeParams {
            count,
            ..Default::default()
        };
        g.bench_function(format!("{elements}_elements_{count}_modes"), |b| {
            b.iter(|| modes::solve(black_box(&sys), &mesh, &params).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, many_modes);
criterion_main!(benches);
