//! Property tests (proptest) over random meshes, sections and loads.

use proptest::prelude::*;
use vbi::assembly::BridgeSystem;
use vbi::coupled::{simulate, RunParams};
use vbi::factor::SpdFactor;
use vbi::mesh::{Mesh, Section};
use vbi::road::Road;
use vbi::support::Support;
use vbi::vehicle::{MovingForce, Vehicle};

/// A random mesh: element lengths, sections, and supports at both ends.
fn mesh_strategy() -> impl Strategy<Value = Mesh> {
    (2usize..12)
        .prop_flat_map(|n| {
            (
                prop::collection::vec(0.5f64..5.0, n),
                prop::collection::vec((1e6f64..1e10, 1e2f64..1e4, 0.0f64..1e3), n),
                prop::sample::select(vec![
                    Support::Pinned,
                    Support::Fixed,
                    Support::Elastic {
                        vertical: 1e8,
                        rotational: 1e7,
                    },
                ]),
                prop::sample::select(vec![Support::Pinned, Support::Fixed, Support::Free]),
            )
        })
        .prop_map(|(lengths, secs, a, b)| {
            let mut nodes = vec![0.0];
            for l in &lengths {
                nodes.push(nodes.last().unwrap() + l);
            }
            let sections = secs
                .into_iter()
                .map(|(ei, mass, damping)| Section { ei, mass, damping })
                .collect();
            let last = nodes.len() - 1;
            Mesh {
                nodes,
                sections,
                supports: vec![(0, a), (last, b)],
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn assembled_matrices_are_symmetric_and_definite(mesh in mesh_strategy()) {
        let sys = BridgeSystem::assemble(&mesh);
        let n = sys.size();
        for a in [&sys.m, &sys.k, &sys.c] {
            for i in 0..n {
                for j in 0..n {
                    prop_assert_eq!(sys.entry(a, i, j), sys.entry(a, j, i));
                }
            }
        }
        prop_assert!(SpdFactor::new(&sys, &sys.m).is_ok(), "M not positive definite");
        // K is positive definite when the supports restrain rigid motion; pinned–free leaves the
        // rotation about the pin, which the structural check names
        match (mesh.supports[0].1, mesh.supports[1].1) {
            (Support::Pinned, Support::Free) => prop_assert!(mesh.rigid_body_mode().is_some()),
            _ => {
                prop_assert!(mesh.rigid_body_mode().is_none());
                prop_assert!(SpdFactor::new(&sys, &sys.k).is_ok(), "K not positive definite");
            }
        }
    }

    #[test]
    fn moving_force_response_is_linear_in_the_loads(scale in 0.1f64..10.0, speed in 5.0f64..40.0) {
        let mesh = Mesh::uniform(&[30.0], &[Support::Pinned, Support::Pinned], Section { ei: 1e9, mass: 5e3, damping: 100.0 }, 12);
        let sys = BridgeSystem::assemble(&mesh);
        let p = RunParams { speed, dt: 2e-3, probes: vec![11.0], ..Default::default() };
        let run = |loads: Vec<f64>| {
            let v = Vehicle::MovingForce(MovingForce { loads, offsets: vec![0.0, 2.5] }).build(9.81);
            simulate(&mesh, &sys, &v, &Road::Smooth, &p).unwrap().probe_deflection[0].clone()
        };
        let a = run(vec![1e4, 2e4]);
        let b = run(vec![1e4 * scale, 2e4 * scale]);
        let peak = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (x, y) in a.iter().zip(&b) {
            prop_assert!((y - scale * x).abs() <= 1e-11 * scale * peak);
        }
    }

    #[test]
    fn a_damped_bridge_never_gains_energy_in_free_vibration(c in 10.0f64..5e3, load in 1e4f64..1e6) {
        let mesh = Mesh::uniform(&[40.0], &[Support::Pinned, Support::Pinned], Section { ei: 5e9, mass: 8e3, damping: c }, 16);
        let sys = BridgeSystem::assemble(&mesh);
        let p = RunParams { speed: 30.0, dt: 2e-3, after_exit: 2.0, probes: vec![20.0], record_energy: true, ..Default::default() };
        let v = Vehicle::MovingForce(MovingForce { loads: vec![load], offsets: vec![0.0] }).build(9.81);
        let r = simulate(&mesh, &sys, &v, &Road::Smooth, &p).unwrap();
        let start = (r.t_exit / r.dt).ceil() as usize + 1;
        for w in r.energy[start..].windows(2) {
            // average acceleration dissipates exactly ẏᵀCẏ-weighted energy each step; allow round-off
            prop_assert!(w[1] <= w[0] * (1.0 + 1e-12), "energy rose from {} to {}", w[0], w[1]);
        }
    }
}
