//! The seed's critical-speed study (Esmailzadeh & Jalili 2003, §5, Figs. 14–15).

use vbi::samples;
use vbi::{evaluate, sweep, SweepParams};
use vbi::{Method, Scenario};

fn seed() -> Scenario {
    samples::seed_scenario(None).unwrap()
}

fn range(from: f64, to: f64) -> SweepParams {
    SweepParams {
        from_kmh: from,
        to_kmh: to,
        ..Default::default()
    }
}

#[test]
fn four_mode_critical_speeds_against_the_paper() {
    let sc = seed();
    let r = sweep(
        &sc,
        Method::Modal { modes: 4 },
        &SweepParams::default(),
        &|| {},
    )
    .unwrap();
    // The paper (4 modes) reports 88 km/h for the moment: vbi's 4-mode search agrees within 1 km/h.
    assert!(
        (r.moment.speed_kmh - 88.0).abs() < 1.0,
        "moment: {}",
        r.moment.speed_kmh
    );
    // For the deflection the paper reports 91.2 km/h and vbi finds about 92.7 km/h; the curve is so
    // flat there that y_maxmax at 91.2 km/h lies 1.1e-4 below the maximum (seed Fig. 14a: a
    // 1.5 km/h shift of the argmax changes the peak by 0.01 %), the same maximum to the
    // precision any plot of it can show.
    let at_paper = evaluate(&sc, Method::Modal { modes: 4 }, 91.2)
        .unwrap()
        .maxima
        .deflection
        .value;
    let best = r.deflection.at.deflection.value;
    assert!(
        best >= at_paper && (best - at_paper) / best < 2e-4,
        "{best} vs {at_paper}"
    );
    assert!(
        (r.deflection.speed_kmh - 91.2).abs() < 2.0,
        "deflection: {}",
        r.deflection.speed_kmh
    );
    // locations: deflection within ±3 % of midspan, moment within ±20 % (seed §5) over 40–120 km/h
    for p in &r.points {
        assert!(
            (p.maxima.deflection.x - 50.0).abs() <= 3.0,
            "{} km/h: x_maxmax {}",
            p.speed_kmh,
            p.maxima.deflection.x
        );
        assert!(
            (p.maxima.moment.x - 50.0).abs() <= 20.0,
            "{} km/h: x_m_maxmax {}",
            p.speed_kmh,
            p.maxima.moment.x
        );
    }
}

#[test]
fn fe_deflection_critical_speed_agrees_with_a_many_mode_modal_sweep() {
    let sc = seed();
    let fe = sweep(&sc, Method::Fe, &range(86.0, 100.0), &|| {}).unwrap();
    let modal = sweep(&sc, Method::Modal { modes: 20 }, &range(90.0, 97.0), &|| {}).unwrap();
    let d = (fe.deflection.speed_kmh - modal.deflection.speed_kmh).abs();
    assert!(
        d < 0.5,
        "FE {} vs modal(20) {}",
        fe.deflection.speed_kmh,
        modal.deflection.speed_kmh
    );
    // the FE deflection locations stay within ±3 % of midspan as well
    for p in &fe.points {
        assert!((p.maxima.deflection.x - 50.0).abs() <= 3.0);
    }
}

#[test]
fn the_modal_moment_critical_speed_moves_toward_fe_as_modes_are_added() {
    // bending moments converge slowly in the number of modes (terms fall off like 1/i²). The
    // FE moment maximum is flat over 82-85 km/h (within 0.03 %, the nodal sampling of the
    // moving axles making small bumps), so the critical speed itself is defined to about
    // ±1.5 km/h there; the peak moment is the sharper check.
    let sc = seed();
    let p = range(78.0, 92.0);
    let fe = sweep(&sc, Method::Fe, &p, &|| {}).unwrap().moment;
    let modal = |n: usize| {
        sweep(&sc, Method::Modal { modes: n }, &p, &|| {})
            .unwrap()
            .moment
    };
    let (m4, m10) = (modal(4), modal(10));
    let (g4, g10) = (
        (m4.speed_kmh - fe.speed_kmh).abs(),
        (m10.speed_kmh - fe.speed_kmh).abs(),
    );
    let rel =
        |c: &vbi::Critical| (c.at.moment.value - fe.at.moment.value).abs() / fe.at.moment.value;
    assert!(
        g4 > 2.0 && g10 < g4 && g10 < 2.5,
        "FE {}: gap with 4 modes {g4}, with 10 modes {g10}",
        fe.speed_kmh
    );
    // the series' tail Σ_{j>n} 1/j² ~ 1/n: 10 modes leave at most about 4/10 of 4 modes' error
    assert!(
        rel(&m10) < 0.5 * rel(&m4),
        "peak moment: FE {}, 4 modes {}, 10 modes {}",
        fe.at.moment.value,
        m4.at.moment.value,
        m10.at.moment.value
    );
}

