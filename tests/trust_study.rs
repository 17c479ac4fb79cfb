//! `vbi study` trusts nothing it reads back (issue 26, third round): the merge checks every
//! shard's manifest and every cell against the study, reads through the input cap, and names
//! the shard, row and column it refuses.

mod common;
use common::{scratch, vbi};
use std::path::{Path, PathBuf};

/// 2 speeds × 2 random masses = 4 tasks on an 8-element 20 m bridge, dt = 5 ms.
const TINY: &str = r#"
[study]
seed = 5
samples = 2
bootstrap = 20

[case.bridge]
spans = [20.0]
supports = ["pinned", "pinned"]
E = 2.1e11
I = 0.01
mass_per_length = 5000.0
damping_per_length = 500.0
elements_per_span = 8

[case.vehicle]
model = "half-car"
preset = "seed-half-car"

[case.run]
dt = 0.005
probes = [10.0]

[vary]
run.speed_kmh = [60.0, 100.0]
vehicle.ms = { distribution = "normal", mean = 1800.0, sd = 100.0, min = 1000.0 }
"#;

fn ok(args: &[&str]) -> String {
    let (code, out, err) = vbi(args);
    assert_eq!(code, 0, "vbi {args:?}: {err}");
    out
}

/// The tiny study run as shards 0/2 and 1/2 under `d`.
fn two_shards(d: &Path) -> [PathBuf; 2] {
    let study = d.join("tiny.toml");
    std::fs::write(&study, TINY).unwrap();
    [0, 1].map(|k| {
        let out = d.join(format!("s{k}"));
        ok(&[
            "study",
            study.to_str().unwrap(),
            "--shard",
            &format!("{k}/2"),
            "--out",
            out.to_str().unwrap(),
        ]);
        out
    })
}

/// A copy of the two shards in `d/name`, changed by `edit`.
fn tampered(
    d: &Path,
    shards: &[PathBuf; 2],
    name: &str,
    edit: impl Fn(&[PathBuf; 2]),
) -> [PathBuf; 2] {
    let copies = [0, 1].map(|k| {
        let c = d.join(format!("{name}-{k}"));
        std::fs::create_dir_all(&c).unwrap();
        for f in ["results.csv", "manifest.json"] {
            std::fs::copy(shards[k].join(f), c.join(f)).unwrap();
        }
        c
    });
    edit(&copies);
    copies
}

fn merge(dirs: &[PathBuf], out: &Path) -> (i32, String) {
    let mut a = vec!["study".to_string(), "merge".into()];
    a.extend(dirs.iter().map(|d| d.display().to_string()));
    a.extend(["--out".into(), out.display().to_string()]);
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    let (code, _, err) = vbi(&a);
    (code, err)
}

fn edit_manifest(dir: &Path, f: impl Fn(&mut serde_json::Value)) {
    let p = dir.join("manifest.json");
    let mut m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
    f(&mut m);
    std::fs::write(&p, serde_json::to_string_pretty(&m).unwrap()).unwrap();
}

/// Replace the cell at (data row `row`, column `col`) of a shard's results.csv.
fn edit_cell(dir: &Path, row: usize, col: &str, value: &str) {
    let p = dir.join("results.csv");
    let text = std::fs::read_to_string(&p).unwrap();
    let mut lines: Vec<Vec<String>> = text
        .lines()
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    let j = lines[0].iter().position(|h| h == col).unwrap();
    lines[row + 1][j] = value.to_string();
    let out: Vec<String> = lines.iter().map(|l| l.join(",")).collect();
    std::fs::write(&p, out.join("\n") + "\n").unwrap();
}

