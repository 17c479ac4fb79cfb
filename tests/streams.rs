//! Traffic streams (issue 27): a vehicle is carried in the coupled system, and recorded, only
//! while it is on the road (its window: from its front axle reaching the road, `approach_m`
//! before its entry end, to its last axle leaving it, plus `after_exit`).
//!
//! Two independent checks: moving forces on a linear bridge superpose exactly, so a stream of
//! them equals the single crossings shifted by their entry times; and three half-cars that
//! overlap on the deck give the numbers the all-vehicles-carried solve gave before the change
//! (`tests/golden/stream3.txt`, written by that code at commit f6c35f9 with
//! `VBI_WRITE_GOLDEN=1`).

use vbi::{Case, CaseSource, Method, ModalDamping, ModeSelection, RunResult};

/// The 20 m span of tests/method_matrix.rs (the seed section, 20 elements) and `vehicles`.
fn case(vehicles: &str, after_exit: f64) -> String {
    format!(
        "[bridge]\nspans = [20.0]\nsupports = [\"pinned\", \"pinned\"]\nE = 207e9\nI = 0.174\n\
         mass_per_length = 20000.0\ndamping_per_length = 1750.0\nelements_per_span = 20\n\
         [road]\nprofile = \"smooth\"\n[run]\nspeed_kmh = 72.0\ndt = 0.001\nafter_exit = {after_exit}\n\
         probes = [10.0, 5.0]\n{vehicles}"
    )
}

fn run(text: &str, method: Method) -> RunResult {
    let case = Case::parse(text, CaseSource::File("stream.toml".into())).unwrap();
    let sc = vbi::scenario(&case, None).unwrap();
    vbi::run(&sc, method).unwrap()
}

fn half_cars(entries: &[f64]) -> String {
    entries
        .iter()
        .map(|t| format!("[[vehicles]]\nmodel = \"half-car\"\npreset = \"seed-half-car\"\nentry_time = {t}\n"))
        .collect()
}

fn fe_modal() -> Method {
    Method::FeModal {
        modes: ModeSelection::Count(16),
        damping: ModalDamping::Projected,
    }
}

/// The numbers the golden keeps of a run: probe deflections and every vehicle DOF's z and
/// z̈ every 50th step (by the run's step index), the tyre forces, the deflection envelope.
fn digest(r: &RunResult, label: &str) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    let steps = r.timeline.times.len();
    for (k, w) in r.probes.deflection.iter().enumerate() {
        for i in (0..steps).step_by(50) {
            out.push((format!("{label} w{k} {i}"), w[i]));
        }
    }
    for (i, v) in r.deck.max_abs_deflection.iter().enumerate() {
        out.push((format!("{label} env {i}"), *v));
    }
    let vh = &r.vehicles;
    for d in 0..vh.names.len() {
        for i in (0..steps).step_by(50) {
            if let Some(j) = vehicle_index(r, d, i) {
                out.push((
                    format!("{label} z {} {i}", vh.names[d]),
                    vh.displacement[d][j],
                ));
                out.push((
                    format!("{label} zdd {} {i}", vh.names[d]),
                    vh.acceleration[d][j],
                ));
            }
        }
    }
    for a in 0..vh.axle_names.len() {
        for i in (0..steps).step_by(50) {
            if let Some(j) = axle_index(r, a, i) {
                out.push((
                    format!("{label} f {} {i}", vh.axle_names[a]),
                    vh.contact_force[a][j],
                ));
            }
        }
    }
    out
}

/// Where step `i` of DOF `d`'s vehicle is in its history (`None`: not recorded then).
fn vehicle_index(r: &RunResult, d: usize, i: usize) -> Option<usize> {
    let vh = &r.vehicles;
    let first = vh.first_step[vh.dofs[d].0];
    i.checked_sub(first)
        .filter(|&j| j < vh.displacement[d].len())
}

