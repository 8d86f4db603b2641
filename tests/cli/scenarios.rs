//! `scenarios:` from the command line: every scenario row is what `evaluate`
//! simulates for that load, speed and realisation, to the last bit; a design's
//! objectives, peaks and improvements are the statistic over those rows; one
//! scenario changes no bit; the validation takes the same statistic over the
//! loads and speeds of each fresh realisation; every speed drives the same
//! distance (and lasts distance / speed); a road too short for that distance
//! is an error naming the road.

use crate::common::{run, write};
use suspension_lab::results::Table;

/// A random road set and a stationary one, a named design, a tiny NSGA-II, and `extra`.
fn spec(extra: &str) -> String {
    format!(
        "name: t
vehicle: {{speed: 15}}
roads:
  - name: r
    segments:
      - iso8608: {{class: C, length: 260, seed: 1}}
  - name: s
    stationary: {{class: C}}
algorithms:
  - nsga2: {{population: 8, generations: 2}}
seeds: [1]
designs:
  soft: {{front_stiffness: 25000, rear_stiffness: 27000, front_damping: 2000, rear_damping: 2200}}
{extra}"
    )
}

const SCENARIOS: &str = "scenarios:
  realisations: 2
  loads:
    - {name: driver, weight: 3}
    - {name: loaded, weight: 1, vehicle: {sprung_mass: 1850, pitch_inertia: 2450, a: 1.7, b: 2.1}}
  speeds:
    - {speed: 10}
    - {speed: 15, weight: 3}
  statistic: rms
  constraints: all
";

/// The text serde_json prints for field `k` of a JSON line: the shortest text
/// that round-trips, so equal text is equal bits.
fn field<'a>(line: &'a str, k: &str) -> &'a str {
    line.split(&format!("\"{k}\":"))
        .nth(1)
        .and_then(|s| s.split([',', '}']).next())
        .unwrap()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

