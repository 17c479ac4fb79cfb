//! The support reactions in `vbi simulate`'s `summary.json` (issue 28 item 5): per reacting
//! support its number, position, condition, dynamic extremes with their times and, when the
//! quasi-static crossing was solved, its quasi-static extremes. The extremes over every
//! support are schema quantities (`reaction_max_n`, …), placed by `tables.rs`.

use crate::results::run_result::RunResult;
use crate::results::schema::reaction_names;
use crate::results::static_extremes::StaticExtremes;
use crate::studies::sweep::{SweepPoint, SweepResult};

/// Add `reactions` to a run's `summary.json` (an empty list where the method reports none).
pub fn add_to_summary(
    res: &RunResult,
    statics: Option<&StaticExtremes>,
    summary: &mut serde_json::Value,
) {
    let r = &res.deck.reactions;
    let list: Vec<serde_json::Value> = r
        .range
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let (max, min) = reaction_names(i + 1);
            let mut o = serde_json::json!({
                "support": i + 1,
                "x_m": r.x[i],
                "kind": r.kinds[i].to_string(),
                "max_n": e.max, "t_max_s": e.t_max,
                "min_n": e.min, "t_min_s": e.t_min,
            });
            if let Some(&(hi, lo)) = statics.and_then(|s| s.reactions.get(i)) {
                o["static_max_n"] = hi.into();
                o["static_min_n"] = lo.into();
            }
            summary[max] = e.max.into();
            summary[min] = e.min.into();
            o
        })
        .collect();
    summary["reactions"] = list.into();
}

/// A sweep's `reactions` in `summary.json`: per reacting support its number, position and
/// condition, the largest and smallest reaction over every speed with the speed of each
/// (`null` where the method reports none), and the quasi-static extremes.
pub fn sweep_reactions(res: &SweepResult, all: &[SweepPoint]) -> serde_json::Value {
    let list: Vec<serde_json::Value> = res
        .supports
        .iter()
        .enumerate()
        .map(|(i, (x, kind))| {
            let at = |pick: fn(&(f64, f64)) -> f64, larger: bool| {
                all.iter()
                    .filter_map(|p| p.reactions.get(i).map(|r| (pick(r), p.speed_kmh)))
                    .reduce(|a, b| {
                        if (b.0 > a.0) == larger && b.0 != a.0 {
                            b
                        } else {
                            a
                        }
                    })
            };
            let (max, min) = (at(|r| r.0, true), at(|r| r.1, false));
            let statics = res.static_reactions.get(i);
            serde_json::json!({
                "support": i + 1,
                "x_m": x,
                "kind": kind.to_string(),
                "max_n": max.map(|m| m.0), "speed_max_kmh": max.map(|m| m.1),
                "min_n": min.map(|m| m.0), "speed_min_kmh": min.map(|m| m.1),
                "static_max_n": statics.map(|s| s.0),
                "static_min_n": statics.map(|s| s.1),
            })
        })
        .collect();
    list.into()
}
