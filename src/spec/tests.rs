use super::*;
use crate::model::{Limits, Metric, Suspension, Vehicle};
use crate::problems::Grouping;

fn load(text: &str) -> Result<Experiment> {
    Experiment::from_text(Path::new("exp.yaml"), text, &[])
}

const MIN: &str = "name: t\nroads:\n  - name: r\n    segments:\n      - flat: {length: 300}\n";

#[test]
fn defaults_are_the_papers_study() {
    let e = load(MIN).unwrap();
    let (v, s) = (e.main(), e.main().car().unwrap());
    assert_eq!(s.vehicle, Vehicle::default());
    assert_eq!(
        s.simulation,
        Simulation {
            duration: 15.0,
            dt: 0.001
        }
    );
    assert_eq!(s.grouping, Grouping::FRONT_REAR);
    assert_eq!(s.bounds, Bounds::default());
    assert_eq!(v.objectives, vec![Metric::J1, Metric::J2, Metric::J3]);
    assert_eq!(v.constraints, Limits::default());
    assert_eq!(e.variants.len(), 1);
    assert_eq!(e.expectations_path(), Path::new("t.expected.yaml"));
}

#[test]
fn unknown_keys_name_line_and_column() {
    let e = load("name: t\nsimulation: {dtt: 0.1}\n")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("exp.yaml") && e.contains("line 2") && e.contains("unknown field `dtt`"),
        "{e}"
    );
}

