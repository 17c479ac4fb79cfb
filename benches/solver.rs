//! Criterion benchmarks: assembly, modes, and coupled crossings (per-step cost from runs of a
//! known number of steps). Figures and the commands are in benches/README.md.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use vbi::assembly::BridgeSystem;
use vbi::coupled::{simulate, RunParams};
use vbi::mesh::{Mesh, Section};
use vbi::modes::{self, ModeParams};
use vbi::road::Road;
use vbi::support::Support;
use vbi::vehicle::{HalfCar, MovingForce, Vehicle};

const SEED: Section = Section {
    ei: 207e9 * 0.174,
    mass: 20_000.0,
    damping: 1750.0,
};

fn seed_mesh(n: usize) -> Mesh {
    Mesh::uniform(&[100.0], &[Support::Pinned, Support::Pinned], SEED, n)
}

fn assembly(c: &mut Criterion) {
    let mut g = c.benchmark_group("assembly");
    for n in [100, 1_000, 10_000] {
        let mesh = seed_mesh(n);
        g.bench_with_input(BenchmarkId::from_parameter(n), &mesh, |b, m| {
            b.iter(|| BridgeSystem::assemble(black_box(m)))
        });
    }
    g.finish();
}

fn modes_2000(c: &mut Criterion) {
    let mesh = seed_mesh(2_000);
    let sys = BridgeSystem::assemble(&mesh);
    let mut g = c.benchmark_group("modes");
    g.sample_size(10);
    g.bench_function("2000_elements_10_modes", |b| {
        b.iter(|| modes::solve(&sys, &mesh, &ModeParams::default()).unwrap())
    });
    g.finish();
}

/// Full seed crossing: half-car, 100 elements, dt = 1 ms, 72 km/h (5,150 steps).
fn seed_crossing(c: &mut Criterion) {
    let mesh = seed_mesh(100);
    let sys = BridgeSystem::assemble(&mesh);
    let mut g = c.benchmark_group("seed_crossing");
    g.sample_size(20);
    for (name, v) in [
        ("half_car", Vehicle::HalfCar(HalfCar::seed())),
        (
            "moving_force",
            Vehicle::MovingForce(MovingForce {
                loads: vec![21_300.0],
                offsets: vec![0.0],
            }),
        ),
    ] {
        let veh = v.build(9.81);
        let p = RunParams {
            speed: 20.0,
            dt: 1e-3,
            probes: vec![50.0],
            ..Default::default()
        };
        g.bench_function(name, |b| {
            b.iter(|| simulate(&mesh, &sys, &veh, &Road::Smooth, &p).unwrap())
        });
    }
    g.finish();
}

/// Coupled half-car runs of 515 steps (dt = 10 ms) on growing meshes: time / 515 = per step.
fn steps_515(c: &mut Criterion) {
    let veh = Vehicle::HalfCar(HalfCar::seed()).build(9.81);
    let mut g = c.benchmark_group("half_car_515_steps");
    g.sample_size(10);
    for n in [100, 1_000, 10_000] {
        let mesh = seed_mesh(n);
        let sys = BridgeSystem::assemble(&mesh);
        let p = RunParams {
            speed: 20.0,
            dt: 1e-2,
            probes: vec![50.0],
            ..Default::default()
        };
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| simulate(&mesh, &sys, &veh, &Road::Smooth, &p).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, assembly, modes_2000, seed_crossing, steps_515);
criterion_main!(benches);