fn axle_index(r: &RunResult, a: usize, i: usize) -> Option<usize> {
    let vh = &r.vehicles;
    let first = vh.first_step[vh.axle_vehicle[a]];
    i.checked_sub(first)
        .filter(|&j| j < vh.contact_force[a].len())
}

const GOLDEN: &str = "tests/golden/stream3.txt";

/// The golden's values by key.
fn golden() -> std::collections::HashMap<String, f64> {
    std::fs::read_to_string(GOLDEN)
        .unwrap()
        .lines()
        .map(|l| {
            let (k, v) = l.rsplit_once(' ').unwrap();
            (k.to_string(), v.parse().unwrap())
        })
        .collect()
}

/// The worst difference of `label`'s numbers from the golden, relative to the largest
/// magnitude of its group (w, env, z, zdd, f); every key of the run is in the golden.
fn worst(r: &RunResult, label: &str) -> f64 {
    let g = golden();
    let group = |k: &str| {
        k.split(' ')
            .nth(1)
            .unwrap()
            .trim_end_matches(char::is_numeric)
            .to_string()
    };
    let mut scale = std::collections::HashMap::<String, f64>::new();
    for (k, v) in &g {
        if k.starts_with(&format!("{label} ")) {
            let e = scale.entry(group(k)).or_insert(0.0);
            *e = e.max(v.abs());
        }
    }
    let mut worst = 0.0f64;
    let d = digest(r, label);
    assert!(d.len() > 1000, "{}", d.len());
    for (k, v) in d {
        let old = *g.get(&k).unwrap_or_else(|| panic!("{k} not in the golden"));
        worst = worst.max((v - old).abs() / scale[&group(&k)]);
    }
    worst
}

#[test]
fn three_half_cars_give_the_all_vehicles_carried_numbers() {
    let text = case(&half_cars(&[0.0, 0.3, 0.6]), 0.2);
    // direct FE: the same products in the same order, the blocks' inverses by the same LU
    let fe = worst(&run(&text, Method::Fe), "fe");
    assert!(fe <= 1e-12, "fe {fe:e}");
    // fe-modal eliminates only the carried vehicles' DOFs (a smaller LU)
    let fm = worst(&run(&text, fe_modal()), "fe-modal");
    assert!(fm <= 1e-12, "fe-modal {fm:e}");
    // the modal method still integrates every vehicle; it keeps them in their windows
    let mo = worst(&run(&text, Method::Modal { modes: 8 }), "modal");
    assert_eq!(mo, 0.0, "modal {mo:e}");
}

#[test]
fn a_vehicle_is_kept_only_in_its_window() {
    let r = run(&case(&half_cars(&[0.0, 0.3, 0.6]), 0.2), Method::Fe);
    let vh = &r.vehicles;
    // entry k at 0.3 k s = 300 k steps of 1 ms; kept from the step before (one early)
    assert_eq!(vh.first_step, [0, 299, 599]);
    let steps = r.timeline.times.len() - 1;
    // the last car's window ends with the run; each ends (20 m + its 2.987 m) / 20 m/s
    // + after_exit = 1.34935 s after its entry, at step ceil(1349.35) past it
    for (k, &first) in vh.first_step.iter().enumerate() {
        let d = vh.dofs.iter().position(|(v, _)| *v == k).unwrap();
        let last = first + vh.displacement[d].len() - 1;
        let entry = 300 * k;
        assert!(last <= steps);
        assert!(
            last >= entry + 1349 && last <= entry + 1351,
            "{k}: {first}..{last}"
        );
    }
    assert_eq!(steps, 600 + 1350);
}

mod moving_forces {
    use vbi::{
        simulate, simulate_prepared, BridgeSystem, Direction, Mesh, MovingForce, Placement,
        PreparedBridge, Road, RunParams, Section, Support, Traffic, Vehicle,
    };

    /// dt = 2⁻¹⁰ s: the entry times are multiples of it, so the shifted grids coincide.
    const DT: f64 = 1.0 / 1024.0;