#[test]
fn impossible_values_are_named() {
    let cases = [
        ("vehicle: {sprung_mass: -3}", "vehicle.sprung_mass"),
        ("vehicle: {speed: .nan}", "vehicle.speed"),
        ("simulation: {dt: 0}", "simulation.dt"),
        ("simulation: {dt: 20}", "no longer than the duration"),
        ("simulation: {duration: .inf}", "simulation.duration"),
        ("bounds: {damping: [5000, 1000]}", "bounds.damping"),
        ("constraints: {max_roll: 0}", "constraints.max_roll"),
        (
            "constraints: {lift_off: 1.5}",
            "constraints.lift_off (line 6 column 15): expected a share of the time from 0 to 1, got 1.5",
        ),
        ("constraints: {max_bump_travel: -0.1}", "constraints.max_bump_travel"),
        ("constraints: {seat_vdv: .nan}", "constraints.seat_vdv"),
        (
            "objectives: [J1, seat_wk]",
            "objectives (line 6 column 1): `seat_wk` is measured at the seats: expected `vehicle.seats`",
        ),
        (
            "constraints: {seat_accel: 1}",
            "constraints.seat_accel (line 6 column 15): `seat_accel` is measured at the seats",
        ),
        ("objectives: [J1, bumps]", "unknown variant `bumps`"),
        ("designs: {x: {front_stiffness: 1}}", "designs.x"),
        (
            "designs: {x: {stiffness: -1, damping: 1000}}",
            "designs.x.stiffness (line 6 column 15): expected a finite positive N/m value, got -1",
        ),
        (
            "algorithms: [{nsga2: {population: 2, generations: 3}}]",
            "population",
        ),
        ("seeds: []", "seeds"),
    ];
    for (extra, needle) in cases {
        let e = load(&format!("{MIN}{extra}\n")).unwrap_err().to_string();
        assert!(e.contains("exp.yaml") && e.contains(needle), "{extra}: {e}");
    }
    // The seats' VDV and crest factor need a simulated road: a stationary
    // road set has their RMS values only.
    let seated = "name: t\nvehicle: {seats: [{name: driver, x: 0.3, y: 0.3}]}\nroads:\n  - name: smooth\n    stationary: {class: B}\n";
    assert!(load(&format!("{seated}objectives: [seat_wk, J2]\n")).is_ok());
    let e = load(&format!("{seated}objectives: [seat_vdv, J2]\n"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("objectives") && e.contains("`roads[0]` is stationary"),
        "{e}"
    );
    // A semantic error still points at the line.
    let e = load(&format!("{MIN}vehicle:\n  sprung_mass: 0\n"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 7"), "{e}");
    let e = load("name: t\n").unwrap_err().to_string();
    assert!(e.contains("roads"), "{e}");
    let e = load("roads: []\n").unwrap_err().to_string();
    assert!(e.contains("missing field `name`"), "{e}");
}

#[test]
fn overrides_and_variants() {
    let text = format!("{MIN}algorithms:\n  - nsga2: {{population: 10, generations: 5}}\nvariants:\n  base: {{}}\n  uni: {{grouping: uniform, seeds: [4, 5]}}\n");
    let e = Experiment::from_text(
        Path::new("exp.yaml"),
        &text,
        &[
            "algorithms.0.nsga2.population=20".into(),
            "vehicle.speed=20".into(),
        ],
    )
    .unwrap();
    assert_eq!(e.variants.len(), 2);
    assert_eq!(e.variants[1].name, "uni");
    assert_eq!(e.variants[1].grouping(), Some(Grouping::UNIFORM));
    assert_eq!(e.variants[1].seeds, vec![4, 5]);
    assert_eq!(e.variants[0].car().unwrap().vehicle.speed, 20.0);
    match &e.variants[1].algorithms[0] {
        AlgorithmSpec::Nsga2(p) => assert_eq!(p.population, 20),
        _ => panic!(),
    }
    let bad = Experiment::from_text(
        Path::new("exp.yaml"),
        &text,
        &["algorithms.3.nsga2.population=20".into()],
    )
    .unwrap_err()
    .to_string();
    assert!(
        bad.contains("--set") && bad.contains("past the end"),
        "{bad}"
    );
    let bad = Experiment::from_text(Path::new("exp.yaml"), &text, &["vehicle.sped=20".into()])
        .unwrap_err()
        .to_string();
    assert!(bad.contains("unknown field `sped`"), "{bad}");
    let e = load(&format!("{MIN}  - name: q\n    segments: [{{flat: {{length: 400}}}}]\nvariants:\n  only_q: {{roads: [q]}}\n")).unwrap();
    let roads = &e.variants[0].car().unwrap().roads;
    assert_eq!(roads.len(), 1);
    assert_eq!(roads[0].name(), "q");
    let bad = load(&format!("{MIN}variants:\n  v: {{roads: [nope]}}\n"))
        .unwrap_err()
        .to_string();
    assert!(
        bad.contains("variants.v.roads")
            && bad.contains("`nope`")
            && bad.contains("expected one of r"),
        "{bad}"
    );
    let bad = load(&format!("{MIN}variants:\n  v: {{grouping: diagonal}}\n"))
        .unwrap_err()
        .to_string();
    assert!(
        bad.contains("variants.v") && bad.contains("diagonal"),
        "{bad}"
    );
}

#[test]
fn designs_resolve_by_their_variable_names() {
    let e = load(&format!("{MIN}designs:\n  p: {{front_stiffness: 27800, rear_stiffness: 32150, front_damping: 3650, rear_damping: 4050}}\n  u: {{stiffness: 30000, damping: 2000}}\n")).unwrap();
    let d = &e.main().car().unwrap().designs;
    assert_eq!(d[0].suspension, Suspension::paper_optimized());
    assert_eq!(d[1].suspension, Suspension::uniform(30000.0, 2000.0));
}

/// Writes files into a fresh folder and loads `main` from it.
fn load_files(files: &[(&str, &str)], main: &str) -> (tempfile::TempDir, Result<Experiment>) {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        let p = dir.path().join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    let e = Experiment::load(&dir.path().join(main), &[]);
    (dir, e)
}

const BASE: &str = "name: base\nroads:\n  - name: r\n    segments: [{flat: {length: 300}}]\n  - name: q\n    segments: [{flat: {length: 400}}]\nalgorithms:\n  - nsga2: {population: 150, generations: 200}\n  - weighted_sum_ga: {population: 150, generations: 200}\nseeds: [1, 2, 3]\nvehicle: {speed: 20}\nexpectations: base.expected.yaml\nvariants:\n  main: {roads: [r]}\n  other: {roads: [q], algorithms: [nsga2]}\n";

#[test]
fn a_spec_extends_another_and_overrides_what_it_writes() {
    let child = "extends: base.yaml\nname: small\nalgorithms:\n  - nsga2: {population: 10, generations: 2}\n  - weighted_sum_ga: {population: 10, generations: 2}\nseeds: [7]\nvehicle: {sprung_mass: 1400}\n";
    let (_d, e) = load_files(&[("base.yaml", BASE), ("small.yaml", child)], "small.yaml");
    let e = e.unwrap();
    assert_eq!(e.name, "small");
    // Its own expectations, not the base's.
    assert!(e.expectations_path().ends_with("small.expected.yaml"));
    assert_eq!(e.variants.len(), 2);
    let (main, other) = (&e.variants[0], &e.variants[1]);
    let (main_car, other_car) = (main.car().unwrap(), other.car().unwrap());
    // Mappings merge key by key: the base's speed stays, the mass is new.
    assert_eq!(main_car.vehicle.speed, 20.0);
    assert_eq!(main_car.vehicle.sprung_mass, 1400.0);
    assert_eq!(main.seeds, vec![7]);
    assert_eq!(main_car.roads.len(), 1);
    assert_eq!(main.algorithms.len(), 2);
    // A variant that names an algorithm gets the extending spec's budget.
    assert_eq!(other.algorithms.len(), 1);
    match &other.algorithms[0] {
        AlgorithmSpec::Nsga2(p) => assert_eq!((p.population, p.generations), (10, 2)),
        a => panic!("{a:?}"),
    }
    assert_eq!(other_car.roads[0].name(), "q");
    // Variants it lists replace the base's as a whole.
    let child = "extends: base.yaml\nname: one\nvariants:\n  other: {roads: [q], algorithms: [weighted_sum_ga]}\n";
    let (_d, e) = load_files(&[("base.yaml", BASE), ("one.yaml", child)], "one.yaml");
    let e = e.unwrap();
    assert_eq!(e.variants.len(), 1);
    assert_eq!(e.variants[0].algorithms[0].name(), "weighted_sum_ga");
}

#[test]
fn errors_in_an_extended_spec_name_the_file_that_wrote_the_key() {
    // An unknown key in the extending file: its own line and column.
    let child = "extends: base.yaml\nname: small\nseedz: [1]\n";
    let (_d, e) = load_files(&[("base.yaml", BASE), ("small.yaml", child)], "small.yaml");
    let msg = e.unwrap_err().to_string();
    assert!(
        msg.contains("small.yaml") && msg.contains("line 3") && msg.contains("seedz"),
        "{msg}"
    );
    // A bad value the base wrote: the base's file and line.
    let bad_base = BASE.replace("vehicle: {speed: 20}", "vehicle: {speed: -20}");
    let child = "extends: base.yaml\nname: small\n";
    let (_d, e) = load_files(
        &[("base.yaml", &bad_base), ("small.yaml", child)],
        "small.yaml",
    );
    let msg = e.unwrap_err().to_string();
    assert!(
        msg.contains("base.yaml") && msg.contains("vehicle.speed (line 11 column 11)"),
        "{msg}"
    );
    // A missing base, a cycle, and no name of its own.
    let (_d, e) = load_files(
        &[("small.yaml", "extends: nope.yaml\nname: s\n")],
        "small.yaml",
    );
    let msg = e.unwrap_err().to_string();
    assert!(
        msg.contains("small.yaml: extends (line 1 column 1)") && msg.contains("nope.yaml"),
        "{msg}"
    );
    let (_d, e) = load_files(
        &[
            ("a.yaml", "extends: b.yaml\nname: a\n"),
            ("b.yaml", "extends: a.yaml\nname: b\n"),
        ],
        "a.yaml",
    );
    assert!(e.unwrap_err().to_string().contains("cycle"));
    let (_d, e) = load_files(
        &[("base.yaml", BASE), ("s.yaml", "extends: base.yaml\n")],
        "s.yaml",
    );
    assert!(e.unwrap_err().to_string().contains("missing field `name`"));
}

#[test]
fn road_files_of_a_base_in_another_folder_stay_relative_to_it() {
    let base = "name: base\nroads:\n  - name: f\n    file: road.csv\n";
    let (d, e) = load_files(
        &[
            ("lib/base.yaml", base),
            ("lib/road.csv", "x,left,right\n0,0,0\n300,0,0\n"),
            ("exp/child.yaml", "extends: ../lib/base.yaml\nname: child\n"),
        ],
        "exp/child.yaml",
    );
    let e = e.unwrap();
    let file = e.variants[0].car().unwrap().roads[0]
        .description
        .file
        .clone()
        .unwrap();
    assert_eq!(
        std::fs::canonicalize(e.base_dir().join(file)).unwrap(),
        std::fs::canonicalize(d.path().join("lib/road.csv")).unwrap()
    );
}

#[test]
fn a_variant_names_only_algorithms_and_designs_the_spec_has() {
    let bad = format!("{MIN}algorithms: [{{nsga2: {{population: 10, generations: 1}}}}]\nvariants:\n  v: {{algorithms: [nsga3]}}\n");
    let msg = load(&bad).unwrap_err().to_string();
    assert!(
        msg.contains("variants.v.algorithms")
            && msg.contains("`nsga3` is not an algorithm")
            && msg.contains("expected one of nsga2"),
        "{msg}"
    );
    let msg = load(&format!("{MIN}paper: {{design: nope}}\n"))
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("paper.design") && msg.contains("`nope`"),
        "{msg}"
    );
}

#[test]
fn objective_scale_is_for_benchmarks_one_positive_factor_per_objective() {
    let e = load("name: t\nproblem: dtlz2\nobjective_scale: [1, 10, 100]\n").unwrap();
    let b = e.main().benchmark().unwrap().clone();
    assert_eq!(b.scale, vec![1.0, 10.0, 100.0]);
    // Each objective carries its factor, the reference point too.
    let x = vec![0.5; 12];
    let plain =
        crate::problems::Benchmark::standard(crate::problems::benchmark::BenchmarkKind::Dtlz2);
    let (f, g) = (b.objectives(&x), plain.objectives(&x));
    assert_eq!(f, vec![g[0], 10.0 * g[1], 100.0 * g[2]]);
    use crate::optim::Problem;
    assert_eq!(b.reference_point(), vec![1.1, 11.0, 110.00000000000001]);
    for (text, want) in [
        ("name: t\nproblem: dtlz2\nobjective_scale: [1, 10]\n", "expected 3 finite positive factors"),
        ("name: t\nproblem: zdt1\nobjective_scale: [1, -2]\n", "expected 2 finite positive factors"),
        (
            "name: t\nobjective_scale: [1, 1, 1]\nroads:\n  - name: r\n    segments:\n      - flat: {length: 300}\n",
            "only benchmark problems",
        ),
    ] {
        let e = load(text).unwrap_err().to_string();
        assert!(e.contains("objective_scale") && e.contains(want), "{e}");
    }
}

const RANDOM: &str = "name: t\nroads:\n  - name: r\n    segments:\n      - iso8608: {class: C, length: 300, seed: 1}\n";

#[test]
fn scenarios_resolve_to_weighted_conditions() {
    let e = load(&format!(
        "{RANDOM}scenarios:\n  realisations: 3\n  loads:\n    - {{name: driver, weight: 3}}\n    - {{name: loaded, weight: 1, vehicle: {{sprung_mass: 1850, a: 1.7, b: 2.1}}}}\n  speeds:\n    - {{speed: 10}}\n    - {{speed: 15, weight: 3}}\n  statistic: {{cvar: 0.8}}\n  constraints: {{probability: 0.9}}\n"
    ))
    .unwrap();
    let sc = &e.main().car().unwrap().scenarios;
    assert_eq!(sc.realisations, 3);
    assert_eq!(sc.loads[0].name, "driver");
    assert_eq!(sc.loads[1].vehicle.sprung_mass, 1850.0);
    // What the load does not say is the variant's vehicle.
    assert_eq!(
        sc.loads[1].vehicle.pitch_inertia,
        Vehicle::default().pitch_inertia
    );
    assert_eq!(
        sc.aggregate.statistic,
        crate::problems::Statistic::Cvar(0.8)
    );
    assert_eq!(
        sc.aggregate.feasibility,
        crate::problems::Feasibility::Probability(0.9)
    );
    let c = sc.conditions(&[0, 1, 2]);
    assert_eq!(c.len(), 12);
    let total: f64 = c.iter().map(|c| c.weight).sum();
    assert!((total - 1.0).abs() < 1e-12);
    // driver (3/4) at 15 m/s (3/4) on one of three realisations.
    assert!((c[1].weight - 0.75 * 0.75 / 3.0).abs() < 1e-15);
    assert_eq!(c[1].vehicle.speed, 15.0);
    assert_eq!(c[2].vehicle.a, 1.7);
    // Realisations of the scenarios are never the validation's, and two
    // seeds' blocks never meet (K is at most MAX_SCENARIOS).
    let r = super::scenarios::Scenarios::road_realisation;
    assert!(r(0, 0) > limits::MAX_REALISATIONS);
    let last = super::scenarios::MAX_SCENARIOS - 1;
    for seed in [0, 1, 7, (1 << 40) - 2] {
        assert!(r(seed, last) < r(seed + 1, 0), "seed {seed}");
    }
    // Without the block: one condition, the vehicle as written.
    let e = load(RANDOM).unwrap();
    let sc = &e.main().car().unwrap().scenarios;
    assert!(!sc.is_many());
    assert_eq!(sc.conditions(&[0]).len(), 1);
}

#[test]
fn bad_scenarios_are_named() {
    let cases = [
        ("scenarios: {realisations: 0}", "scenarios.realisations"),
        (
            "scenarios: {realisations: 1000, speeds: [{speed: 10}, {speed: 12}], loads: [{name: a}, {name: b}, {name: c}, {name: d}, {name: e}, {name: f}]}",
            "12000 scenarios a road set",
        ),
        ("scenarios: {speeds: [{speed: -1}]}", "scenarios.speeds[0].speed"),
        (
            "scenarios: {speeds: [{speed: 10, weight: 0}]}",
            "scenarios.speeds[0].weight",
        ),
        (
            "scenarios: {loads: [{name: a}, {name: a}]}",
            "`a` names two loads",
        ),
        ("scenarios: {loads: [{name: a, weight: .nan}]}", "scenarios.loads[0].weight"),
        (
            "scenarios: {loads: [{name: a, vehicle: {sprung_mass: -5}}]}",
            "scenarios.loads[0].vehicle",
        ),
        (
            "scenarios: {loads: [{name: a, vehicle: {wheels: 6}}]}",
            "unknown field `wheels`",
        ),
        ("scenarios: {statistic: {cvar: 1.0}}", "scenarios.statistic.cvar"),
        ("scenarios: {statistic: median}", "scenarios"),
        (
            "scenarios: {constraints: {probability: 0}}",
            "scenarios.constraints.probability",
        ),
        ("scenarios: {realisation: 2}", "unknown field `realisation`"),
    ];
    for (extra, want) in cases {
        let e = load(&format!("{RANDOM}{extra}\n")).unwrap_err().to_string();
        assert!(e.contains(want), "{extra}: {e}");
        assert!(e.contains("exp.yaml"), "{extra}: {e}");
    }
    // Every scenario's wheel inputs are kept: sizes that do not fit are refused.
    let e = load(&format!(
        "{RANDOM}simulation: {{duration: 15, dt: 0.0001}}\nscenarios: {{realisations: 10000}}\n"
    ))
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("scenarios.realisations") && e.contains("memory"),
        "{e}"
    );
    let e = load("name: t\nproblem: zdt1\nscenarios: {realisations: 2}\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("scenarios") && e.contains("full-car"), "{e}");
}

#[test]
fn round_takes_each_variable_to_its_kinds_nearest_step_and_bad_steps_name_the_key() {
    let e = load(&format!("{MIN}round: {{stiffness: 500, damping: 50}}\n")).unwrap();
    let r = e.round.unwrap();
    let names: Vec<String> = [
        "front_stiffness",
        "rear_stiffness",
        "front_damping",
        "rear_damping",
        "front_anti_roll_bar",
        "front_rebound_ratio",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let x = [20_254.0, 31_749.9, 1_747.0, 1_724.9, 12_260.0, 1.37];
    // Springs and bars to 500 N/m, dampers to 50 Ns/m, rebound ratios kept
    // (no step given).
    assert_eq!(
        r.round(&names, &x),
        vec![20_500.0, 31_500.0, 1_750.0, 1_700.0, 12_500.0, 1.37]
    );
    assert!(load(MIN).unwrap().round.is_none());
    for (bad, key) in [
        ("{stiffness: 0}", "round.stiffness"),
        ("{damping: -50}", "round.damping"),
        ("{rebound_ratio: 3}", "round.rebound_ratio"),
        ("{stiffness: .nan}", "round.stiffness"),
    ] {
        let err = load(&format!("{MIN}round: {bad}\n"))
            .unwrap_err()
            .to_string();
        assert!(err.contains(key), "{bad}: {err}");
    }
    assert!(load(&format!("{MIN}round: {{springs: 500}}\n")).is_err());
}

#[test]
fn the_evaluation_set_is_the_one_duty_cycle_the_union_of_several_or_the_variant_named() {
    let variants = "variants:\n  plain: {}\n  loads:\n    scenarios:\n      loads:\n        - {name: driver, weight: 3}\n        - {name: loaded, vehicle: {sprung_mass: 1850}}\n  speeds:\n    vehicle: {sprung_mass: 1700}\n    scenarios:\n      loads:\n        - {name: loaded, vehicle: {sprung_mass: 1850}}\n        - {name: driver}\n      speeds:\n        - {speed: 10}\n        - {speed: 20, weight: 3}\n      statistic: worst\n";
    // No variant with several conditions: no set of its own.
    assert!(load(RANDOM).unwrap().evaluation.is_none());
    // One: its conditions as they are.
    let one = load(&format!(
        "{RANDOM}variants:\n  plain: {{}}\n  loads:\n    scenarios:\n      loads:\n        - {{name: driver}}\n        - {{name: loaded, vehicle: {{sprung_mass: 1850}}}}\n"
    ))
    .unwrap();
    let e = one.evaluation.as_ref().unwrap();
    assert_eq!((e.variant, e.name()), (1, "loads".to_string()));
    assert_eq!(e.car.scenarios, one.variants[1].car().unwrap().scenarios);
    // Two: every load and speed of either, each by its mean weight.
    let two = load(&format!("{RANDOM}{variants}")).unwrap();
    let e = two.evaluation.as_ref().unwrap();
    assert_eq!((e.variant, e.name()), (1, "loads + speeds".to_string()));
    let sc = &e.car.scenarios;
    let names: Vec<&str> = sc.loads.iter().map(|l| l.name.as_str()).collect();
    // `speeds`' driver is another car (1700 kg), so a load of its own; its
    // `loaded` is the same vehicle as `loads`' and is joined.
    assert_eq!(names, ["driver", "loaded", "driver (speeds)"]);
    let w: Vec<f64> = sc.loads.iter().map(|l| l.weight).collect();
    for (got, want) in w.iter().zip([0.75 / 2.0, (0.25 + 0.5) / 2.0, 0.5 / 2.0]) {
        assert!((got - want).abs() < 1e-15, "{w:?}");
    }
    assert_eq!(sc.loads[2].vehicle.sprung_mass, 1700.0);
    let speeds: Vec<(Option<f64>, f64)> = sc.speeds.iter().map(|s| (s.speed, s.weight)).collect();
    assert_eq!(
        speeds,
        [
            (None, 0.5),
            (Some(10.0), 0.25 / 2.0),
            (Some(20.0), 0.75 / 2.0)
        ]
    );
    let total: f64 = sc.conditions(&[1]).iter().map(|c| c.weight).sum();
    assert!((total - 1.0).abs() < 1e-12);
    // The first's statistic (`mean`), not the second's `worst`.
    assert_eq!(
        sc.aggregate,
        two.variants[1].car().unwrap().scenarios.aggregate
    );
    // `verdict.on` names the variant; the plain one is a set too (the vehicle
    // as written), and the name is part of the results' hash.
    let on = load(&format!("{RANDOM}{variants}verdict: {{on: plain}}\n")).unwrap();
    let e = on.evaluation.as_ref().unwrap();
    assert_eq!((e.variant, e.name()), (0, "plain".to_string()));
    assert_eq!(
        e.car.scenarios.loads.len() * e.car.scenarios.speeds.len(),
        1
    );
    assert_ne!(on.hash(false).unwrap(), two.hash(false).unwrap());
    let margin = load(&format!("{RANDOM}{variants}verdict: {{margin: 1}}\n")).unwrap();
    assert_eq!(margin.hash(false).unwrap(), two.hash(false).unwrap());
    // A name that is not a variant is refused naming the key and the choices.
    let err = load(&format!("{RANDOM}{variants}verdict: {{on: duty}}\n"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("verdict.on")
            && err.contains("`duty`")
            && err.contains("`plain`, `loads`, `speeds`"),
        "{err}"
    );
}
