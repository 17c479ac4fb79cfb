//! The time loop allocates nothing per step: two crossings with different step counts make the
//! same number of allocations (a counting global allocator, this test binary only; counted per
//! thread so the test harness's own threads do not interfere).

mod counting_alloc;

use counting_alloc::allocations;
use vbi::samples;

#[test]
fn step_count_does_not_change_the_allocation_count() {
    // one test (the counter is global): the seed bridge as it is and as a Timoshenko beam
    let timoshenko = vbi::Beam::Timoshenko {
        kga: 0.5 * 79.6e9 * 2.548,
        i_over_a: 0.174 / 2.548,
    };
    for beam in [vbi::Beam::EulerBernoulli, timoshenko] {
        let count = |kmh: f64| {
            let mut sc = samples::seed_scenario(Some(kmh)).unwrap();
            sc.bridge
                .mesh
                .sections
                .iter_mut()
                .for_each(|s| s.beam = beam);
            let sys = vbi::assemble(&sc.bridge).unwrap();
            let veh = sc.vehicle().build(9.81);
            let before = allocations();
            let r = vbi::simulate(&sc.bridge.mesh, &sys, &veh, &sc.road, &sc.params).unwrap();
            (allocations() - before, r.timeline.times.len())
        };
        let (a_fast, n_fast) = count(100.0);
        let (a_slow, n_slow) = count(50.0);
        assert!(n_slow > 2 * n_fast - 10);
        assert_eq!(
            a_fast, a_slow,
            "{beam:?}: allocations depend on the number of steps ({n_fast} vs {n_slow})"
        );
    }
}

#[test]
fn unilateral_contact_steps_allocate_nothing() {
    // the flight bookkeeping (save, check, accept) runs every step; a smooth road has no
    // flights, whose records are the only thing that may grow
    let count = |kmh: f64| {
        let sc = samples::seed_scenario(Some(kmh)).unwrap();
        let sys = vbi::assemble(&sc.bridge).unwrap();
        let veh = sc.vehicle().build(9.81);
        let mut p = sc.params.clone();
        p.contact = vbi::ContactModel::Unilateral;
        let before = allocations();
        let r = vbi::simulate(&sc.bridge.mesh, &sys, &veh, &sc.road, &p).unwrap();
        (allocations() - before, r.timeline.times.len())
    };
    let (a_fast, n_fast) = count(100.0);
    let (a_slow, n_slow) = count(50.0);
    assert!(n_slow > 2 * n_fast - 10);
    assert_eq!(a_fast, a_slow, "{n_fast} vs {n_slow} steps");
}

#[test]
fn a_stream_allocates_nothing_when_vehicles_enter_and_leave() {
    // three half-cars overlapping on a 20 m span, taken on and dropped by the steppers
    // (`VehicleSide::carry`): the lists are sized for the most on the road at once
    let text = |kmh: f64| {
        let cars: String = [0.0, 0.3, 0.6]
            .iter()
            .map(|t| format!("[[vehicles]]\nmodel = \"half-car\"\npreset = \"seed-half-car\"\nentry_time = {t}\n"))
            .collect();
        format!(
            "[bridge]\nspans = [20.0]\nsupports = [\"pinned\", \"pinned\"]\nE = 207e9\nI = 0.174\n\
             mass_per_length = 20000.0\ndamping_per_length = 1750.0\nelements_per_span = 20\n\
             [run]\nspeed_kmh = {kmh}\ndt = 0.001\nafter_exit = 0.2\n{cars}"
        )
    };
    let count = |kmh: f64, modal: bool| {
        let case = vbi::Case::parse(&text(kmh), vbi::CaseSource::File("s.toml".into())).unwrap();
        let sc = vbi::scenario(&case, None).unwrap();
        let sys = vbi::assemble(&sc.bridge).unwrap();
        let traffic = sc.traffic();
        let mesh = &sc.bridge.mesh;
        let prep = vbi::PreparedBridge::new(mesh, &sys, &sc.params, 7).unwrap();
        let basis = vbi::ModalBridge::new(
            mesh,
            &sys,
            vbi::ModeSelection::Count(8),
            vbi::ModalDamping::Projected,
        )
        .unwrap();
        let before = allocations();
        let r = if modal {
            vbi::simulate_fe_modal(&basis, &traffic, &sc.road, &sc.params).unwrap()
        } else {
            vbi::simulate_prepared(&prep, &traffic, &sc.road, &sc.params).unwrap()
        };
        (allocations() - before, r.timeline.times.len())
    };
    for modal in [false, true] {
        let (a_fast, n_fast) = count(72.0, modal);
        let (a_slow, n_slow) = count(36.0, modal);
        assert!(n_slow > n_fast + 500, "{n_fast} vs {n_slow}");
        assert_eq!(
            a_fast, a_slow,
            "fe-modal {modal}: {n_fast} vs {n_slow} steps"
        );
    }
}