    fn params(after_exit: f64) -> RunParams {
        RunParams {
            speed: 25.0,
            dt: DT,
            after_exit,
            probes: vec![10.0, 5.0],
            snapshot_every: 1,
            ..Default::default()
        }
    }

    /// A stream of moving forces on a linear bridge is the sum of the single crossings, each
    /// shifted by its entry time (superposition), in the deflection histories and in the
    /// envelope, while the stream carries only the forces on the road.
    #[test]
    fn a_stream_of_forces_is_the_single_crossings_superposed() {
        let section = Section {
            ei: 207e9 * 0.174,
            mass: 20_000.0,
            damping: 1750.0,
            beam: Default::default(),
        };
        let mesh = Mesh::uniform(&[20.0], &[Support::Pinned, Support::Pinned], section, 20);
        let sys = BridgeSystem::assemble(&mesh);
        let loads = [1.0e5, 8.0e4, 6.0e4, 1.2e5, 9.0e4, 7.0e4];
        // 0.2 s apart (205 steps): two or three forces on the 20 m deck at 25 m/s at once
        let gap = 205;
        let force = |p: f64| {
            Vehicle::MovingForce(MovingForce {
                loads: vec![p],
                offsets: vec![0.0],
            })
            .build(9.81)
        };
        let placed: Vec<_> = loads
            .iter()
            .enumerate()
            .map(|(k, &p)| {
                let entry_time = (k * gap) as f64 * DT;
                let direction = Direction::LeftToRight;
                (
                    force(p),
                    Placement {
                        entry_time,
                        direction,
                    },
                )
            })
            .collect();
        let traffic = Traffic::new(&placed);
        let p = params(0.3);
        let prep = PreparedBridge::new(&mesh, &sys, &p, 1 + loads.len()).unwrap();
        let stream = simulate_prepared(&prep, &traffic, &Road::Smooth, &p).unwrap();
        let steps = stream.timeline.times.len();
        let singles: Vec<_> = loads
            .iter()
            .map(|&l| {
                let long = steps as f64 * DT;
                simulate(&mesh, &sys, &force(l), &Road::Smooth, &params(long)).unwrap()
            })
            .collect();
        // Σ_k u_k(t − t_k), u_k = 0 before its entry
        let sum = |get: &dyn Fn(&vbi::RunResult, usize) -> f64, j: usize| -> f64 {
            (0..loads.len())
                .filter_map(|k| j.checked_sub(k * gap).map(|i| get(&singles[k], i)))
                .sum()
        };
        for probe in 0..2 {
            let w = &stream.probes.deflection[probe];
            let scale = w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let worst = (0..steps)
                .map(|j| (w[j] - sum(&|r, i| r.probes.deflection[probe][i], j)).abs() / scale)
                .fold(0.0, f64::max);
            assert!(worst < 1e-10, "probe {probe}: {worst:e}");
        }
        // the envelope: max over time of |Σ| at every envelope point, from the singles' fields
        let env = &stream.deck.max_abs_deflection;
        let scale = env.iter().fold(0.0f64, |m, v| m.max(*v));
        for (x, &e) in env.iter().enumerate() {
            let superposed = (0..steps)
                .map(|j| sum(&|r, i| r.snapshots.deflection[i][x], j).abs())
                .fold(0.0, f64::max);
            assert!(
                (e - superposed).abs() / scale < 1e-10,
                "point {x}: {e} vs {superposed}"
            );
        }
        // each force's record is its window: its static load from one step before its entry
        // to the first step after it has left the deck (20 m at 25 m/s) and after_exit, the
        // instants at both ends included: ceil(1.1 s / DT) + 2
        for k in 0..loads.len() {
            let f = &stream.vehicles.contact_force[k];
            assert_eq!(stream.vehicles.first_step[k], (k * gap).saturating_sub(1));
            assert!(f.iter().all(|&v| v == loads[k]));
            let span = (1.1f64 / DT).ceil() as usize + if k == 0 { 1 } else { 2 };
            assert_eq!(f.len(), span, "{k}");
        }
    }
}
