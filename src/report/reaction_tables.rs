//! The support reactions in the summaries (issue 28 item 5): per reacting support its number,
//! position, condition, dynamic extremes and quasi-static extremes, in `vbi simulate`'s
//! `summary.json` (with their times), a sweep's (with their speeds) and a train sweep's (with
//! their trains and speeds). The extremes over every support are schema quantities
//! (`reaction_max_n`, …), placed by `tables.rs`; the per-support CSV columns are written with
//! each table.

use crate::results::run_result::RunResult;
use crate::results::schema::reaction_names;
use crate::results::schema::Q;
use crate::results::static_extremes::StaticExtremes;
use crate::studies::sweep::{SweepPoint, SweepResult};
use crate::studies::train_sweep::TrainSweepResult;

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

/// summary.json's `reactions`: the largest and the smallest support reaction over every
/// train and speed (the schema's `reaction_max_n`, `reaction_min_n`, upward positive), with
/// the train and speed, and that run's quasi-static maximum and reaction DAF.
pub fn train_sweep_reactions(res: &TrainSweepResult) -> serde_json::Value {
    let pick = |q: Q, larger: bool| {
        res.curves
            .iter()
            .flat_map(|c| c.points.iter().map(move |p| (c, p)))
            .filter_map(|(c, p)| p.values.get(q).map(|v| (v, c, p)))
            .max_by(|a, b| {
                let o = a.0.total_cmp(&b.0);
                if larger {
                    o
                } else {
                    o.reverse()
                }
            })
            .map(|(v, c, p)| {
                serde_json::json!({
                    "value_n": v, "train": c.name(), "speed_kmh": p.speed_kmh,
                    "static_max_n": p.values.get(Q::StaticReactionMax),
                    "daf_reaction": p.values.get(Q::DafReaction),
                })
            })
    };
    // per support: its extremes over every train and speed, with the train and speed of
    // each, and the quasi-static extremes over the trains
    let per_support: Vec<serde_json::Value> = res
        .supports
        .iter()
        .enumerate()
        .map(|(i, (x, kind))| {
            let at = |pick: fn(&(f64, f64)) -> f64, larger: bool| {
                res.curves
                    .iter()
                    .flat_map(|c| c.points.iter().map(move |p| (c, p)))
                    .filter_map(|(c, p)| p.reactions.get(i).map(|r| (pick(r), c, p)))
                    .reduce(|a, b| if (b.0 > a.0) == larger && b.0 != a.0 { b } else { a })
                    .map(|(v, c, p)| serde_json::json!({"value_n": v, "train": c.name(), "speed_kmh": p.speed_kmh}))
            };
            let statics = |pick: fn(&(f64, f64)) -> f64, larger: bool| {
                res.curves
                    .iter()
                    .filter_map(|c| c.static_reactions.get(i).map(|r| (pick(r), c)))
                    .reduce(|a, b| if (b.0 > a.0) == larger && b.0 != a.0 { b } else { a })
                    .map(|(v, c)| serde_json::json!({"value_n": v, "train": c.name()}))
            };
            serde_json::json!({
                "support": i + 1,
                "x_m": x,
                "kind": kind.to_string(),
                "max": at(|r| r.0, true),
                "min": at(|r| r.1, false),
                "static_max": statics(|r| r.0, true),
                "static_min": statics(|r| r.1, false),
            })
        })
        .collect();
    serde_json::json!({
        "max": pick(Q::ReactionMax, true),
        "min": pick(Q::ReactionMin, false),
        "supports": per_support,
    })
}