#[test]
fn scenario_rows_are_what_evaluate_simulates_and_objectives_their_statistic() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "t.yaml",
        &spec(&format!("{SCENARIOS}validation: {{realisations: 2}}\n")),
    );
    let out = run(d, &["t.yaml", "--quiet"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let t = Table::read_parquet(&d.join("results/t/scenarios.parquet")).unwrap();
    let (road, design, load, speed, weight, j1) = (
        t.str("road").unwrap(),
        t.str("design").unwrap(),
        t.str("load").unwrap(),
        t.f64("speed").unwrap(),
        t.f64("weight").unwrap(),
        t.f64("J1").unwrap(),
    );
    let real = t.get("realisation").unwrap();
    let realisation = |i: usize| match real {
        suspension_lab::results::Values::OptI64(v) => v[i],
        suspension_lab::results::Values::I64(v) => Some(v[i]),
        _ => panic!("realisation is an integer column"),
    };
    // Baseline, soft and one selected design, on 2 × 2 × 2 scenarios of r and
    // 2 × 2 of s (a stationary road set has no realisations).
    assert_eq!(t.height(), 3 * (8 + 4));
    for (i, r) in road.iter().enumerate() {
        assert_eq!(realisation(i).is_none(), r == "s", "row {i}");
    }
    // Each design's weights sum to 1 on each road set.
    for r in ["r", "s"] {
        for des in ["baseline", "soft"] {
            let w: f64 = (0..t.height())
                .filter(|&i| road[i] == r && design[i] == des)
                .map(|i| weight[i])
                .sum();
            assert!(close(w, 1.0), "{r} {des}: {w}");
        }
    }
    // The loaded car at 10 m/s on the first realisation the run trained on
    // (of its seed's own stream, none the validation's) is what `evaluate
    // --realisation` simulates for that vehicle, bit for bit.
    let r0 = (0..t.height()).filter_map(realisation).min().unwrap();
    assert!(r0 > 100_000, "{r0}: not of the scenarios' stream");
    let sets = [
        "--set",
        "vehicle.sprung_mass=1850",
        "--set",
        "vehicle.pitch_inertia=2450",
        "--set",
        "vehicle.a=1.7",
        "--set",
        "vehicle.b=2.1",
        "--set",
        "vehicle.speed=10",
        // At 10 m/s the scenario drives the spec's 15 m/s × 15 s = 225 m.
        "--set",
        "simulation.duration=22.5",
    ];
    let r0_text = r0.to_string();
    let mut args = vec!["evaluate", "t.yaml", "--json", "--realisation", &r0_text];
    args.extend(sets);
    let ev = run(d, &args);
    assert_eq!(ev.code, 0, "{}", ev.stderr);
    let mut compared = 0;
    for line in ev.stdout.lines() {
        let e: serde_json::Value = serde_json::from_str(line).unwrap();
        let i = (0..t.height())
            .find(|&i| {
                e["road"] == road[i].as_str()
                    && e["design"] == design[i].as_str()
                    && load[i] == "loaded"
                    && speed[i] == 10.0
                    && realisation(i).is_none_or(|r| r == r0)
            })
            .unwrap_or_else(|| panic!("no scenario row for {line}"));
        assert_eq!(
            field(line, "J1"),
            serde_json::to_string(&j1[i]).unwrap(),
            "{line}"
        );
        for k in ["J2", "J3", "max_suspension_travel", "wk_accel"] {
            let v = t.f64(k).unwrap()[i];
            assert_eq!(
                field(line, k),
                serde_json::to_string(&v).unwrap(),
                "{k}: {line}"
            );
        }
        compared += 1;
    }
    assert_eq!(compared, 4, "baseline and soft on r and s");
    // A design's metrics in designs.parquet are the statistic (rms) of its
    // scenario rows; its peaks the largest (`constraints: all`).
    let designs = Table::read_parquet(&d.join("results/t/designs.parquet")).unwrap();
    let stat = |r: &str, des: &str, k: &str| {
        let v = t.f64(k).unwrap();
        let rows: Vec<usize> = (0..t.height())
            .filter(|&i| road[i] == r && design[i] == des)
            .collect();
        let rms = rows
            .iter()
            .map(|&i| weight[i] * v[i] * v[i])
            .sum::<f64>()
            .sqrt();
        let most = rows.iter().map(|&i| v[i]).fold(f64::MIN, f64::max);
        (rms, most)
    };
    for i in 0..designs.height() {
        let (r, des) = (
            &designs.str("road").unwrap()[i],
            &designs.str("design").unwrap()[i],
        );
        for k in ["J1", "J2", "J3", "wk_accel"] {
            let want = stat(r, des, k).0;
            assert!(close(designs.f64(k).unwrap()[i], want), "{r} {des} {k}");
        }
        let most = stat(r, des, "max_roll").1;
        assert_eq!(designs.f64("max_roll").unwrap()[i], most, "{r} {des}");
    }
    // The selected design's objectives and improvements are over the same scenarios.
    let sel = Table::read_parquet(&d.join("results/t/selected.parquet")).unwrap();
    for i in 0..sel.height() {
        let r = &sel.str("road").unwrap()[i];
        let id = format!("main/nsga2/seed{}", sel.i64("seed").unwrap()[i]);
        for k in ["J1", "J2", "J3"] {
            let (s, b) = (stat(r, &id, k).0, stat(r, "baseline", k).0);
            assert!(close(sel.f64(k).unwrap()[i], s), "{r} {k}");
            let imp = sel.f64(&format!("{k}_improvement")).unwrap()[i];
            assert!((imp - 100.0 * (b - s) / b).abs() < 1e-9, "{r} {k}: {imp}");
        }
    }
    // The validation's realisation 2 is the rms over the loads and speeds of
    // realisation 2, each as `evaluate --realisation 2` simulates it.
    let g = Table::read_parquet(&d.join("results/t/generalisation.parquet")).unwrap();
    let gi = (0..g.height())
        .find(|&i| g.str("design").unwrap()[i] == "soft" && g.i64("realisation").unwrap()[i] == 2)
        .expect("soft on realisation 2");
    let mut sum = 0.0;
    for (load, lw, over) in [("driver", 0.75, &[][..]), ("loaded", 0.25, &sets[..8])] {
        // Each speed for as long as it takes to drive 225 m.
        for (v, sw, t) in [(10, 0.25, "22.5"), (15, 0.75, "15")] {
            let speed = format!("vehicle.speed={v}");
            let duration = format!("simulation.duration={t}");
            let mut args = vec!["evaluate", "t.yaml", "--json", "--realisation", "2"];
            args.extend(over);
            args.extend(["--set", &speed, "--set", &duration]);
            let ev = run(d, &args);
            assert_eq!(ev.code, 0, "{load}: {}", ev.stderr);
            let line = ev
                .stdout
                .lines()
                .find(|l| l.contains("\"road\":\"r\"") && l.contains("\"design\":\"soft\""))
                .unwrap();
            let j1: f64 = field(line, "J1").parse().unwrap();
            sum += lw * sw * j1 * j1;
        }
    }
    assert!(close(g.f64("J1").unwrap()[gi], sum.sqrt()));
}

#[test]
fn each_seed_trains_on_its_own_realisations_and_is_judged_against_the_baseline_there() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "t.yaml",
        &spec(&format!("{SCENARIOS}validation: {{realisations: 2}}\n"))
            .replace("seeds: [1]", "seeds: [1, 2]"),
    );
    let out = run(d, &["t.yaml", "--quiet"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let t = Table::read_parquet(&d.join("results/t/scenarios.parquet")).unwrap();
    let (road, design, weight, j1) = (
        t.str("road").unwrap(),
        t.str("design").unwrap(),
        t.f64("weight").unwrap(),
        t.f64("J1").unwrap(),
    );
    let Some(suspension_lab::results::Values::OptI64(real)) = t.get("realisation") else {
        panic!("realisation is a nullable integer column");
    };
    let set_of = |des: &str| -> std::collections::BTreeSet<i64> {
        (0..t.height())
            .filter(|&i| road[i] == "r" && design[i] == des)
            .filter_map(|i| real[i])
            .collect()
    };
    let (one, two) = (set_of("main/nsga2/seed1"), set_of("main/nsga2/seed2"));
    // K = 2 realisations each, none shared, none the road as written or the validation's.
    assert_eq!((one.len(), two.len()), (2, 2), "{one:?} {two:?}");
    assert!(one.is_disjoint(&two), "{one:?} {two:?}");
    assert!(one.iter().chain(&two).all(|&r| r > 100_000));
    // The baseline is on both sets, so each seed's gain is paired.
    let base = set_of("baseline");
    assert!(base.is_superset(&one) && base.is_superset(&two), "{base:?}");
    // Each seed's objectives and improvements are the statistic (rms) over
    // its own rows, against the baseline's over the same rows.
    let rms = |des: &str, on: &std::collections::BTreeSet<i64>| {
        (0..t.height())
            .filter(|&i| {
                road[i] == "r" && design[i] == des && real[i].is_some_and(|r| on.contains(&r))
            })
            .map(|i| weight[i] * j1[i] * j1[i])
            .sum::<f64>()
            .sqrt()
    };
    let sel = Table::read_parquet(&d.join("results/t/selected.parquet")).unwrap();
    let mut seen = 0;
    for i in (0..sel.height()).filter(|&i| sel.str("road").unwrap()[i] == "r") {
        let seed = sel.i64("seed").unwrap()[i];
        let id = format!("main/nsga2/seed{seed}");
        let on = set_of(&id);
        let (s, b) = (rms(&id, &on), rms("baseline", &on));
        assert!(close(sel.f64("J1").unwrap()[i], s), "seed {seed}");
        let imp = sel.f64("J1_improvement").unwrap()[i];
        assert!(
            (imp - 100.0 * (b - s) / b).abs() < 1e-9,
            "seed {seed}: {imp}"
        );
        seen += 1;
    }
    assert_eq!(seen, 2);
}

#[test]
fn one_scenario_changes_no_bit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "t.yaml", &spec(""));
    assert_eq!(run(d, &["t.yaml", "--quiet"]).code, 0);
    let plain = crate::common::parquet(&d.join("results/t"));
    write(
        d,
        "t.yaml",
        &spec("scenarios: {realisations: 1, statistic: worst, constraints: {probability: 0.5}}\n"),
    );
    let out = run(d, &["t.yaml", "--quiet"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let one = crate::common::parquet(&d.join("results/t"));
    assert!(!one.iter().any(|(f, _)| f == "scenarios.parquet"));
    assert_eq!(plain, one, "a single scenario is the spec as written");
}

#[test]
fn every_scenario_speed_drives_the_same_distance() {
    // 260 m of road and 15 m/s × 15 s = 225 m as written: at 20 m/s the run
    // lasts 11.25 s and at 12 m/s 18.75 s, the same 225 m, so the faster
    // speed no longer runs off the road and the slower one still meets all
    // of it. Each scenario's duration is in scenarios.parquet, and the
    // 20 m/s rows are what `evaluate` simulates at that speed for that long.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "t.yaml",
        &spec("scenarios: {speeds: [{speed: 12}, {speed: 15}, {speed: 20}]}\n"),
    );
    let out = run(d, &["t.yaml", "--quiet"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let t = Table::read_parquet(&d.join("results/t/scenarios.parquet")).unwrap();
    let (speed, duration) = (t.f64("speed").unwrap(), t.f64("duration").unwrap());
    for i in 0..t.height() {
        assert!(
            close(speed[i] * duration[i], 225.0),
            "row {i}: {} m/s for {} s",
            speed[i],
            duration[i]
        );
    }
    let ev = run(
        d,
        &[
            "evaluate",
            "t.yaml",
            "--json",
            "--set",
            "vehicle.speed=20",
            "--set",
            "simulation.duration=11.25",
        ],
    );
    assert_eq!(ev.code, 0, "{}", ev.stderr);
    let (road, design, j1) = (
        t.str("road").unwrap(),
        t.str("design").unwrap(),
        t.f64("J1").unwrap(),
    );
    let mut compared = 0;
    for line in ev.stdout.lines().filter(|l| l.contains("\"road\":\"r\"")) {
        let e: serde_json::Value = serde_json::from_str(line).unwrap();
        let i = (0..t.height())
            .find(|&i| road[i] == "r" && e["design"] == design[i].as_str() && speed[i] == 20.0)
            .unwrap_or_else(|| panic!("no scenario row for {line}"));
        assert_eq!(
            field(line, "J1"),
            serde_json::to_string(&j1[i]).unwrap(),
            "{line}"
        );
        compared += 1;
    }
    assert_eq!(compared, 2, "the baseline and `soft`");
}

#[test]
fn a_road_too_short_for_the_distance_names_the_road() {
    // 260 m of road cannot hold 15 m/s × 20 s = 300 m, at any scenario speed.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "t.yaml",
        &spec("simulation: {duration: 20.0, dt: 0.001}\nscenarios: {speeds: [{speed: 10}, {speed: 15}]}\n"),
    );
    let out = run(d, &["t.yaml", "--quiet"]);
    assert_ne!(out.code, 0);
    assert!(
        out.stderr.contains("t.yaml")
            && out.stderr.contains("road `r`")
            && out.stderr.contains("300.000 m"),
        "{}",
        out.stderr
    );
    assert!(!d.join("results/t").exists());
}
