//! `vbi converge` studies: mesh orders against the closed form and from successive meshes, and
//! the time-step order of Newmark's average acceleration.

use vbi::convergence::{dt_study, mesh_study, observed_orders, observed_orders_histories};
use vbi::{Case, CaseSource};

fn case(text: &str) -> Case {
    Case::parse(text, CaseSource::File("c.toml".into())).unwrap()
}

const BRIDGE: &str = "[bridge]\nspans = [100.0]\nsupports = [\"pinned\", \"pinned\"]\nE = 207e9\nI = 0.174\nmass_per_length = 20000.0\ndamping_per_length = 1750.0\nelements_per_span = 8\n";

#[test]
fn frequency_orders_are_four_from_successive_meshes_alone() {
    let rows = mesh_study(&case(BRIDGE), &[8, 16, 32, 64], None).unwrap();
    for k in 0..3 {
        let v: Vec<f64> = rows.iter().map(|r| r.frequency_hz[k]).collect();
        let p = observed_orders(&v, 2.0);
        for q in p.iter().skip(2) {
            let q = q.unwrap();
            assert!((3.8..=4.2).contains(&q), "mode {}: order {q}", k + 1);
        }
        // and the error against the closed form (Blevins 1979) falls by ~16 per halving
        let e: Vec<f64> = rows
            .iter()
            .map(|r| (r.frequency_hz[k] / r.closed_form_hz[k].unwrap() - 1.0).abs())
            .collect();
        assert!((e[2] / e[3]).log2() > 3.8);
    }
}

#[test]
fn newmark_is_second_order_in_dt_for_a_moving_force() {
    // two elements: one interior node crossing; the forcing P·N(x(t)) is C¹ in time
    let text = BRIDGE.replace("elements_per_span = 8", "elements_per_span = 2") + "[vehicle]\nmodel = \"moving-force\"\nloads = [2.0e4]\n[run]\nspeed_kmh = 72.0\nprobes = [30.0]\n";
    let rows = dt_study(&case(&text), &[8e-3, 4e-3, 2e-3, 1e-3], None).unwrap();
    let h: Vec<Vec<f64>> = rows.iter().map(|r| r.history.clone()).collect();
    for p in observed_orders_histories(&h, 2.0).into_iter().skip(2) {
        let p = p.unwrap();
        assert!((1.9..=2.1).contains(&p), "order {p}");
    }
}
