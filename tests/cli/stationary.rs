//! The command line on validation and stationary roads: re-seeded roads bit
//! for bit, expected values from the frequency response, the frequency
//! responses and the speed × class map against the stationary model.

use crate::common::{quick, run, write};
use suspension_lab::results::Table;

#[test]
fn validation_rows_reproduce_an_evaluate_of_the_reseeded_road_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    assert_eq!(run(d, &[s, "--quiet"]).code, 0);
    let g = Table::read_parquet(&d.join("results/quick/generalisation.parquet")).unwrap();
    let (road, design, real) = (
        g.str("road").unwrap(),
        g.str("design").unwrap(),
        g.i64("realisation").unwrap(),
    );
    // quick.yaml validates on realisations 1…3 (and 0, the road as written).
    assert_eq!(*real.iter().max().unwrap(), 3);
    // `evaluate --realisation r` of paper_road must give the numbers of the
    // validation's realisation r, to the last bit.
    for r in [0i64, 2] {
        let out = run(
            d,
            &["evaluate", s, "--json", "--realisation", &r.to_string()],
        );
        assert_eq!(out.code, 0, "{}", out.stderr);
        let mut compared = 0;
        for line in out.stdout.lines() {
            let e: serde_json::Value = serde_json::from_str(line).unwrap();
            if e["road"] != "paper_road" {
                continue;
            }
            let i = (0..g.height())
                .find(|&i| {
                    road[i] == "paper_road" && e["design"] == design[i].as_str() && real[i] == r
                })
                .unwrap_or_else(|| panic!("no row for {} at realisation {r}", e["design"]));
            for k in [
                "J1",
                "J2",
                "J3",
                "max_suspension_travel",
                "max_roll",
                "max_pitch",
                "wk_accel",
            ] {
                // Both sides as serde_json prints them, the shortest text that
                // round-trips, so equal text is equal bits. The line's own text
                // is compared: parsing it back may round in the last digit.
                let text = line
                    .split(&format!("\"{k}\":"))
                    .nth(1)
                    .and_then(|s| s.split([',', '}']).next())
                    .unwrap();
                assert_eq!(
                    text,
                    serde_json::to_string(&g.f64(k).unwrap()[i]).unwrap(),
                    "{k} of {} at realisation {r}",
                    e["design"]
                );
            }
            compared += 1;
        }
        assert_eq!(compared, 2, "baseline and the paper's design");
    }
    // Selected designs carry their algorithm and seed; the others "" and -1.
    let (alg, seed) = (g.str("algorithm").unwrap(), g.i64("seed").unwrap());
    for i in 0..g.height() {
        if design[i] == "baseline" || design[i] == "paper_optimized" {
            assert!(alg[i].is_empty() && seed[i] == -1);
        } else {
            assert!(design[i].contains(&format!("/{}/seed{}", alg[i], seed[i])));
        }
    }
}