/// The waterfalls (issue 12, item 11): the moment's at the moment's critical speed, the scale bar
/// the run's true peak (not the largest of the sampled curves), the supports marked; location
/// axes on the deck; the critical speed marked on the maxima against speed.
#[test]
fn the_figures_mark_critical_speeds_and_true_peaks() {
    let sc = seed();
    let r = sweep(
        &sc,
        Method::Fe,
        &SweepParams {
            from_kmh: 80.0,
            to_kmh: 96.0,
            step_kmh: 4.0,
            ..Default::default()
        },
        &|| {},
    )
    .unwrap();
    let speeds = vbi::figures::figure_speeds(&r, None);
    assert!((speeds.critical_moment - r.moment.speed_kmh).abs() <= 0.05);
    assert!(
        (speeds.critical_moment - speeds.critical_deflection).abs() > 1.0,
        "the test needs distinct critical speeds: {speeds:?}"
    );
    let figs = vbi::figures::sweep_figures(&sc, Method::Fe, &r, &speeds).unwrap();
    let fig = |prefix: &str| {
        figs.iter()
            .find(|f| f.name.starts_with(prefix))
            .unwrap_or_else(|| panic!("{prefix} missing"))
    };
    let m = fig("fig17_waterfall_bending_moment");
    assert_eq!(
        m.name,
        format!(
            "fig17_waterfall_bending_moment_{}kmh",
            speeds.critical_moment
        )
    );
    for (f, v, moment) in [
        (fig("fig16_"), speeds.critical_deflection, false),
        (m, speeds.critical_moment, true),
    ] {
        // the true peak: the seed's maximum of a crossing at that speed
        let at = evaluate(&sc, Method::Fe, v).unwrap().maxima;
        let want = if moment {
            at.moment.value
        } else {
            at.deflection.value
        };
        assert_eq!(f.peak, Some(want), "{}", f.name);
        let drawn = f.waterfall.as_ref().unwrap().2.iter().flatten();
        let drawn = drawn.fold(0.0f64, |a, b| a.max(b.abs()));
        assert!(drawn < want, "{}: drawn {drawn} vs peak {want}", f.name);
        assert_eq!(f.supports, vec![0.0, 100.0]);
    }
    assert_eq!(fig("fig12b").y_range, Some((0.0, 100.0)));
    let a = fig("fig14a");
    let mark = a
        .series
        .iter()
        .find(|s| s.0.starts_with("critical speed"))
        .unwrap();
    assert_eq!(mark.1, vec![r.deflection.speed_kmh; 2]);
    assert_eq!(mark.2[1], r.deflection.at.deflection.value);
}

/// The history figures at grid speeds reuse the grid runs (issue 17): a sweep that keeps them
/// gives the same rows as one that does not, and the figures drawn from the kept runs are those
/// of runs made again; a history speed off the grid is still run.
#[test]
fn the_history_figures_reuse_the_grid_runs() {
    let sc = seed();
    // grid 60, 66, …, 90; a wide tolerance keeps the refinement short
    let p = SweepParams {
        from_kmh: 60.0,
        to_kmh: 90.0,
        step_kmh: 6.0,
        tolerance_kmh: 2.0,
    };
    // 66 and 78 km/h are grid speeds, 70 km/h is not
    let history = [66.0, 70.0, 78.0];
    let keep = vbi::figures::keep_for_figures(&sc, &p, Some(&history));
    let (kept_sweep, kept) = vbi::sweep_keeping(&sc, Method::Fe, &p, &keep, &|| {}).unwrap();
    assert_eq!(kept.0.iter().map(|k| k.0).collect::<Vec<_>>(), [66.0, 78.0]);
    let plain = sweep(&sc, Method::Fe, &p, &|| {}).unwrap();
    assert_eq!(kept_sweep.points, plain.points);
    assert_eq!(kept_sweep.refinements, plain.refinements);
    assert_eq!(kept_sweep.runs, plain.runs);
    let speeds = vbi::figures::figure_speeds(&plain, Some(&history));
    let (figs, runs) =
        vbi::figures::sweep_figures_reusing(&sc, Method::Fe, &kept_sweep, &speeds, kept).unwrap();
    // run here: 70 km/h, the SQC, the two critical speeds' and the non-critical waterfalls
    let apart = (speeds.critical_moment - speeds.critical_deflection).abs() > 0.05;
    assert_eq!((runs.runs, runs.reused), (4 + apart as usize, 2));
    let again = vbi::figures::sweep_figures(&sc, Method::Fe, &plain, &speeds).unwrap();
    assert_eq!(figs.len(), again.len());
    let dir = std::path::Path::new("figures");
    assert!(
        vbi::figures::data_files(dir, &figs) == vbi::figures::data_files(dir, &again),
        "the figure data of kept and re-run history runs differ"
    );
}
