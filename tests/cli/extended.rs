//! The extended metrics (the tyres, the travel from the design position, the
//! seats) as objectives and limits from the command line: a run's rows carry
//! what `evaluate --json` reports for the same design, every feasible design
//! respects the new limits, and a spec without them writes no new column.

use crate::common::{run, write};
use suspension_lab::results::{Table, Values};

/// A seat, a road with a bump that is driven, a tiny NSGA-II, two named
/// designs, and `extra`.
fn spec(extra: &str) -> String {
    format!(
        "name: t
vehicle: {{speed: 15, seats: [{{name: driver, x: 0.4, y: 0.35}}, {{name: rear, x: -0.7, y: -0.35}}]}}
simulation: {{duration: 10.0, dt: 0.001}}
roads:
  - name: r
    segments:
      - iso8608: {{class: C, length: 120, seed: 1}}
      - bump: {{height: 0.05, length: 1.0}}
      - flat: {{length: 40}}
algorithms:
  - nsga2: {{population: 8, generations: 2}}
seeds: [1]
designs:
  soft: {{front_stiffness: 22000, rear_stiffness: 24000, front_damping: 1200, rear_damping: 1300}}
  firm: {{front_stiffness: 50000, rear_stiffness: 52000, front_damping: 4000, rear_damping: 4200}}
{extra}"
    )
}

/// Runs `evaluate` on `spec` written as `bad.yaml` in `d` and asserts a
/// one-line refusal (exit 2, no panic) naming the file, `field` and `expected`.
fn refused(d: &std::path::Path, spec: &str, field: &str, expected: &str) {
    write(d, "bad.yaml", spec);
    let o = run(d, &["evaluate", "bad.yaml", "--json"]);
    assert_eq!(o.code, 2, "{spec}: {}", o.stderr);
    assert!(
        o.stderr.contains("bad.yaml") && o.stderr.contains(field) && o.stderr.contains(expected),
        "{spec}: {}",
        o.stderr
    );
    assert!(!o.stderr.contains("panicked"), "{}", o.stderr);
}

fn floats<'a>(t: &'a Table, name: &str) -> &'a [f64] {
    match t.get(name) {
        Some(Values::F64(v)) => v,
        other => panic!("column {name}: {other:?}"),
    }
}

/// The number after `"k":` in a JSON line.
fn number(line: &str, k: &str) -> f64 {
    let v: serde_json::Value = serde_json::from_str(line).unwrap();
    v[k].as_f64().unwrap_or_else(|| panic!("{k} in {line}"))
}

