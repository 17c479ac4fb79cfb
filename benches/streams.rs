//! Criterion benchmark of a traffic stream (issue 27): 30 seed half-cars 0.1 s apart on a
//! 20 m span (20 elements, dt = 1 ms, 72 km/h) in one run, against the 30 single crossings
//! one after another. A vehicle is carried only in its window on the road, so the stream
//! costs about what its vehicles on the deck cost. Figures in benches/README.md.

use criterion::{criterion_group, criterion_main, Criterion};
use vbi::{Case, CaseSource, Method, Scenario};

fn scenario(entries: &[f64]) -> Scenario {
    let cars: String = entries
        .iter()
        .map(|t| {
            format!(
                "[[vehicles]]\nmodel = \"half-car\"\npreset = \"seed-half-car\"\nentry_time = {t}\n"
            )
        })
        .collect();
    let text = format!(
        "[bridge]\nspans = [20.0]\nsupports = [\"pinned\", \"pinned\"]\nE = 207e9\nI = 0.174\n\
         mass_per_length = 20000.0\ndamping_per_length = 1750.0\nelements_per_span = 20\n\
         [run]\nspeed_kmh = 72.0\ndt = 0.001\nafter_exit = 0.0\nprobes = [10.0]\n{cars}"
    );
    let case = Case::parse(&text, CaseSource::File("stream.toml".into())).unwrap();
    vbi::scenario(&case, None).unwrap()
}

fn stream(c: &mut Criterion) {
    let entries: Vec<f64> = (0..30).map(|k| 0.1 * k as f64).collect();
    let stream = scenario(&entries);
    let single = scenario(&[0.0]);
    let mut g = c.benchmark_group("streams");
    g.sample_size(10);
    g.bench_function("30_half_cars_0.1_s_apart", |b| {
        b.iter(|| vbi::run(&stream, Method::Fe).unwrap())
    });
    g.bench_function("30_single_crossings", |b| {
        b.iter(|| {
            for _ in 0..30 {
                vbi::run(&single, Method::Fe).unwrap();
            }
        })
    });
    g.finish();
}

criterion_group!(benches, stream);
criterion_main!(benches);
