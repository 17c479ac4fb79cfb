//! Unit tests of `budget.rs`: the seed run is small, slips are refused, the parts add up.
use super::*;
use crate::input::case::{Case, CaseSource};

/// The seed case with `run` (`key = value`) replacing that key of `[run]`.
fn seed_with(run: &str) -> Scenario {
    let key = run.split('=').next().unwrap_or("").trim();
    let text: String = crate::input::case::SEED_CASE
        .lines()
        .filter(|l| key.is_empty() || !l.starts_with(&format!("{key} ")))
        .map(|l| format!("{l}\n"))
        .collect::<String>()
        .replace("[run]\n", &format!("[run]\n{run}\n"));
    let case = Case::parse(&text, CaseSource::File("s.toml".into())).unwrap();
    crate::input::build::scenario(&case, None).unwrap()
}

#[test]
fn the_seed_run_is_small_and_slips_are_refused_with_the_flag() {
    let sc = seed_with("");
    let e = crossing(&sc, Method::Fe, true).unwrap();
    assert!(e.steps > 4000.0 && e.steps < 6000.0, "{e:?}");
    assert_eq!(e.check("simulate", false).unwrap(), None);
    for run in ["after_exit = 1e16", "after_exit = 1e300", "dt = 1e-9"] {
        let e = crossing(&seed_with(run), Method::Fe, true).unwrap();
        let err = e.check("simulate", false).unwrap_err();
        let msg = err.to_string();
        assert!(
            (err.params() == [crate::error::Param::AllowLarge]
                && msg.contains("pass `allow_large = true` to run it anyway"))
                || msg.contains("machine"),
            "{run}: {msg}"
        );
        assert!(!msg.contains("--"), "{run}: {msg}");
    }
    let e = crossing(&sc, Method::Modal { modes: 100_000 }, true).unwrap();
    assert!(e.check("simulate", true).is_err() || e.seconds > MAX_SECONDS);
    assert!(e.check("simulate", false).is_err());
    let e = closed_form(&sc, 1_000_000_000).unwrap();
    assert!(e.check("closed form", false).is_err());
}

#[test]
fn a_deck_acceleration_cut_off_keeps_no_histories() {
    // the modes up to the cut-off are read each step (`fe/cutoff_modes.rs`): the record is
    // the same size with or without it (it once kept ẅ at every node over every step)
    let with = seed_with("");
    let none = seed_with("acceleration_cutoff_hz = \"none\"");
    let (a, b) = (
        crossing(&with, Method::Fe, false).unwrap(),
        crossing(&none, Method::Fe, false).unwrap(),
    );
    assert_eq!(a.memory, b.memory);
}

#[test]
fn a_large_run_is_warned_about_and_the_flag_lifts_the_limit() {
    let e = Estimate {
        steps: 1e6,
        memory: 100.0 * MIB,
        output: 10.0 * MIB,
        seconds: 2.0 * WARN_SECONDS,
    };
    assert!(e.check("run", false).unwrap().unwrap().contains("large"));
    let big = Estimate {
        seconds: 2.0 * MAX_SECONDS,
        ..e
    };
    assert!(big.check("run", false).is_err());
    assert!(big.check("run", true).unwrap().is_some());
}

/// An eigen-solve has no time loop: its refusal names no time steps, no time step, speed,
/// after_exit or cut-off, only what it depends on (the modes and the mesh).
#[test]
fn an_eigen_solve_too_large_is_told_to_ask_for_fewer_modes() {
    let e = eigen(200_000, 300, 3, true);
    let msg = e.check("300 modes", false).unwrap_err().to_string();
    assert!(
        msg.contains("ask for fewer modes or use fewer elements"),
        "{msg}"
    );
    for stray in ["time step", "speed", "after_exit", "acceleration_cutoff_hz"] {
        assert!(!msg.contains(stray), "{stray}: {msg}");
    }
    let run = Estimate { steps: 1e6, ..e };
    let msg = run.check("run", false).unwrap_err().to_string();
    assert!(
        msg.contains("1.00e6 time steps") && msg.contains("a larger time step"),
        "{msg}"
    );
}

#[test]
fn sizes_read_in_plain_units() {
    assert_eq!(bytes(3.0 * MIB), "3 MiB");
    assert_eq!(bytes(f64::INFINITY), "unbounded");
    assert_eq!(duration(90.0), "2 min");
    assert_eq!(duration(f64::INFINITY), "forever");
}

/// `count` seed half-cars `gap` s apart on a 20 m span (20 elements, dt = 1 ms, 72 km/h).
fn stream(count: usize, gap: f64) -> Scenario {
    let cars: String = (0..count)
        .map(|k| {
            format!(
                "[[vehicles]]\nmodel = \"half-car\"\npreset = \"seed-half-car\"\nentry_time = {}\n",
                gap * k as f64
            )
        })
        .collect();
    let text = format!(
        "[bridge]\nspans = [20.0]\nsupports = [\"pinned\", \"pinned\"]\nE = 207e9\nI = 0.174\n\
         mass_per_length = 20000.0\ndamping_per_length = 1750.0\nelements_per_span = 20\n\
         [run]\nspeed_kmh = 72.0\ndt = 0.001\nafter_exit = 0.0\nprobes = [10.0]\n{cars}"
    );
    let case = Case::parse(&text, CaseSource::File("s.toml".into())).unwrap();
    crate::input::build::scenario(&case, None).unwrap()
}

#[test]
fn a_stream_is_estimated_by_its_vehicles_on_the_road() {
    // 300 half-cars 1 s apart: once refused as needing 16.9 GiB of memory and 11.4 GiB of
    // output, every vehicle's DOFs carried and recorded over the whole 301 s. Each vehicle is
    // now carried and kept in its window (1.15 s), so the estimate is that of the bridge's
    // record plus 300 windows. Measured 2026-12-23 (`vbi simulate`, whole process,
    // /usr/bin/time): 5.8 s, 258 MB peak RSS, 152 MiB of files.
    let e = crossing(&stream(300, 1.0), Method::Fe, true).unwrap();
    assert!(e.check("simulate", false).is_ok(), "{e:?}");
    let (mib, measured_rss, measured_out, measured_s) = (MIB, 258e6, 152.0 * MIB, 5.8);
    for (what, est, got) in [
        ("memory", e.memory, measured_rss),
        ("output", e.output, measured_out),
        ("time", e.seconds, measured_s),
    ] {
        assert!(
            est > got / 2.5 && est < got * 2.5,
            "{what}: estimated {est:.3e}, measured {got:.3e} ({} MiB)",
            est / mib
        );
    }
}
