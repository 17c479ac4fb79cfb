//! Criterion benchmarks of fine meshes (issue 27): the seed half-car crossing as `vbi simulate`
//! runs it (the crossing, then the quasi-static pass for the DAFs) at 1,000, 10,000 and 100,000
//! elements, at 720 km/h (516 steps) so that a sample is seconds, not a minute (at 100,000 a
//! sample is two minutes: `-- --test` runs each once). Figures in benches/README.md, "Fine
//! meshes (issue 27)", "Fine meshes, third pass" and "fourth pass".

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use vbi::{Case, CaseSource, Method, SEED_CASE};

/// The embedded seed case with `elements` per span at 720 km/h.
fn seed_case(elements: usize) -> Case {
    let text = SEED_CASE
        .replace(
            "elements_per_span = 100",
            &format!("elements_per_span = {elements}"),
        )
        .replace("speed_kmh = 72.0", "speed_kmh = 720.0");
    Case::parse(&text, CaseSource::Embedded).expect("the seed case with another mesh is valid")
}

fn seed_half_car(c: &mut Criterion) {
    let mut g = c.benchmark_group("fine_mesh_seed_half_car");
    g.sample_size(10);
    for n in [1_000, 10_000, 100_000] {
        let sc = vbi::scenario(&seed_case(n), None).unwrap();
        g.bench_with_input(BenchmarkId::from_parameter(n), &sc, |b, sc| {
            b.iter(|| {
                let r = vbi::run(sc, Method::Fe).unwrap();
                let qs = vbi::crossing::quasi_static_extremes(sc).unwrap();
                (r, qs)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, seed_half_car);
criterion_main!(benches);