#[test]
fn extended_metrics_are_objectives_and_limits_and_what_evaluate_reports() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "t.yaml",
        &spec("objectives: [seat_wk, dlc, J3]\nconstraints: {lift_off: 0, max_bump_travel: 0.1}\n"),
    );
    let o = run(d, &["run", "t.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let fronts = Table::read_parquet(&d.join("results/t/fronts.parquet")).unwrap();
    let (lift, bump) = (
        floats(&fronts, "lift_off"),
        floats(&fronts, "max_bump_travel"),
    );
    let ok = match fronts.get("feasible") {
        Some(Values::Bool(v)) => v.clone(),
        other => panic!("{other:?}"),
    };
    assert!(!lift.is_empty());
    // A front point is feasible exactly when it is within the new limits
    // (the old ones hold on this road for every design here).
    for k in 0..lift.len() {
        let within = lift[k] == 0.0 && bump[k] <= 0.1;
        assert_eq!(ok[k], within, "row {k}: {} {}", lift[k], bump[k]);
    }
    for m in [
        "seat_wk",
        "dlc",
        "seat_vdv",
        "seat_crest_factor",
        "max_rebound_travel",
    ] {
        assert!(
            floats(&fronts, m)
                .iter()
                .all(|v| v.is_finite() && *v >= 0.0),
            "{m}"
        );
    }
    // The named designs' rows against `evaluate --json`, which traces each
    // design and reads the same definitions off its time histories.
    let designs = Table::read_parquet(&d.join("results/t/designs.parquet")).unwrap();
    let names = match designs.get("design") {
        Some(Values::Str(v)) => v.clone(),
        other => panic!("{other:?}"),
    };
    let feasible = match designs.get("feasible") {
        Some(Values::Bool(v)) => v.clone(),
        other => panic!("{other:?}"),
    };
    let o = run(d, &["evaluate", "t.yaml", "--json"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let mut lifted = 0;
    for line in o.stdout.lines() {
        let v: serde_json::Value = serde_json::from_str(line).unwrap();
        let name = v["design"].as_str().unwrap();
        let i = names.iter().position(|n| n == name).expect(name);
        for (k, tol) in [
            ("dlc", 1e-12),
            ("max_bump_travel", 1e-12),
            ("max_rebound_travel", 1e-12),
            ("seat_accel", 1e-9),
            ("seat_wk", 1e-9),
            ("seat_vdv", 1e-9),
            ("seat_crest_factor", 1e-9),
        ] {
            let (a, b) = (floats(&designs, k)[i], number(line, k));
            assert!(
                (a - b).abs() <= tol * b.abs(),
                "{name} {k}: {a} against {b}"
            );
        }
        let share = number(line, "lift_off");
        assert_eq!(floats(&designs, "lift_off")[i], share, "{name}");
        // Feasibility is one rule: a wheel off the road breaks `lift_off: 0`.
        assert_eq!(v["feasible"].as_bool().unwrap(), feasible[i], "{name}");
        if share > 0.0 {
            lifted += 1;
            assert!(!feasible[i]);
            assert!(
                v["infeasible_because"]
                    .as_str()
                    .unwrap()
                    .contains("lift_off"),
                "{line}"
            );
        }
    }
    assert!(lifted > 0, "some design lifts a wheel at the bump");
}

#[test]
fn a_spec_without_extended_metrics_writes_no_column_of_them() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "t.yaml", &spec(""));
    let o = run(d, &["run", "t.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    for f in ["fronts", "selected", "designs", "population"] {
        let path = d.join(format!("results/t/{f}.parquet"));
        if !path.exists() {
            continue;
        }
        let t = Table::read_parquet(&path).unwrap();
        for m in [
            "dlc",
            "lift_off",
            "max_bump_travel",
            "seat_wk",
            "seat_wk_improvement",
        ] {
            assert!(t.get(m).is_none(), "{f}.parquet has {m}");
        }
        assert!(t.get("J1").is_some(), "{f}");
    }
}

#[test]
fn a_segment_or_event_past_the_distance_driven_is_warned_of_by_its_key() {
    // 15 m/s × 10 s = 150 m: the pothole segment at 161 m and the event at
    // 150 m are never driven, the bump at 120 m is; a flat stretch past the
    // end is padding and not warned of.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let text = spec("objectives: [J1, J2]\n").replace(
        "      - flat: {length: 40}\n",
        "      - flat: {length: 40}\n      - bump: {kind: pothole, height: 0.03, length: 0.5}\n      - flat: {length: 10}\n    events:\n      - {kind: bump, height: 0.02, length: 0.5, position: 150}\n      - {kind: bump, height: 0.02, length: 0.5, position: 60}\n",
    );
    write(d, "t.yaml", &text);
    for args in [&["evaluate", "t.yaml"][..], &["run", "t.yaml", "--quiet"]] {
        let o = run(d, args);
        assert_eq!(o.code, 0, "{}", o.stderr);
        let warnings: Vec<&str> = o
            .stderr
            .lines()
            .filter(|l| l.starts_with("warning: ") && l.contains("event_beyond_distance"))
            .collect();
        assert_eq!(warnings.len(), 2, "{args:?}: {}", o.stderr);
        assert!(
            warnings[0].contains("t.yaml: roads[0].segments[3] (event_beyond_distance)")
                && warnings[0].contains("pothole")
                && warnings[0].contains("161 m"),
            "{}",
            warnings[0]
        );
        assert!(
            warnings[1].contains("roads[0].events[0] (event_beyond_distance)"),
            "{}",
            warnings[1]
        );
    }
    // The spec as written, its bump driven, warns of nothing.
    write(
        d,
        "u.yaml",
        &spec("objectives: [J1, J2]\n").replace("name: t", "name: u"),
    );
    let o = run(d, &["evaluate", "u.yaml"]);
    assert!(!o.stderr.contains("warning:"), "{}", o.stderr);
}

#[test]
fn anti_roll_bars_are_design_variables_within_their_bounds_and_designs_carry_them() {
    // `bounds: {anti_roll_bar}` makes the front and rear bars variables
    // after the springs and dampers: every selected design's bars lie in the
    // bounds, the rows name the grouping with its bars, and a named design's
    // own bars act exactly as the same bars on the vehicle.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = "name: t
simulation: {duration: 10.0, dt: 0.001}
roads:
  - name: r
    segments:
      - iso8608: {class: C, length: 200, seed: 1}
algorithms:
  - nsga2: {population: 8, generations: 2}
seeds: [1]
";
    let own = "  barred: {front_stiffness: 27800, rear_stiffness: 32150, front_damping: 3650, rear_damping: 4050, front_anti_roll_bar: 20000, rear_anti_roll_bar: 8000}\n";
    let plain = "  barred: {front_stiffness: 27800, rear_stiffness: 32150, front_damping: 3650, rear_damping: 4050}\n";
    write(
        d,
        "own.yaml",
        &format!("{base}bounds: {{anti_roll_bar: [2000, 30000]}}\ndesigns:\n{own}"),
    );
    write(
        d,
        "vehicle.yaml",
        &format!(
            "{base}vehicle: {{anti_roll_bar: {{front: 20000, rear: 8000}}}}\ndesigns:\n{plain}"
        ),
    );
    let o = run(d, &["run", "own.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let t = Table::read_parquet(&d.join("results/t/selected.parquet")).unwrap();
    match t.get("grouping") {
        Some(Values::Str(g)) => assert!(g.iter().all(|g| g == "front_rear+anti_roll_bar"), "{g:?}"),
        other => panic!("grouping: {other:?}"),
    }
    for bar in ["front_anti_roll_bar", "rear_anti_roll_bar"] {
        let v = floats(&t, bar);
        assert!(!v.is_empty());
        assert!(
            v.iter().all(|b| (2000.0..=30000.0).contains(b)),
            "{bar}: {v:?}"
        );
    }
    let line = |spec: &str| -> String {
        let o = run(d, &["evaluate", spec, "--json"]);
        assert_eq!(o.code, 0, "{}", o.stderr);
        o.stdout
            .lines()
            .find(|l| l.contains("\"barred\""))
            .unwrap_or_else(|| panic!("{}", o.stdout))
            .to_string()
    };
    let (a, b) = (line("own.yaml"), line("vehicle.yaml"));
    for k in ["J1", "J2", "J3", "max_roll", "max_suspension_travel"] {
        assert_eq!(
            number(&a, k).to_bits(),
            number(&b, k).to_bits(),
            "{k}: {a} | {b}"
        );
    }
    // The bars change the roll: the same springs without them roll otherwise.
    write(d, "none.yaml", &format!("{base}designs:\n{plain}"));
    assert_ne!(number(&line("none.yaml"), "J3"), number(&a, "J3"));
    for (extra, field, expected) in [
        ("bounds: {anti_roll_bar: [30000, 2000]}\n", "bounds.anti_roll_bar", "0 ≤ low < high"),
        ("bounds: {anti_roll_bar: [-1, 2000]}\n", "bounds.anti_roll_bar", "0 ≤ low < high"),
        (
            "designs:\n  half: {front_stiffness: 27800, rear_stiffness: 32150, front_damping: 3650, rear_damping: 4050, front_anti_roll_bar: 20000}\n",
            "designs.half",
            "front_anti_roll_bar and rear_anti_roll_bar or neither",
        ),
        (
            "designs:\n  neg: {front_stiffness: 27800, rear_stiffness: 32150, front_damping: 3650, rear_damping: 4050, front_anti_roll_bar: -5, rear_anti_roll_bar: 0}\n",
            "front_anti_roll_bar",
            "from 0 to 1e9 N/m",
        ),
    ] {
        refused(d, &format!("{base}{extra}"), field, expected);
    }
}

#[test]
fn a_seat_with_its_own_mass_is_simulated_with_the_car_and_bad_cushions_are_refused() {
    // A seat with mass, stiffness and damping is a degree of freedom: the
    // run optimises its comfort, the time histories hold its mass's
    // acceleration, and the report's seat table is what `evaluate` measures.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = "name: s
simulation: {duration: 10.0, dt: 0.001}
roads:
  - name: r
    segments:
      - iso8608: {class: C, length: 150, seed: 2}
algorithms:
  - nsga2: {population: 8, generations: 2}
seeds: [1]
";
    let seats = "vehicle:\n  seats:\n    - {name: driver, x: 0.4, y: 0.35, mass: 70, stiffness: 45000, damping: 900}\n    - {name: rear, x: -0.6, y: -0.35}\n";
    write(
        d,
        "s.yaml",
        &format!("{base}{seats}objectives: [J1, J2, seat_wk]\n"),
    );
    let o = run(d, &["evaluate", "s.yaml", "--json"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let line = o.stdout.lines().next().unwrap();
    let v: serde_json::Value = serde_json::from_str(line).unwrap();
    let driver = v["seats"]["driver"]["accel"].as_f64().unwrap();
    let rear = v["seats"]["rear"]["accel"].as_f64().unwrap();
    assert_eq!(number(line, "seat_accel"), driver.max(rear));
    // The same car with the driver a point on the body: the cushion filters
    // the body's motion, and the seat's mass loads the tyres.
    write(
        d,
        "p.yaml",
        &format!("{base}vehicle:\n  seats:\n    - {{name: driver, x: 0.4, y: 0.35}}\n    - {{name: rear, x: -0.6, y: -0.35}}\n"),
    );
    let o = run(d, &["evaluate", "p.yaml", "--json"]);
    let point: serde_json::Value = serde_json::from_str(o.stdout.lines().next().unwrap()).unwrap();
    assert_ne!(point["seats"]["driver"]["accel"].as_f64().unwrap(), driver);
    let load = |v: &serde_json::Value| -> f64 {
        v["static_tyre_load"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .sum()
    };
    assert!(
        (load(&v) - load(&point) - 70.0 * 9.81).abs() < 1e-6,
        "{} {}",
        load(&v),
        load(&point)
    );
    let o = run(d, &["run", "s.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let ts = Table::read_parquet(&d.join("results/s/timeseries.parquet")).unwrap();
    assert!(!floats(&ts, "seat_accel_driver").is_empty());
    assert!(
        ts.get("seat_accel_rear").is_none(),
        "a point seat has no column of its own"
    );
    let report = std::fs::read_to_string(d.join("reports/s/report.md")).unwrap();
    let row = report
        .lines()
        .find(|l| l.starts_with("| baseline | driver |"))
        .unwrap_or_else(|| panic!("{report}"));
    let baseline: serde_json::Value = serde_json::from_str(
        run(d, &["evaluate", "s.yaml", "--json"])
            .stdout
            .lines()
            .next()
            .unwrap(),
    )
    .unwrap();
    let want = baseline["seats"]["driver"]["accel"].as_f64().unwrap();
    let shown: f64 = row.split('|').nth(3).unwrap().trim().parse().unwrap();
    assert!((shown / want - 1.0).abs() < 5e-3, "{row} against {want}");
    for (extra, field, expected) in [
        (
            "vehicle: {seats: [{name: d, x: 0.4, y: 0.3, mass: 70}]}\n",
            "seats[0].stiffness",
            "together",
        ),
        (
            "vehicle: {seats: [{name: d, x: 0.4, y: 0.3, mass: 70, stiffness: -5, damping: 900}]}\n",
            "seats[0].stiffness",
            "N/m",
        ),
        (
            "vehicle: {seats: [{name: d, x: 0.4, y: 0.3, mass: 70, stiffness: 45000, damping: 900}]}\nroads:\n  - name: st\n    stationary: {class: C}\n",
            "vehicle.seats[0].mass",
            "stationary",
        ),
    ] {
        let spec = format!(
            "name: b\nsimulation: {{duration: 10.0, dt: 0.001}}\n{}",
            if extra.contains("roads:") {
                extra.to_string()
            } else {
                format!("{extra}roads:\n  - name: r\n    segments:\n      - iso8608: {{class: C, length: 150, seed: 2}}\n")
            }
        );
        refused(d, &spec, field, expected);
    }
}

#[test]
fn nonlinear_elements_and_rebound_ratios_run_from_the_spec_and_bad_values_are_named() {
    // A spec with a damper split, bump stops and one-sided tyres evaluates
    // and runs; the rebound ratios as design variables stay in their bounds
    // and name the grouping; a spec with the linear values is the linear car.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = "name: n
simulation: {duration: 10.0, dt: 0.001}
roads:
  - name: r
    segments:
      - iso8608: {class: C, length: 150, seed: 2}
      - bump: {height: 0.05, length: 1.0}
algorithms:
  - nsga2: {population: 8, generations: 2}
seeds: [1]
";
    let nonlinear = "vehicle: {dampers: {rebound_ratio: 3}, bump_stops: {clearance: 0.03, stiffness: 250000}, tyres: {contact: one_sided}}\n";
    write(
        d,
        "n.yaml",
        &format!("{base}{nonlinear}bounds: {{rebound_ratio: [1, 4]}}\n"),
    );
    let o = run(d, &["evaluate", "n.yaml", "--json"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let nl = o.stdout.lines().next().unwrap().to_string();
    write(
        d,
        "l.yaml",
        &format!(
            "{base}vehicle: {{dampers: {{rebound_ratio: 1}}, tyres: {{contact: two_sided}}}}\n"
        ),
    );
    write(d, "p.yaml", base);
    let linear = run(d, &["evaluate", "l.yaml", "--json"]).stdout;
    let plain = run(d, &["evaluate", "p.yaml", "--json"]).stdout;
    assert_eq!(linear, plain, "the linear values are the paper's car");
    let p = plain.lines().next().unwrap();
    assert_ne!(number(&nl, "J1"), number(p, "J1"));
    // A digressive curve and rebound stops change the answer; a knee whose
    // slope does not change (high_speed_ratio 1) is the split damper again.
    write(
        d,
        "k.yaml",
        &format!("{base}vehicle: {{dampers: {{rebound_ratio: 3, knee: {{bump: 0.1, rebound: 0.15}}, high_speed_ratio: 0.4}}, rebound_stops: {{clearance: 0.01, stiffness: 150000}}, bump_stops: {{clearance: 0.03, stiffness: 250000}}, tyres: {{contact: one_sided}}}}\n"),
    );
    let o = run(d, &["evaluate", "k.yaml", "--json"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let k = o.stdout.lines().next().unwrap().to_string();
    assert_ne!(number(&k, "J1"), number(&nl, "J1"));
    write(
        d,
        "s.yaml",
        &format!("{base}vehicle: {{dampers: {{rebound_ratio: 3, knee: 0.1, high_speed_ratio: 1}}, bump_stops: {{clearance: 0.03, stiffness: 250000}}, tyres: {{contact: one_sided}}}}\n"),
    );
    let o = run(d, &["evaluate", "s.yaml", "--json"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let straight = o.stdout.lines().next().unwrap().to_string();
    let (a, b) = (number(&straight, "J1"), number(&nl, "J1"));
    assert!((a / b - 1.0).abs() < 1e-12, "{a} against {b}");
    let o = run(d, &["run", "n.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let t = Table::read_parquet(&d.join("results/n/selected.parquet")).unwrap();
    match t.get("grouping") {
        Some(Values::Str(g)) => assert!(g.iter().all(|g| g == "front_rear+rebound_ratio"), "{g:?}"),
        other => panic!("grouping: {other:?}"),
    }
    for v in ["front_rebound_ratio", "rear_rebound_ratio"] {
        let x = floats(&t, v);
        assert!(
            !x.is_empty() && x.iter().all(|r| (1.0..=4.0).contains(r)),
            "{v}: {x:?}"
        );
    }
    // linearised.parquet holds each design under the car as specified and
    // under its linearisation: the baseline's rows are what `evaluate`
    // gives for the nonlinear spec and for the paper's linear car.
    let t = Table::read_parquet(&d.join("results/n/linearised.parquet")).unwrap();
    let (Some(Values::Str(design)), Some(Values::Bool(lin))) =
        (t.get("design"), t.get("linearised"))
    else {
        panic!("linearised.parquet: {:?}", t.names());
    };
    let j1 = floats(&t, "J1");
    let at = |linear: bool| {
        (0..design.len())
            .find(|&i| design[i] == "baseline" && lin[i] == linear)
            .map(|i| j1[i])
            .unwrap()
    };
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    assert!(
        rel(at(false), number(&nl, "J1")) < 1e-12,
        "{} against {}",
        at(false),
        number(&nl, "J1")
    );
    assert!(
        rel(at(true), number(p, "J1")) < 1e-12,
        "{} against {}",
        at(true),
        number(p, "J1")
    );
    assert!(design.iter().any(|x| x == "main/nsga2"), "{design:?}");
    let report = std::fs::read_to_string(d.join("reports/n/report.md")).unwrap();
    assert!(
        report.contains("## The linear model against the car"),
        "{report}"
    );
    for (extra, field, expected) in [
        ("vehicle: {dampers: {rebound_ratio: 0}}\n", "dampers.rebound_ratio", "0.1 to 10"),
        ("vehicle: {bump_stops: {clearance: -0.01, stiffness: 250000}}\n", "bump_stops.clearance", "0 to 1 m"),
        ("vehicle: {tyres: {contact: sticky}}\n", "contact", "one_sided"),
        ("bounds: {rebound_ratio: [4, 1]}\n", "bounds.rebound_ratio", "0.1 ≤ low < high ≤ 10"),
        (
            "vehicle: {tyres: {contact: one_sided}}\nroads:\n  - name: st\n    stationary: {class: C}\n",
            "vehicle.tyres.contact",
            "stationary",
        ),
        (
            "vehicle: {bump_stops: {clearance: 0.03, stiffness: 1.0e9}}\n",
            "bump_stops.stiffness",
            "too stiff for the nonlinear loop",
        ),
        (
            "vehicle: {rebound_stops: {clearance: 0.02, stiffness: 1.0e9}}\n",
            "rebound_stops.stiffness",
            "too stiff for the nonlinear loop",
        ),
        ("vehicle: {dampers: {knee: 0.1}}\n", "dampers.high_speed_ratio", "with `dampers.knee`"),
        (
            "vehicle: {dampers: {knee: {bump: 0.1, rebound: -1}, high_speed_ratio: 0.4}}\n",
            "dampers.knee",
            "above 0 and at most 10 m/s",
        ),
        (
            "vehicle: {dampers: {knee: 0.1, high_speed_ratio: 0.4}}\nroads:\n  - name: st\n    stationary: {class: C}\n",
            "vehicle.dampers.knee",
            "stationary",
        ),
        (
            "designs:\n  split: {front_stiffness: 27800, rear_stiffness: 32150, front_damping: 3650, rear_damping: 4050, front_rebound_ratio: 2, rear_rebound_ratio: 3}\nroads:\n  - name: st\n    stationary: {class: C}\n",
            "designs.split",
            "stationary",
        ),
    ] {
        let spec = if extra.contains("roads:") {
            format!("name: b\nsimulation: {{duration: 10.0, dt: 0.001}}\n{extra}")
        } else {
            format!("{base}{extra}")
        };
        refused(d, &spec, field, expected);
    }
}