#[test]
fn a_stationary_road_set_is_evaluated_from_its_expected_values() {
    use suspension_lab::model::stationary::{expected, StationaryRoad};
    use suspension_lab::model::{Suspension, Vehicle};
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = write(
        d,
        "st.yaml",
        "name: st\nroads:\n  - name: c_expected\n    stationary: {class: C, band: [0.05, 1.0]}\n",
    );
    let out = run(d, &["evaluate", spec.to_str().unwrap(), "--json"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let line = out.stdout.lines().next().unwrap();
    let e = expected(
        &Vehicle::default(),
        &Suspension::baseline(),
        &StationaryRoad {
            gd0: 256e-6,
            band: [0.05, 1.0],
            waviness: 2.0,
            coherence: None,
        },
    );
    // The line's own text against the library's value, printed the same way.
    let field = |k: &str| {
        line.split(&format!("\"{k}\":"))
            .nth(1)
            .and_then(|s| s.split([',', '}']).next())
            .unwrap()
            .to_string()
    };
    assert_eq!(field("J1"), serde_json::to_string(&e.j1).unwrap());
    assert_eq!(field("J3"), serde_json::to_string(&e.j3).unwrap());
    // Peaks are three standard deviations unless the spec says otherwise.
    assert_eq!(
        field("max_roll"),
        serde_json::to_string(&(3.0 * e.sigma_roll)).unwrap()
    );
    assert_eq!(field("road"), "\"c_expected\"");
    // Bad values name the key with its line.
    for (text, needle) in [
        (
            "stationary: {class: Q}",
            "roads[0].stationary.class (line 4",
        ),
        (
            "stationary: {class: C, band: [1, 0.5]}",
            "roads[0].stationary.band",
        ),
        (
            "stationary: {class: C, peak_factor: 0}",
            "stationary.peak_factor",
        ),
        (
            "stationary: {class: C, coherence: {exponential: -1}}",
            "roads[0].stationary.coherence.exponential",
        ),
        (
            "stationary: {class: C, coherence: {isotropic: 1}}",
            "unknown variant `isotropic`, expected `exponential`",
        ),
    ] {
        let s = write(
            d,
            "bad.yaml",
            &format!("name: st\nroads:\n  - name: r\n    {text}\n"),
        );
        let out = run(d, &["evaluate", s.to_str().unwrap(), "--json"]);
        assert_eq!(out.code, 2, "{text}");
        assert!(out.stderr.contains(needle), "{text}: {}", out.stderr);
    }
    // Optimised on: the fronts hold the expected values themselves (the
    // optimiser saw them, noise-free); the designs are validated on a
    // sampled road set `validation.on` names, and there is no time history.
    let opt = "name: st\nsimulation: {duration: 4.0, dt: 0.001}\nroads:\n  - name: r\n    stationary: {class: C}\n  - name: s\n    segments:\n      - iso8608: {class: C, length: 80, seed: 4}\nalgorithms: [{nsga2: {population: 8, generations: 2}}]\nseeds: [1]\nvalidation: {realisations: 2, on: [s]}\nvariants:\n  tuned:\n    roads: [r]\n";
    let s = write(d, "opt.yaml", opt);
    let out = run(d, &["run", s.to_str().unwrap(), "--quiet"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let res = d.join("results/st");
    let f = Table::read_parquet(&res.join("fronts.parquet")).unwrap();
    let cols = [
        "front_stiffness",
        "rear_stiffness",
        "front_damping",
        "rear_damping",
    ];
    let x: Vec<&[f64]> = cols.iter().map(|c| f.f64(c).unwrap()).collect();
    let (j1, j2, j3, roll) = (
        f.f64("J1").unwrap(),
        f.f64("J2").unwrap(),
        f.f64("J3").unwrap(),
        f.f64("max_roll").unwrap(),
    );
    assert!(f.height() > 0);
    let road_c = StationaryRoad {
        gd0: 256e-6,
        band: [0.011, 2.83],
        waviness: 2.0,
        coherence: None,
    };
    for i in 0..f.height() {
        let design = Suspension::front_rear(x[0][i], x[1][i], x[2][i], x[3][i]);
        let e = expected(&Vehicle::default(), &design, &road_c);
        assert_eq!((j1[i], j2[i], j3[i]), (e.j1, e.j2, e.j3));
        assert_eq!(roll[i], 3.0 * e.sigma_roll);
    }
    let g = Table::read_parquet(&res.join("generalisation.parquet")).unwrap();
    let (road, tuned_on, real) = (
        g.str("road").unwrap(),
        g.str("tuned_on").unwrap(),
        g.i64("realisation").unwrap(),
    );
    assert!((0..g.height()).all(|i| road[i] == "s"));
    assert!((0..g.height()).any(|i| tuned_on[i] == "r"));
    assert_eq!(*real.iter().max().unwrap(), 2);
    let t = Table::read_parquet(&res.join("timeseries.parquet")).unwrap();
    assert!(t.str("road").unwrap_or(&[]).iter().all(|r| r != "r"));
    let md = std::fs::read_to_string(d.join("reports/st/report.md")).unwrap();
    assert!(md.contains("| s | r | NSGA-II selected |"), "{md}");
    // `validation.on` names a sampled road set of the spec.
    for (on, needle) in [
        (
            "[nope]",
            "`nope` is not a road set of the spec; expected one of r, s",
        ),
        ("[r]", "`r` is stationary"),
    ] {
        let bad = write(
            d,
            "bad_on.yaml",
            &opt.replace("on: [s]", &format!("on: {on}")),
        );
        let out = run(d, &["run", bad.to_str().unwrap(), "--quiet"]);
        assert_eq!(out.code, 2, "{on}");
        assert!(
            out.stderr.contains(needle) && out.stderr.contains("validation.on"),
            "{on}: {}",
            out.stderr
        );
    }
}

#[test]
fn the_frequency_responses_and_the_speed_class_map_agree_with_the_stationary_model() {
    use suspension_lab::model::stationary::gains;
    use suspension_lab::model::{Suspension, Vehicle};
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    assert_eq!(run(d, &[spec.to_str().unwrap(), "--quiet"]).code, 0);
    let res = d.join("results/quick");
    // The gains are the model's: the published design's at every stored frequency.
    let r = Table::read_parquet(&res.join("frequency_response.parquet")).unwrap();
    let (design, f, accel, tire, roll) = (
        r.str("design").unwrap(),
        r.f64("frequency").unwrap(),
        r.f64("accel_gain").unwrap(),
        r.f64("tire_gain").unwrap(),
        r.f64("roll_gain").unwrap(),
    );
    let v = Vehicle::default();
    let mut n = 0;
    for i in (0..r.height()).filter(|&i| design[i] == "paper_optimized") {
        let g = gains(&v, &Suspension::paper_optimized(), f[i]);
        assert_eq!((accel[i], tire[i], roll[i]), (g.accel, g.tire, g.roll));
        n += 1;
    }
    assert_eq!(n, 241);
    assert!(f
        .iter()
        .all(|x| (0.5 * (1.0 - 1e-12)..=30.0 * (1.0 + 1e-12)).contains(x)));
    for name in ["baseline", "front_rear/nsga2", "expectation/nsga2"] {
        assert!(design.iter().any(|d| d == name), "{name}");
    }
    // The map at the study's own speed and class is the stationary road set
    // the study evaluates: the published design's improvement on d_expected.
    let m = Table::read_parquet(&res.join("speed_class.parquet")).unwrap();
    let (md, speed, class, imp, feasible) = (
        m.str("design").unwrap(),
        m.f64("speed").unwrap(),
        m.str("class").unwrap(),
        m.f64("J1_improvement").unwrap(),
        m.bool("feasible").unwrap(),
    );
    let des = Table::read_parquet(&res.join("designs.parquet")).unwrap();
    let (dv, dr, dd, dj1) = (
        des.str("variant").unwrap(),
        des.str("road").unwrap(),
        des.str("design").unwrap(),
        des.f64("J1").unwrap(),
    );
    let j1_of = |name: &str| {
        (0..des.height())
            .find(|&i| dv[i] == "expectation" && dr[i] == "d_expected" && dd[i] == name)
            .map(|i| dj1[i])
            .unwrap()
    };
    let want = 100.0 * (j1_of("baseline") - j1_of("paper_optimized")) / j1_of("baseline");
    let at = (0..m.height())
        .find(|&i| md[i] == "paper_optimized" && speed[i] == 15.0 && class[i] == "D")
        .unwrap();
    assert!((imp[at] - want).abs() < 1e-9, "{} vs {want}", imp[at]);
    // 13 speeds × 5 classes per design; improvements the same on every class
    // at one speed (linearity), feasibility lost only towards the rough classes.
    assert_eq!(
        (0..m.height())
            .filter(|&i| md[i] == "paper_optimized")
            .count(),
        65
    );
    for i in 0..m.height() {
        for j in (0..m.height()).filter(|&j| md[j] == md[i] && speed[j] == speed[i]) {
            assert!((imp[i] - imp[j]).abs() < 1e-9);
            if class[j] < class[i] && !feasible[j] {
                assert!(
                    !feasible[i],
                    "smoother class {} infeasible but {} not",
                    class[j], class[i]
                );
            }
        }
    }
}
