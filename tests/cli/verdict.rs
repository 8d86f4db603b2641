//! The verdict decides: a spec whose bounds allow only worse designs keeps the
//! baseline, a study whose pick clears the margin builds it, the margin alone
//! turns one into the other on the same results, `verdict.json` carries the
//! numbers the generalisation rows give, and the warnings are raised.

use crate::common::{run, write};
use suspension_lab::results::{Table, Values};

/// A road whose pothole lies past the distance driven (15 m/s × 10 s), two
/// seeds, a tiny NSGA-II, validation on three fresh realisations, and `extra`.
fn spec(extra: &str) -> String {
    format!(
        "name: t
vehicle: {{speed: 15}}
simulation: {{duration: 10.0, dt: 0.001}}
roads:
  - name: r
    segments:
      - iso8608: {{class: C, length: 150, seed: 1}}
      - bump: {{kind: pothole, height: 0.05, length: 1.0}}
      - flat: {{length: 20}}
algorithms:
  - nsga2: {{population: 12, generations: 4}}
seeds: [1, 2]
validation: {{realisations: 3}}
{extra}"
    )
}

fn verdict(dir: &std::path::Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("results/t/verdict.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn kinds(v: &serde_json::Value) -> Vec<String> {
    v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["kind"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn bounds_that_allow_only_worse_designs_keep_the_baseline() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Springs and dampers far stiffer than the baseline's: every design
    // rides worse (J1), whatever the optimiser does.
    write(
        d,
        "t.yaml",
        &spec("bounds: {stiffness: [150000, 200000], damping: [9000, 10000]}\nbaseline: {front_stiffness: 30000, rear_stiffness: 32000, front_damping: 1500, rear_damping: 1600}\n"),
    );
    let o = run(d, &["run", "t.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v = verdict(d);
    assert_eq!(v["decision"], "keep_baseline", "{v:#}");
    assert!(v["variant"].is_null() && v["seed"].is_null());
    // The design kept is the baseline the spec writes.
    assert_eq!(
        v["design"]["front_stiffness"].as_f64(),
        Some(30000.0),
        "{v:#}"
    );
    for c in v["candidates"].as_array().unwrap() {
        assert_eq!(c["clears_margin"], false, "{c:#}");
        assert!(c["delivered"]["J1"].as_f64().unwrap() < 0.0, "{c:#}");
    }
    assert!(v["shortfall"]["J1"].as_f64().unwrap() < 0.0, "{v:#}");
    // The never-driven pothole and the two seeds are warned of, in the file
    // and on stderr.
    let k = kinds(&v);
    assert!(k.contains(&"event_beyond_distance".to_string()), "{k:?}");
    assert!(k.contains(&"too_few_seeds".to_string()), "{k:?}");
    assert!(o.stderr.contains("seeds (too_few_seeds)"), "{}", o.stderr);
    assert!(o.stderr.contains("verdict: keep baseline"), "{}", o.stderr);
    let md = std::fs::read_to_string(d.join("reports/t/report.md")).unwrap();
    let verdict_section = &md[md.find("## Verdict").unwrap()..];
    assert!(
        verdict_section.starts_with("## Verdict\n\n**Keep the baseline**"),
        "{}",
        &verdict_section[..300.min(verdict_section.len())]
    );
}

#[test]
fn a_pick_that_clears_the_margin_is_built_and_the_margin_alone_decides() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // One objective, softer dampers allowed: the best J1 of the front rides
    // better than the baseline on every fresh realisation.
    let extra = "objectives: [J1]\nbounds: {stiffness: [15000, 25000], damping: [600, 1500]}\n";
    write(d, "t.yaml", &spec(extra));
    let o = run(d, &["run", "t.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v = verdict(d);
    assert_eq!(v["decision"], "build", "{v:#}");
    let lo = v["interval"]["J1"][0].as_f64().unwrap();
    assert!(lo >= 0.5, "{v:#}");
    // The delivered gain is the mean, over the fresh realisations, of the
    // built run's J1 against the baseline's on the same realisation, from
    // the generalisation rows' own J1.
    let g = Table::read_parquet(&d.join("results/t/generalisation.parquet")).unwrap();
    let (Some(Values::Str(design)), Some(Values::I64(real)), Some(Values::F64(j1))) =
        (g.get("design"), g.get("realisation"), g.get("J1"))
    else {
        panic!("generalisation columns: {:?}", g.names());
    };
    let id = format!("main/nsga2/seed{}", v["seed"].as_u64().unwrap());
    let of = |who: &str, r: i64| {
        (0..design.len())
            .find(|&i| design[i] == who && real[i] == r)
            .map(|i| j1[i])
            .unwrap()
    };
    let gains: Vec<f64> = (1..=3)
        .map(|r| 100.0 * (of("baseline", r) - of(&id, r)) / of("baseline", r))
        .collect();
    let mean = gains.iter().sum::<f64>() / 3.0;
    assert!(
        (v["delivered"]["J1"].as_f64().unwrap() - mean).abs() < 1e-9,
        "{mean} {v:#}"
    );
    // Every index better on a realisation exactly where its gain is positive.
    let share = gains.iter().filter(|x| **x > 0.0).count() as f64 / 3.0;
    let built = v["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["seed"] == v["seed"] && c["variant"] == v["variant"])
        .unwrap();
    assert_eq!(built["every_index_better"].as_f64(), Some(share));
    assert!(o.stderr.contains("verdict: build"), "{}", o.stderr);
    let md = std::fs::read_to_string(d.join("reports/t/report.md")).unwrap();
    assert!(md.contains("## Verdict\n\n**Build**: "), "{md}");

    // The same results under a margin above the gain: keep the baseline.
    write(
        d,
        "t.yaml",
        &spec(&format!(
            "{extra}verdict: {{margin: {}}}\n",
            (lo + 1.0).ceil()
        )),
    );
    let o = run(d, &["report", "t.yaml"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert_eq!(verdict(d)["decision"], "keep_baseline");
}

#[test]
fn an_impossible_margin_is_refused_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "t.yaml", &spec("verdict: {margin: -1}\n"));
    let o = run(d, &["run", "t.yaml", "--quiet"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("verdict.margin"), "{}", o.stderr);
    assert_eq!(o.stderr.trim().lines().count(), 1, "{}", o.stderr);
}

#[test]
fn a_duty_cycle_and_a_plain_variant_are_weighed_on_one_evaluation_set() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let extra = "variants:
  plain: {}
  cycle:
    scenarios:
      loads:
        - {name: driver, weight: 0.6}
        - {name: loaded, weight: 0.4, vehicle: {sprung_mass: 1850}}
      speeds:
        - {speed: 12, weight: 0.5}
        - {speed: 18, weight: 0.5}
";
    write(d, "t.yaml", &spec(extra));
    let o = run(d, &["run", "t.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let read = |f: &str| Table::read_parquet(&d.join("results/t").join(f)).unwrap();
    let (set, gen) = (read("verdict_set.parquet"), read("generalisation.parquet"));
    let rows = |t: &Table| -> Vec<(String, String, i64, u64)> {
        let (
            Some(Values::Str(v)),
            Some(Values::Str(id)),
            Some(Values::I64(r)),
            Some(Values::F64(j1)),
        ) = (
            t.get("variant"),
            t.get("design"),
            t.get("realisation"),
            t.get("J1"),
        )
        else {
            panic!("{:?}", t.names());
        };
        (0..v.len())
            .map(|i| (v[i].clone(), id[i].clone(), r[i], j1[i].to_bits()))
            .collect()
    };
    let (set, gen) = (rows(&set), rows(&gen));
    // The cycle's own designs and its baseline: the set holds exactly what
    // the cycle's validation measured under its loads and speeds.
    let in_gen = |v: &str, id: &str, r: i64| {
        gen.iter()
            .find(|g| g.0 == v && g.1 == id && g.2 == r)
            .map(|g| g.3)
    };
    let mut cycle_rows = 0;
    for (v, id, r, bits) in &set {
        assert!((1..=3).contains(r), "realisation {r}");
        if v == "cycle" {
            cycle_rows += 1;
            assert_eq!(in_gen("cycle", id, *r), Some(*bits), "{id} r{r}");
        }
        if id == "baseline" {
            assert_eq!(
                in_gen("cycle", "baseline", *r),
                Some(*bits),
                "baseline r{r}"
            );
        }
        // The plain variant's designs are weighed under the cycle's
        // conditions, not the vehicle as written.
        if v == "plain" && id != "baseline" {
            assert_ne!(in_gen("plain", id, *r), Some(*bits), "{id} r{r}");
        }
    }
    assert_eq!(cycle_rows, 2 * 3, "two seeds' picks on three realisations");
    let v = verdict(d);
    assert_eq!(v["evaluation_set"]["scenarios"], 4, "{v:#}");
    assert_eq!(v["evaluation_set"]["realisations"], 3, "{v:#}");
    assert!(
        v["excluded_variants"].as_array().unwrap().is_empty(),
        "{v:#}"
    );
    let variants: Vec<&str> = v["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["variant"].as_str().unwrap())
        .collect();
    assert!(
        variants.contains(&"plain") && variants.contains(&"cycle"),
        "{variants:?}"
    );
}

/// The baseline's J1 bits per realisation in a results file, for `variant`.
fn baseline_j1(file: &std::path::Path, variant: &str) -> Vec<(i64, u64)> {
    let t = Table::read_parquet(file).unwrap();
    let (Some(Values::Str(v)), Some(Values::Str(id)), Some(Values::I64(r)), Some(Values::F64(j1))) = (
        t.get("variant"),
        t.get("design"),
        t.get("realisation"),
        t.get("J1"),
    ) else {
        panic!("{:?}", t.names());
    };
    let mut out: Vec<(i64, u64)> = (0..v.len())
        .filter(|&i| v[i] == variant && id[i] == "baseline" && r[i] > 0)
        .map(|i| (r[i], j1[i].to_bits()))
        .collect();
    out.sort();
    out
}

#[test]
fn two_duty_cycles_are_weighed_on_the_union_of_their_conditions_or_on_the_variant_named() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // One cycle of loads at the vehicle's speed, one of speeds with the
    // vehicle as written: their union is three loads × three speeds.
    let cycles = "variants:
  plain: {}
  loads:
    scenarios:
      loads:
        - {name: driver}
        - {name: loaded, vehicle: {sprung_mass: 1850}}
  speeds:
    scenarios:
      speeds:
        - {speed: 12}
        - {speed: 18}
";
    write(d, "t.yaml", &spec(cycles));
    let o = run(d, &["run", "t.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let set = baseline_j1(&d.join("results/t/verdict_set.parquet"), "plain");
    assert_eq!(set.len(), 3, "{set:?}");
    let v = verdict(d);
    assert_eq!(v["evaluation_set"]["scenarios"], 9, "{v:#}");
    assert_eq!(
        v["evaluation_set"]["conditions_of"], "loads + speeds",
        "{v:#}"
    );
    let mut variants: Vec<&str> = v["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["variant"].as_str().unwrap())
        .collect();
    variants.dedup();
    assert_eq!(variants, ["plain", "loads", "speeds"], "{v:#}");
    let report = std::fs::read_to_string(d.join("reports/t/report.md")).unwrap();
    assert!(
        report
            .contains("the union of `loads`'s and `speeds`'s loads and speeds (3 loads × 3 speeds"),
        "{report}"
    );
    // The union written out as one variant's scenarios (weights that
    // normalise exactly: each cycle's share halved), validated on its own:
    // its baseline is the set's, bit for bit.
    let written = "scenarios:
  loads:
    - {name: driver, weight: 1}
    - {name: loaded, weight: 1, vehicle: {sprung_mass: 1850}}
    - {name: vehicle, weight: 2}
  speeds:
    - {speed: 15, weight: 2}
    - {speed: 12, weight: 1}
    - {speed: 18, weight: 1}
";
    let other = tempfile::tempdir().unwrap();
    write(other.path(), "t.yaml", &spec(written));
    let o = run(other.path(), &["run", "t.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let by_hand = baseline_j1(
        &other.path().join("results/t/generalisation.parquet"),
        "main",
    );
    assert_eq!(set, by_hand);
    // `verdict.on` names the plain variant: the set is the vehicle as
    // written, its baseline the plain variant's validation.
    write(
        d,
        "t.yaml",
        &spec(&format!("{cycles}verdict: {{on: plain}}\n")),
    );
    let o = run(d, &["run", "t.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v = verdict(d);
    assert_eq!(v["evaluation_set"]["scenarios"], 1, "{v:#}");
    assert_eq!(
        baseline_j1(&d.join("results/t/verdict_set.parquet"), "plain"),
        baseline_j1(&d.join("results/t/generalisation.parquet"), "plain")
    );
}

#[test]
fn each_runs_knees_are_its_fronts_best_on_comfort_and_on_road_holding_no_worse_elsewhere() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "t.yaml",
        &spec("tolerances: {stiffness: 0, damping: 0, draws: 2}\n"),
    );
    let o = run(d, &["run", "t.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let read = |f: &str| Table::read_parquet(&d.join("results/t").join(f)).unwrap();
    let (fronts, designs, knees) = (
        read("fronts.parquet"),
        read("designs.parquet"),
        read("knees.parquet"),
    );
    const VARS: [&str; 4] = [
        "front_stiffness",
        "rear_stiffness",
        "front_damping",
        "rear_damping",
    ];
    // The baseline in sample, on the road tuned to.
    let (dn, dm): (&[String], Vec<&[f64]>) = (
        designs.str("design").unwrap(),
        ["J1", "J2", "J3"]
            .iter()
            .map(|m| designs.f64(m).unwrap())
            .collect(),
    );
    let b = dn.iter().position(|n| n == "baseline").unwrap();
    let base: Vec<f64> = dm.iter().map(|c| c[b]).collect();
    let gain = |k: usize, v: f64| 100.0 * (base[k] - v) / base[k];
    let (seed, feasible) = (
        fronts.i64("seed").unwrap(),
        fronts.bool("feasible").unwrap(),
    );
    let fm: Vec<&[f64]> = ["J1", "J2", "J3"]
        .iter()
        .map(|m| fronts.f64(m).unwrap())
        .collect();
    let fv: Vec<&[f64]> = VARS.iter().map(|v| fronts.f64(v).unwrap()).collect();
    let (kk, ks, kr) = (
        knees.str("knee").unwrap(),
        knees.i64("seed").unwrap(),
        knees.i64("realisation").unwrap(),
    );
    let kv: Vec<&[f64]> = VARS.iter().map(|v| knees.f64(v).unwrap()).collect();
    let mut found = 0;
    for s in [1, 2] {
        for (k, name) in [(0, "J1"), (1, "J2")] {
            // NSGA-II picks from its front: the best on index k among the
            // feasible front designs no worse than the baseline elsewhere.
            let best = (0..fronts.height())
                .filter(|&i| seed[i] == s && feasible[i])
                .filter(|&i| (0..3).all(|o| o == k || gain(o, fm[o][i]) >= 0.0))
                .fold(None, |acc: Option<usize>, i| match acc {
                    Some(j) if gain(k, fm[k][j]) >= gain(k, fm[k][i]) => acc,
                    _ => Some(i),
                });
            let rows: Vec<usize> = (0..knees.height())
                .filter(|&i| ks[i] == s && kk[i] == name)
                .collect();
            match best {
                None => assert!(rows.is_empty(), "seed {s} {name}"),
                Some(j) => {
                    found += 1;
                    let mut rs: Vec<i64> = rows.iter().map(|&i| kr[i]).collect();
                    rs.sort();
                    assert_eq!(
                        rs,
                        [1, 2, 3],
                        "seed {s} {name}: one row per fresh realisation"
                    );
                    for &i in &rows {
                        let want: Vec<f64> = fv.iter().map(|c| c[j]).collect();
                        let got: Vec<f64> = kv.iter().map(|c| c[i]).collect();
                        assert_eq!(got, want, "seed {s} {name}");
                    }
                }
            }
        }
    }
    assert!(found > 0, "no run had a knee");
    // The verdict weighs each median-seed knee that is another design than
    // the pick, its delivered gain the mean of its rows.
    let v = verdict(d);
    let imp = knees.f64("J1_improvement").unwrap();
    let mut seen_knee = false;
    for c in v["candidates"].as_array().unwrap() {
        let label = c["label"].as_str().unwrap();
        let name = match label {
            "comfort-first" => "J1",
            "road-holding-first" => "J2",
            _ => continue,
        };
        let s = c["seed"].as_i64().unwrap();
        let rows: Vec<usize> = (0..knees.height())
            .filter(|&i| ks[i] == s && kk[i] == name)
            .collect();
        let mean = rows.iter().map(|&i| imp[i]).sum::<f64>() / rows.len() as f64;
        let got = c["delivered"]["J1"].as_f64().unwrap();
        assert!((got - mean).abs() < 1e-9, "{label}: {got} vs {mean}");
        // Its tolerance draws are its own: at zero tolerance, every draw
        // delivers what it does.
        let t = read("tolerance.parquet");
        let (tk, ts, tj) = (
            t.str("knee").unwrap(),
            t.i64("seed").unwrap(),
            t.f64("J1_improvement").unwrap(),
        );
        let draws: Vec<f64> = (0..t.height())
            .filter(|&i| ts[i] == s && tk[i] == name)
            .map(|i| tj[i])
            .collect();
        assert_eq!(draws.len(), 3, "{label}: the design and two draws");
        for x in draws {
            assert!((x - mean).abs() < 1e-9, "{label}: {x} vs {mean}");
        }
        seen_knee = true;
    }
    assert!(seen_knee, "no knee among the candidates");
}

#[test]
fn tolerance_draws_are_the_design_as_picked_at_zero_tolerance_and_spread_beyond_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let extra = "objectives: [J1]\nbounds: {stiffness: [15000, 25000], damping: [600, 1500]}\n";
    let rows = |d: &std::path::Path| -> Vec<(String, u64, i64, f64)> {
        let t = Table::read_parquet(&d.join("results/t/tolerance.parquet")).unwrap();
        let (
            Some(Values::Str(v)),
            Some(Values::I64(seed)),
            Some(Values::I64(draw)),
            Some(Values::F64(j1)),
            Some(Values::Str(knee)),
        ) = (
            t.get("variant"),
            t.get("seed"),
            t.get("draw"),
            t.get("J1_improvement"),
            t.get("knee"),
        )
        else {
            panic!("{:?}", t.names());
        };
        // The picks by the rule (a knee's rows name it).
        (0..v.len())
            .filter(|&i| knee[i].is_empty())
            .map(|i| (v[i].clone(), seed[i] as u64, draw[i], j1[i]))
            .collect()
    };
    // At zero tolerance every draw is the design as picked.
    write(
        d,
        "t.yaml",
        &spec(&format!(
            "{extra}tolerances: {{stiffness: 0, damping: 0, draws: 5}}\n"
        )),
    );
    let o = run(d, &["run", "t.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v = verdict(d);
    let seed = v["seed"].as_u64().unwrap();
    let mine: Vec<_> = rows(d).into_iter().filter(|r| r.1 == seed).collect();
    assert_eq!(mine.len(), 6, "{mine:?}");
    // Draw 0 delivers what the verdict says the design delivers, from the
    // generalisation's rows: two paths to one number.
    assert!(
        (mine[0].3 - v["delivered"]["J1"].as_f64().unwrap()).abs() < 1e-9,
        "{mine:?} {v:#}"
    );
    assert!(
        mine.iter().all(|r| r.3.to_bits() == mine[0].3.to_bits()),
        "{mine:?}"
    );
    assert_eq!(v["tolerance"]["every_index_better"], 1.0, "{v:#}");
    assert_eq!(v["tolerance"]["draws"], 5);

    // ±20 % springs and dampers: the draws differ, and the share the
    // verdict states is the share of the file's draws that improve.
    write(
        d,
        "t.yaml",
        &spec(&format!(
            "{extra}tolerances: {{stiffness: 0.2, damping: 0.2, draws: 16}}\n"
        )),
    );
    let o = run(d, &["run", "t.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v = verdict(d);
    let seed = v["seed"].as_u64().unwrap();
    let mine: Vec<_> = rows(d)
        .into_iter()
        .filter(|r| r.1 == seed && r.2 > 0)
        .collect();
    assert_eq!(mine.len(), 16);
    let distinct = crate::common::distinct_bits(mine.iter().map(|r| r.3));
    assert!(distinct > 8, "{mine:?}");
    let share = mine.iter().filter(|r| r.3 > 0.0).count() as f64 / 16.0;
    assert_eq!(
        v["tolerance"]["every_index_better"].as_f64(),
        Some(share),
        "{v:#}"
    );
    let md = std::fs::read_to_string(d.join("reports/t/report.md")).unwrap();
    assert!(
        md.contains("Within its tolerances (springs ±20 %, dampers ±20 %"),
        "{md}"
    );
}

#[test]
fn bad_tolerances_are_refused_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (bad, key) in [
        ("tolerances: {stiffness: 0.9}", "tolerances.stiffness"),
        ("tolerances: {damping: -0.1}", "tolerances.damping"),
        ("tolerances: {draws: 0}", "tolerances.draws"),
        ("tolerances: {stiffnes: 0.1}", "stiffnes"),
    ] {
        write(d, "t.yaml", &spec(&format!("{bad}\n")));
        let o = run(d, &["run", "t.yaml", "--quiet"]);
        assert_eq!(o.code, 2, "{bad}: {}", o.stderr);
        assert!(o.stderr.contains(key), "{bad}: {}", o.stderr);
        assert_eq!(o.stderr.trim().lines().count(), 1, "{bad}: {}", o.stderr);
    }
}

#[test]
fn the_rounded_design_is_the_pick_on_catalogue_steps_evaluated_on_the_same_set() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let extra = "objectives: [J1]\nbounds: {stiffness: [15000, 25000], damping: [600, 1500]}\n";
    let steps = [("stiffness", 1000.0), ("damping", 100.0)];
    write(
        d,
        "t.yaml",
        &spec(&format!(
            "{extra}round: {{stiffness: 1000, damping: 100}}\n"
        )),
    );
    let o = run(d, &["run", "t.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v = verdict(d);
    let rounded = v["rounded"]["design"]
        .as_object()
        .expect("a rounded design");
    let picked = v["design"].as_object().unwrap();
    assert_eq!(rounded.len(), picked.len(), "{v:#}");
    for (name, x) in rounded {
        let x = x.as_f64().unwrap();
        let step = steps.iter().find(|(k, _)| name.contains(k)).unwrap().1;
        // A whole number of steps, and the nearest one to the pick.
        assert!((x / step - (x / step).round()).abs() < 1e-9, "{name} {x}");
        let was = picked[name].as_f64().unwrap();
        assert!((x - was).abs() <= step / 2.0 + 1e-9, "{name}: {was} → {x}");
    }
    assert!(v["rounded"]["delivered"]["J1"]
        .as_f64()
        .unwrap()
        .is_finite());
    // Without `tolerances:` the file holds each candidate as picked and
    // rounded only: one rounded row for each draw-0 row.
    let t = Table::read_parquet(&d.join("results/t/tolerance.parquet")).unwrap();
    let (Some(Values::Bool(r)), Some(Values::I64(draw))) = (t.get("rounded"), t.get("draw")) else {
        panic!("{:?}", t.names());
    };
    assert!(draw.iter().all(|x| *x == 0), "{draw:?}");
    assert_eq!(2 * r.iter().filter(|x| **x).count(), r.len(), "{r:?}");

    // Steps far below a design's resolution change nothing measurable: the
    // rounded design delivers what the pick delivers.
    write(
        d,
        "t.yaml",
        &spec(&format!(
            "{extra}round: {{stiffness: 0.001, damping: 0.001}}\n"
        )),
    );
    let o = run(d, &["run", "t.yaml", "--quiet", "--force"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let v = verdict(d);
    let (a, b) = (
        v["rounded"]["delivered"]["J1"].as_f64().unwrap(),
        v["delivered"]["J1"].as_f64().unwrap(),
    );
    assert!((a - b).abs() < 1e-3, "{a} against {b}");
}
