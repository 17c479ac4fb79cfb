//! A sweep prepares its bridge once: every speed and thread shares one factorisation of the
//! Newmark effective matrix K + a0 M + a1 C (this binary holds one test, so the process-wide
//! counter sees only this sweep).

use vbi::{sweep, Case, Method, SweepParams};

#[test]
fn a_sweep_factorises_the_effective_matrix_once() {
    let sc = vbi::scenario(&Case::seed(), None).unwrap();
    let params = SweepParams {
        from_kmh: 60.0,
        to_kmh: 120.0,
        step_kmh: 20.0,
        tolerance_kmh: 5.0,
    };
    let before = vbi::factorisations();
    let r = sweep(&sc, Method::Fe, &params, &|| {}).unwrap();
    assert!(r.runs > 4, "{} runs", r.runs);
    assert_eq!(vbi::factorisations() - before, 1);
    // and each speed's run equals a run of its own
    let p = &r.points[1];
    let own = vbi::evaluate(&sc, Method::Fe, p.speed_kmh).unwrap();
    assert_eq!(own.maxima, p.maxima);
}