#[test]
fn the_merge_refuses_tampered_shards_naming_the_shard_row_and_column() {
    let d = scratch("trust-study", "tamper");
    let shards = two_shards(&d);
    let out = d.join("merged");
    assert_eq!(merge(&shards, &out).0, 0);
    std::fs::remove_dir_all(&out).unwrap();
    type Edit = Box<dyn Fn(&[PathBuf; 2])>;
    let cases: Vec<(&str, Edit, Vec<&str>)> = vec![
        (
            "boot0",
            Box::new(|s| edit_manifest(&s[0], |m| m["bootstrap"] = 0.into())),
            vec!["s0/manifest.json", "`bootstrap`", "10 to 100000"],
        ),
        (
            "boot5e7",
            Box::new(|s| edit_manifest(&s[0], |m| m["bootstrap"] = 50_000_000.into())),
            vec!["`bootstrap`"],
        ),
        (
            "boot1e12",
            Box::new(|s| edit_manifest(&s[0], |m| m["bootstrap"] = 1_000_000_000_000u64.into())),
            vec!["`bootstrap`"],
        ),
        (
            "total",
            Box::new(|s| edit_manifest(&s[0], |m| m["tasks_total"] = 10_000_000_000_000u64.into())),
            vec!["`tasks_total`"],
        ),
        (
            "boot1",
            Box::new(|s| edit_manifest(&s[1], |m| m["bootstrap"] = 30.into())),
            vec!["s1/manifest.json", "`bootstrap`", "edited"],
        ),
        (
            "incomplete",
            Box::new(|s| edit_manifest(&s[1], |m| m["complete"] = false.into())),
            vec!["s1/manifest.json", "`complete`"],
        ),
        (
            "abc",
            Box::new(|s| edit_cell(&s[1], 1, "daf_moment", "abc")),
            vec!["s1/results.csv:3", "`daf_moment`", "\"abc\""],
        ),
        (
            "inf",
            Box::new(|s| edit_cell(&s[0], 0, "y_maxmax_m", "inf")),
            vec!["s0/results.csv:2", "`y_maxmax_m`", "finite"],
        ),
        (
            "speed",
            Box::new(|s| edit_cell(&s[0], 1, "run_speed_kmh", "999")),
            vec!["s0/results.csv:3", "`run_speed_kmh`", "= 999"],
        ),
        (
            "mass",
            Box::new(|s| edit_cell(&s[1], 0, "vehicle_ms_kg", "1700")),
            vec!["s1/results.csv:2", "`vehicle_ms_kg`"],
        ),
        (
            "moved",
            Box::new(|s| {
                // task 1 moved from shard 1/2 into shard 0/2, both manifests' counts adjusted
                let t1 = std::fs::read_to_string(s[1].join("results.csv")).unwrap();
                let row = t1.lines().nth(1).unwrap().to_string();
                let rest: Vec<&str> = t1
                    .lines()
                    .enumerate()
                    .filter(|(i, _)| *i != 1)
                    .map(|(_, l)| l)
                    .collect();
                std::fs::write(s[1].join("results.csv"), rest.join("\n") + "\n").unwrap();
                let mut t0 = std::fs::read_to_string(s[0].join("results.csv")).unwrap();
                t0.push_str(&row);
                t0.push('\n');
                std::fs::write(s[0].join("results.csv"), t0).unwrap();
                edit_manifest(&s[0], |m| m["tasks"] = 3.into());
                edit_manifest(&s[1], |m| m["tasks"] = 1.into());
            }),
            vec!["s0/results.csv:4", "`task`", "shard 0/2"],
        ),
        (
            "empty",
            Box::new(|s| std::fs::write(s[1].join("results.csv"), "").unwrap()),
            vec!["empty-1/results.csv", "is empty"],
        ),
    ];
    for (name, edit, words) in cases {
        let dirs = tampered(&d, &shards, name, edit);
        let out = d.join(format!("out-{name}"));
        let (code, err) = merge(&dirs, &out);
        assert_eq!(code, 2, "{name}: {err}");
        for w in words {
            let w = w
                .replace("s0/", &format!("{name}-0/"))
                .replace("s1/", &format!("{name}-1/"));
            assert!(err.contains(&w), "{name}: {w:?} not in {err}");
        }
        assert!(!out.exists(), "{name}: wrote {}", out.display());
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn the_merge_reads_its_inputs_through_the_input_cap() {
    let d = scratch("trust-study", "cap");
    let shards = two_shards(&d);
    // a sparse file past 64 MiB behind a symlink, in place of the table and then the manifest
    let big = d.join("big");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(65 << 20)
        .unwrap();
    for f in ["results.csv", "manifest.json"] {
        let dirs = tampered(&d, &shards, &format!("cap-{f}"), |s| {
            std::fs::remove_file(s[1].join(f)).unwrap();
            std::os::unix::fs::symlink(&big, s[1].join(f)).unwrap();
        });
        let out = d.join("out");
        let (code, err) = merge(&dirs, &out);
        assert_eq!(code, 2, "{f}: {err}");
        assert!(err.contains("64 MiB") && err.contains(f), "{f}: {err}");
        assert!(!out.exists());
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_stepped_slurm_array_gives_every_shard_and_an_uneven_one_is_refused() {
    use vbi::study::Shard;
    let env = |pairs: Vec<(&'static str, String)>| {
        move |k: &str| pairs.iter().find(|p| p.0 == k).map(|p| p.1.clone())
    };
    // --array=0-6:2: tasks 0, 2, 4, 6 are shards 0/4 to 3/4
    let shards: Vec<Shard> = [0u64, 2, 4, 6]
        .iter()
        .map(|id| {
            Shard::from_slurm(env(vec![
                ("SLURM_ARRAY_TASK_ID", id.to_string()),
                ("SLURM_ARRAY_TASK_COUNT", "4".into()),
                ("SLURM_ARRAY_TASK_MIN", "0".into()),
                ("SLURM_ARRAY_TASK_MAX", "6".into()),
                ("SLURM_ARRAY_TASK_STEP", "2".into()),
            ]))
            .unwrap()
        })
        .collect();
    assert_eq!(
        shards,
        (0..4).map(|k| Shard { k, n: 4 }).collect::<Vec<_>>()
    );
    // --array=1,3,10: not evenly spaced, refused
    let e = Shard::from_slurm(env(vec![
        ("SLURM_ARRAY_TASK_ID", "3".into()),
        ("SLURM_ARRAY_TASK_COUNT", "3".into()),
        ("SLURM_ARRAY_TASK_MIN", "1".into()),
        ("SLURM_ARRAY_TASK_MAX", "10".into()),
        ("SLURM_ARRAY_TASK_STEP", "1".into()),
    ]))
    .unwrap_err();
    assert!(e.to_string().contains("not evenly spaced"), "{e}");
}

#[test]
fn the_grid_runs_in_the_study_files_order_the_last_key_fastest() {
    let text = "[study]\nseed = 1\n[vary]\nrun.speed_kmh = [40.0, 60.0]\nbridge.damping_per_length = [100.0, 200.0, 300.0]\n";
    let s = vbi::study::Study::parse(text, Path::new("order.toml")).unwrap();
    let cols: Vec<&str> = s.varied.iter().map(|v| v.column.as_str()).collect();
    assert_eq!(cols, ["run_speed_kmh", "bridge_damping_per_length_n_s_m2"]);
    // the damping (written last) varies fastest
    assert_eq!(s.params(1).unwrap(), [40.0, 200.0]);
    assert_eq!(s.params(3).unwrap(), [60.0, 100.0]);
}

#[test]
fn varying_a_vehicle_key_of_several_vehicles_says_why_it_cannot() {
    let text = "[study]\nseed = 1\n\n[case.bridge]\nspans = [20.0]\nsupports = [\"pinned\", \"pinned\"]\nE = 2.1e11\nI = 0.01\nmass_per_length = 5000.0\nelements_per_span = 8\n\n[[case.vehicles]]\nmodel = \"half-car\"\npreset = \"seed-half-car\"\n\n[[case.vehicles]]\nmodel = \"half-car\"\npreset = \"seed-half-car\"\nentry_time = 1.0\n\n[case.run]\ndt = 0.005\n\n[vary]\nvehicle.ms = [1500.0, 1800.0]\n";
    let e = vbi::study::Study::parse(text, Path::new("several.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("several.toml:25")
            && e.contains("`vary.vehicle.ms`")
            && e.contains("[[vehicles]]"),
        "{e}"
    );
    assert!(!e.contains("model"), "{e}");
}

/// `n` seed half-cars entering 0.1 s apart on a 20 m span of 8 elements, dt = 5 ms.
fn many_half_cars(n: usize) -> vbi::Scenario {
    let mut s = String::from("[bridge]\nspans = [20.0]\nsupports = [\"pinned\", \"pinned\"]\nE = 2.1e11\nI = 0.01\nmass_per_length = 5000.0\nelements_per_span = 8\n\n");
    for i in 0..n {
        s.push_str(&format!("[[vehicles]]\nmodel = \"half-car\"\npreset = \"seed-half-car\"\nentry_time = {:.1}\n\n", 0.1 * i as f64));
    }
    s.push_str("[run]\nspeed_kmh = 72.0\ndt = 0.005\n");
    let case = vbi::Case::parse(&s, vbi::CaseSource::File("many.toml".into())).unwrap();
    vbi::scenario(&case, None).unwrap()
}

#[test]
fn the_estimate_grows_with_the_vehicles_on_the_deck_not_the_stream() {
    let est = |n| vbi::budget::crossing(&many_half_cars(n), vbi::Method::Fe, true).unwrap();
    let (a, b) = (est(30), est(100));
    // a vehicle is carried only while on the road (issue 27): 0.1 s apart at 72 km/h, about
    // eleven half-cars are on the 20 m span at once in both streams, so a step costs the same
    let per_step = (b.seconds / b.steps) / (a.seconds / a.steps);
    assert!((0.7..1.5).contains(&per_step), "{per_step}: {a:?} {b:?}");
    // each vehicle's record is kept for its own window: memory grows with the vehicles
    let vehicles = 100.0 / 30.0;
    let memory = b.memory / a.memory;
    assert!(
        (0.5 * vehicles..2.0 * vehicles).contains(&memory),
        "{memory}: {a:?} {b:?}"
    );
    // 300 half-cars: the run's length grows 7.4 times from 30 (31.2 s against 4.2 s of
    // steps), and so does its time, not the square of the vehicles (it took > 120 s before)
    let c = est(300);
    let time = c.seconds / a.seconds;
    assert!((5.0..15.0).contains(&time), "{time}: {a:?} {c:?}");
}

/// A case of 20 spans of 20 m, `elements` elements in all (about 2 × elements DOFs; 10,000 per
/// span at most, within the mesh-fineness limit L/h <= 15,000), with the seed half-car.
fn fine_case(d: &Path, elements: usize) -> String {
    let p = d.join(format!("fine{elements}.toml"));
    let per_span = elements / 20;
    let spans = vec!["20.0"; 20].join(", ");
    let supports = vec!["\"pinned\""; 21].join(", ");
    std::fs::write(&p, format!("[bridge]\nspans = [{spans}]\nsupports = [{supports}]\nE = 2.1e11\nI = 0.01\nmass_per_length = 5000.0\nelements_per_span = {per_span}\n\n[vehicle]\nmodel = \"half-car\"\npreset = \"seed-half-car\"\n\n[run]\ndt = 0.005\nacceleration_cutoff_hz = \"none\"\n")).unwrap();
    p.display().to_string()
}

#[test]
fn large_eigenproblems_are_estimated_warned_about_and_refused() {
    // 20,000 DOFs: 100 modes about 40 s (measured), 300 modes several minutes: a warning
    let e100 = vbi::budget::eigen(20_000, 100, 3, false);
    let e300 = vbi::budget::eigen(20_000, 300, 3, false);
    assert!(e300.seconds > 5.0 * e100.seconds, "{e100:?} {e300:?}");
    assert!(e300.check("modes", false).unwrap().is_some());
    // 400,000 DOFs and 200 modes: refused (past the limits, or past this machine's memory),
    // by `vbi modes` and by fe-modal's preparation, before any solve
    let d = scratch("trust-study", "eigen");
    let case = fine_case(&d, 200_000);
    let t = std::time::Instant::now();
    let refused = |e: &str| e.contains("--allow-large") || e.contains("machine");
    let (code, _, err) = vbi(&["modes", &case, "--count", "200"]);
    assert!(
        code == 2 && err.contains("200 modes") && refused(&err),
        "{err}"
    );
    let out = d.join("sim").display().to_string();
    let (code, _, err) = vbi(&[
        "simulate", &case, "--method", "fe-modal", "--modes", "200", "--out", &out,
    ]);
    assert!(code == 2 && refused(&err), "{err}");
    assert!(t.elapsed().as_secs() < 60);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_study_is_budgeted_at_its_largest_task_and_refused_up_front() {
    let d = scratch("trust-study", "largest");
    let study = d.join("largest.toml");
    let text = TINY
        .replace("samples = 2", "samples = 10")
        .replace("dt = 0.005", "dt = 0.001\nspeed_kmh = 5.0")
        .replace(
            "run.speed_kmh = [60.0, 100.0]\n",
            "bridge.elements_per_span = [4, 8, 1000000]\n",
        );
    std::fs::write(&study, text).unwrap();
    let out = d.join("out");
    let t = std::time::Instant::now();
    let (code, _, err) = vbi(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        code == 2
            && err.contains("bridge.elements_per_span = 1000000")
            && err.contains("--allow-large"),
        "{code}: {err}"
    );
    assert!(t.elapsed().as_secs() < 60 && !out.exists());
    std::fs::remove_dir_all(&d).unwrap();
}
