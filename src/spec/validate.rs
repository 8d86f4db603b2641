//! Validation: every check serde cannot make (signs, ranges, consistency,
//! names that must exist), each failing with the key and its line.

use std::collections::BTreeMap;
use std::path::Path;

use serde_yaml::Value;

use super::layering::Sources;
use super::schema::{ProblemKind, Spec};
use crate::error::{Error, Result};
use crate::model::{Metric, Suspension};
use crate::optim::select::SelectionRule;
use crate::problems::{Benchmark, Grouping};
use crate::results::DesignId;

use super::resolved::Variant;

/// What a valid name is, for every error that refuses one: the one place the
/// rule is written out beside [`super::limits::MAX_NAME`].
pub(super) fn name_rule() -> String {
    format!(
        "at most {} letters, digits, `_` and `-`",
        super::limits::MAX_NAME
    )
}

pub(super) fn valid_name(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= super::limits::MAX_NAME
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// A design from variable values, by matching its keys to a grouping's variables.
pub(super) fn design_from_map(
    map: &BTreeMap<String, f64>,
    path: &Path,
    field: &str,
) -> Result<Suspension> {
    let keys: Vec<&String> = map.keys().collect();
    for g in Grouping::ALL {
        let mut vars = g.variables();
        vars.sort();
        if vars.iter().collect::<Vec<_>>() == keys {
            let x: Vec<f64> = g.variables().iter().map(|v| map[v]).collect();
            let s = g.suspension(&x);
            s.validate()
                .map_err(|m| Error::input(path, Some(field), m))?;
            return Ok(s);
        }
    }
    Err(Error::input(
        path,
        Some(field),
        format!(
            "expected the variables of one grouping, e.g. front_stiffness, rear_stiffness, front_damping, rear_damping \
             (or stiffness, damping; left_…/right_…; stiffness_1…4, damping_1…4), \
             with front_anti_roll_bar and rear_anti_roll_bar or neither, and front_rebound_ratio and rear_rebound_ratio or neither; got {}",
            keys.iter().map(|k| k.as_str()).collect::<Vec<_>>().join(", ")
        ),
    ))
}

/// A spring or damper value must be a finite positive number, a bar's
/// finite and from 0 to 1e9 N/m (0: no bar).
fn check_design_value(var: &str, v: f64) -> std::result::Result<(), String> {
    if var.contains("rebound_ratio") {
        return if v.is_finite() && (0.1..=10.0).contains(&v) {
            Ok(())
        } else {
            Err(format!(
                "expected a rebound-to-bump ratio from 0.1 to 10, got {v}"
            ))
        };
    }
    if var.contains("anti_roll_bar") {
        return if v.is_finite() && (0.0..=1e9).contains(&v) {
            Ok(())
        } else {
            Err(format!(
                "expected a bar stiffness from 0 to 1e9 N/m, got {v}"
            ))
        };
    }
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        let unit = if var.contains("damping") {
            "Ns/m"
        } else {
            "N/m"
        };
        Err(format!("expected a finite positive {unit} value, got {v}"))
    }
}

/// Checks every value serde cannot: signs, ranges, consistency.
pub(super) fn spec(spec: &Spec, sources: &Sources) -> Result<()> {
    let path = sources.main_file();
    // The number of objectives the optimisers will see.
    let n_obj = match spec.problem.benchmark() {
        None => spec.objectives.len(),
        Some(kind) => spec.n_obj.unwrap_or(Benchmark::standard(kind).n_obj),
    };
    let err = |field: &str, msg: String| Err(sources.error(field, msg));
    if !valid_name(&spec.name) {
        return err(
            "name",
            format!(
                "expected a name of {} (it names folders), got `{}`",
                name_rule(),
                crate::error::token(&spec.name)
            ),
        );
    }
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if let Err((field, why)) = spec.vehicle.validate() {
        return err(&format!("vehicle.{field}"), why);
    }
    for (f, v) in [
        ("simulation.duration", spec.simulation.duration),
        ("simulation.dt", spec.simulation.dt),
    ] {
        if !positive(v) {
            return err(
                f,
                format!("expected a finite positive number of seconds, got {v}"),
            );
        }
    }
    if spec.simulation.dt > spec.simulation.duration {
        return err(
            "simulation.dt",
            format!(
                "expected a step no longer than the duration ({} s), got {} s",
                spec.simulation.duration, spec.simulation.dt
            ),
        );
    }
    let steps = spec.simulation.duration / spec.simulation.dt;
    if (steps - steps.round()).abs() > 1e-6 * steps {
        return err(
            "simulation.dt",
            format!(
                "expected a step that divides the duration ({} s) into whole steps, got {} s",
                spec.simulation.duration, spec.simulation.dt
            ),
        );
    }
    if steps > 1e8 {
        return err(
            "simulation.dt",
            format!("{steps:.0} steps is more than this tool simulates (10⁸)"),
        );
    }
    for (kind, b) in [
        ("stiffness", spec.bounds.stiffness),
        ("damping", spec.bounds.damping),
    ] {
        if !(positive(b[0]) && positive(b[1]) && b[0] < b[1]) {
            return err(
                &format!("bounds.{kind}"),
                format!(
                    "expected [low, high] with 0 < low < high, got [{}, {}]",
                    b[0], b[1]
                ),
            );
        }
    }
    if let Some(b) = spec.bounds.anti_roll_bar {
        let ok = |v: f64| v.is_finite() && (0.0..=1e9).contains(&v);
        if !(ok(b[0]) && ok(b[1]) && b[0] < b[1]) {
            return err(
                "bounds.anti_roll_bar",
                format!(
                    "expected [low, high] in N/m with 0 ≤ low < high ≤ 1e9, got [{}, {}]",
                    b[0], b[1]
                ),
            );
        }
    }
    if let Some(b) = spec.bounds.rebound_ratio {
        let ok = |v: f64| v.is_finite() && (0.1..=10.0).contains(&v);
        if !(ok(b[0]) && ok(b[1]) && b[0] < b[1]) {
            return err(
                "bounds.rebound_ratio",
                format!(
                    "expected [low, high] with 0.1 ≤ low < high ≤ 10, got [{}, {}]",
                    b[0], b[1]
                ),
            );
        }
    }
    let l = &spec.constraints;
    for (f, v) in [
        ("max_suspension_travel", l.max_suspension_travel),
        ("max_roll", l.max_roll),
        ("max_pitch", l.max_pitch),
    ] {
        if !positive(v) {
            return err(
                &format!("constraints.{f}"),
                format!("expected a finite positive limit, got {v}"),
            );
        }
    }
    for (metric, limit) in l.extended() {
        let share = metric == Metric::LiftOff;
        if !(limit.is_finite() && limit >= 0.0 && (!share || limit <= 1.0)) {
            return err(
                &format!("constraints.{}", metric.name()),
                if share {
                    format!("expected a share of the time from 0 to 1, got {limit}")
                } else {
                    format!("expected a finite limit of 0 or more, got {limit}")
                },
            );
        }
    }
    if let Some(t) = &spec.targets {
        for (f, r) in [
            ("ride_frequency", t.ride_frequency),
            ("damping_ratio", t.damping_ratio),
            ("frequency_ratio", t.frequency_ratio),
        ] {
            if let Some([lo, hi]) = r {
                if !(positive(lo) && positive(hi) && lo <= hi && hi <= 1e3) {
                    return err(
                        &format!("targets.{f}"),
                        format!(
                            "expected [low, high] with 0 < low ≤ high ≤ 1000, got [{lo}, {hi}]"
                        ),
                    );
                }
            }
        }
    }
    if let Some(n) = spec.n_var.filter(|n| *n > 10_000) {
        return err(
            "n_var",
            format!("expected at most 10000 variables, got {n}"),
        );
    }
    if let Some(n) = spec.n_obj.filter(|n| *n > 100) {
        return err("n_obj", format!("expected at most 100 objectives, got {n}"));
    }
    if spec.problem == ProblemKind::FullCar && spec.objectives.is_empty() {
        return err("objectives", "expected at least one objective".into());
    }
    if let Err((field, message)) = super::limits::check(spec, n_obj) {
        return err(&field, message);
    }
    if spec.seeds.is_empty() {
        return err("seeds", "expected at least one seed".into());
    }
    let mut seen = std::collections::BTreeSet::new();
    for s in &spec.seeds {
        if !seen.insert(s) {
            return err("seeds", format!("seed {s} appears twice"));
        }
    }
    for (i, a) in spec.algorithms.iter().enumerate() {
        if let Err(m) = a.validate(n_obj) {
            return err(&format!("algorithms[{i}].{}", a.name()), m);
        }
    }
    let mut names = std::collections::BTreeSet::new();
    for a in &spec.algorithms {
        if !names.insert(a.name()) {
            return err(
                "algorithms",
                format!("`{}` appears twice; give one entry per algorithm", a.name()),
            );
        }
    }
    if let SelectionRule::Weights(w) = &spec.selection {
        if w.len() != n_obj || w.iter().any(|v| !v.is_finite() || *v < 0.0) {
            return err(
                "selection.weights",
                format!("expected {} non-negative weights, one per objective", n_obj),
            );
        }
    }
    if spec.problem != ProblemKind::FullCar && spec.hypervolume_reference.is_some() {
        return err(
            "hypervolume_reference",
            "benchmark problems use the standard reference point, 1.1 in every objective".into(),
        );
    }
    if let Some(scale) = &spec.objective_scale {
        if spec.problem == ProblemKind::FullCar {
            return err(
                "objective_scale",
                "only benchmark problems (zdt1–3, dtlz2) scale their objectives".into(),
            );
        }
        if scale.len() != n_obj || scale.iter().any(|v| !positive(*v)) {
            return err(
                "objective_scale",
                format!(
                    "expected {n_obj} finite positive factors, one per objective, got {}",
                    crate::error::token(&format!("{scale:?}"))
                ),
            );
        }
        // The reference point is 1.1 × each factor and the hypervolume their
        // product: both must stay finite and non-zero for the report's axes
        // and every hypervolume to mean something.
        let log_volume: f64 = scale.iter().map(|f| (1.1 * f).log10()).sum();
        if scale.iter().any(|f| !(1e-6..=1e6).contains(f)) || log_volume.abs() > 300.0 {
            return err(
                "objective_scale",
                format!(
                    "expected factors from 1e-6 to 1e6 whose reference box (1.1 × each) has a finite volume, got {}",
                    crate::error::token(&format!("{scale:?}"))
                ),
            );
        }
    }
    if let Some(r) = &spec.hypervolume_reference {
        if r.len() != n_obj || r.iter().any(|v| !positive(*v)) {
            return err(
                "hypervolume_reference",
                format!("expected {} positive numbers, one per objective", n_obj),
            );
        }
    }
    if let Some(sc) = &spec.scenarios {
        if spec.problem != ProblemKind::FullCar {
            return err(
                "scenarios",
                "only the full-car problem has roads, loads and speeds to vary".into(),
            );
        }
        if let Err((field, m)) = super::scenarios::check(sc, &spec.vehicle, &spec.simulation) {
            return err(&field, m);
        }
    }
    match spec.problem {
        ProblemKind::FullCar => {
            if spec.objectives.is_empty() {
                return err("objectives", "expected at least one objective".into());
            }
            let mut seen = std::collections::BTreeSet::new();
            for o in &spec.objectives {
                if !seen.insert(o.name()) {
                    return err("objectives", format!("`{}` appears twice", o.name()));
                }
            }
            // A seat with its own mass is a degree of freedom the stationary
            // path (the 7-DOF car's frequency response) does not hold.
            if let Some(i) = spec.vehicle.seats.iter().position(|s| s.has_mass()) {
                if let Some(r) = spec.roads.iter().position(|r| r.stationary.is_some()) {
                    return err(
                        &format!("vehicle.seats[{i}].mass"),
                        format!("a seat with its own mass is simulated in the time domain only, and `roads[{r}]` is stationary: make the seat a point on the body (no `mass`, `stiffness`, `damping`) or drop the stationary road set"),
                    );
                }
            }
            // Nor does it hold a nonlinear element: refused by its key.
            let nonlinear = spec
                .vehicle
                .nonlinear()
                .map(|k| format!("vehicle.{k}"))
                .or_else(|| {
                    spec.bounds
                        .rebound_ratio
                        .map(|_| "bounds.rebound_ratio".to_string())
                });
            if let Some(key) = nonlinear {
                if let Some(r) = spec.roads.iter().position(|r| r.stationary.is_some()) {
                    return err(
                        &key,
                        format!("a nonlinear element is simulated in the time domain only, and `roads[{r}]` is stationary (its expected values come from the linear car's frequency response): drop the element or the stationary road set"),
                    );
                }
            }
            // The nonlinear loop's correction converges where a step's stiff
            // force moves the wheel less than it pushes it: k·dt²/m ≤ ½.
            let dt = spec.simulation.dt;
            let wheel = spec.vehicle.unsprung_mass;
            let stiff = [
                spec.vehicle
                    .bump_stops
                    .map(|b| ("vehicle.bump_stops.stiffness", b.stiffness)),
                spec.vehicle
                    .rebound_stops
                    .map(|b| ("vehicle.rebound_stops.stiffness", b.stiffness)),
                (spec.vehicle.tyres.contact == crate::model::vehicle::Contact::OneSided)
                    .then_some(("vehicle.tire_stiffness", spec.vehicle.tire_stiffness)),
            ];
            for (key, k) in stiff.into_iter().flatten() {
                let most = 0.5 * wheel / (dt * dt);
                if k > most {
                    return err(
                        key,
                        format!("{k} N/m is too stiff for the nonlinear loop at `simulation.dt` {dt} s with {wheel} kg wheels (its step correction converges up to {most:.3e} N/m): give a smaller `simulation.dt` or a softer element"),
                    );
                }
            }
            // A named design or the baseline with its own split dampers is
            // nonlinear too.
            fn split(mut vars: impl Iterator<Item = (String, f64)>) -> bool {
                vars.any(|(k, v)| k.contains("rebound_ratio") && v != 1.0)
            }
            let own_split = spec
                .baseline
                .as_ref()
                .filter(|b| split(b.iter().map(|(k, v)| (k.clone(), *v))))
                .map(|_| "baseline".to_string())
                .or_else(|| {
                    spec.designs
                        .iter()
                        .find_map(|(name, d)| match (name.as_str(), d) {
                            (Some(n), Value::Mapping(vars)) => {
                                split(&mut vars.iter().filter_map(|(k, v)| {
                                    Some((k.as_str()?.to_string(), v.as_f64()?))
                                }))
                                .then(|| format!("designs.{n}"))
                            }
                            _ => None,
                        })
                });
            if let (Some(key), Some(r)) = (
                own_split,
                spec.roads.iter().position(|r| r.stationary.is_some()),
            ) {
                return err(
                    &key,
                    format!("a design with its own rebound ratios is simulated in the time domain only, and `roads[{r}]` is stationary: drop the ratios or the stationary road set"),
                );
            }
            // The seats' metrics need seats; the VDV and the crest factor
            // a simulated road (a Gaussian response has its RMS values only).
            let seat_metrics = spec
                .objectives
                .iter()
                .map(|o| ("objectives".to_string(), *o))
                .chain(
                    spec.constraints
                        .extended()
                        .into_iter()
                        .map(|(m, _)| (format!("constraints.{}", m.name()), m)),
                )
                .filter(|(_, m)| m.is_seat());
            for (key, m) in seat_metrics {
                if spec.vehicle.seats.is_empty() {
                    return err(
                        &key,
                        format!(
                            "`{}` is measured at the seats: expected `vehicle.seats`",
                            m.name()
                        ),
                    );
                }
                let time_domain = matches!(m, Metric::SeatVdv | Metric::SeatCrestFactor);
                if let Some((i, _)) = spec
                    .roads
                    .iter()
                    .enumerate()
                    .find(|(_, r)| time_domain && r.stationary.is_some())
                {
                    return err(
                        &key,
                        format!("`{}` is measured in the time domain, and `roads[{i}]` is stationary (expected RMS values only: `seat_accel`, `seat_wk`): drop the one or the other", m.name()),
                    );
                }
            }
            if spec.roads.is_empty() {
                return err(
                    "roads",
                    "expected at least one road set for the full-car problem".into(),
                );
            }
            let mut seen = std::collections::BTreeSet::new();
            for (i, r) in spec.roads.iter().enumerate() {
                if !valid_name(&r.name) {
                    return err(
                        &format!("roads[{i}].name"),
                        format!(
                            "expected a name of {}, got `{}`",
                            name_rule(),
                            crate::error::token(&r.name)
                        ),
                    );
                }
                if !seen.insert(r.name.as_str()) {
                    return err(
                        &format!("roads[{i}].name"),
                        format!("`{}` names two road sets", r.name),
                    );
                }
                if let Some(st) = &r.stationary {
                    if r.file.is_some() || !r.segments.is_empty() || !r.events.is_empty() {
                        return err(
                            &format!("roads[{i}].stationary"),
                            "a stationary road set stands alone: expected no `file`, `segments` or `events` beside it".into(),
                        );
                    }
                    if let Err(Error::Input { field, message, .. }) = st.road(path, i) {
                        return err(&field.unwrap_or_default(), message);
                    }
                }
            }
            // Every design value, named as the user wrote it.
            let mut designs: Vec<(String, &Value)> = Vec::new();
            if let Some(b) = &spec.baseline {
                for (k, v) in b {
                    check_design_value(k, *v).or_else(|m| err(&format!("baseline.{k}"), m))?;
                }
            }
            for (name, d) in &spec.designs {
                if let (Some(name), Value::Mapping(vars)) = (name.as_str(), d) {
                    for (k, v) in vars {
                        if let Some(k) = k.as_str() {
                            designs.push((format!("designs.{name}.{k}"), v));
                        }
                    }
                }
            }
            for (field, v) in designs {
                let var = field.rsplit('.').next().unwrap_or_default();
                if let Some(x) = v.as_f64() {
                    check_design_value(var, x).or_else(|m| err(&field, m))?;
                }
            }
            for name in spec.designs.keys() {
                if let Some(n) = name.as_str() {
                    if !valid_name(n) || !DesignId::valid_name(n) {
                        return err(
                            &format!("designs.{n}"),
                            format!(
                                "expected a design name of {}, other than `baseline`, got `{}`",
                                name_rule(),
                                crate::error::token(n)
                            ),
                        );
                    }
                }
            }
            if let Some(p) = &spec.paper {
                if let Some(d) = &p.design {
                    if !spec.designs.contains_key(d.as_str()) {
                        let names: Vec<&str> =
                            spec.designs.keys().filter_map(Value::as_str).collect();
                        return err(
                            "paper.design",
                            format!(
                                "expected the name of one of `designs:` ({}), got `{d}`",
                                if names.is_empty() {
                                    "none given".to_string()
                                } else {
                                    names.join(", ")
                                }
                            ),
                        );
                    }
                }
            }
        }
        kind => {
            let b = Benchmark::standard(kind.benchmark().expect("benchmark"));
            let n_var = spec.n_var.unwrap_or(b.n_var);
            let n_obj = spec.n_obj.unwrap_or(b.n_obj);
            if kind != ProblemKind::Dtlz2 && spec.n_obj.is_some_and(|m| m != 2) {
                return err("n_obj", "ZDT problems have exactly 2 objectives".into());
            }
            if n_obj < 2 {
                return err(
                    "n_obj",
                    format!("expected at least 2 objectives, got {n_obj}"),
                );
            }
            if n_var < n_obj {
                return err(
                    "n_var",
                    format!(
                        "expected at least as many variables as objectives ({n_obj}), got {n_var}"
                    ),
                );
            }
            if kind != ProblemKind::Dtlz2 && n_var < 2 {
                return err("n_var", "ZDT problems need at least 2 variables".into());
            }
        }
    }
    Ok(())
}

/// Checks what an experiment to be run (not only evaluated) needs: every
/// variant runs an algorithm.
pub(super) fn runnable(path: &Path, declared: bool, variants: &[Variant]) -> Result<()> {
    for v in variants {
        if v.algorithms.is_empty() {
            return Err(Error::input(
                path,
                Some(&v.field(declared, "algorithms")),
                "expected at least one algorithm to run",
            ));
        }
    }
    Ok(())
}

/// Checks what needs the variants: `validation.on` names sampled road sets
/// of the spec, and `report.road` is a road set the main (first) variant runs.
pub(super) fn experiment(spec: &Spec, variants: &[Variant], sources: &Sources) -> Result<()> {
    let declared = !spec.variants.is_empty();
    for v in variants {
        let Some(val) = &v.validation else {
            continue;
        };
        let field = v.field(declared, "validation.on");
        for (i, name) in val.on.iter().enumerate() {
            if val.on[..i].contains(name) {
                return Err(sources.error(
                    &field,
                    format!(
                        "`{}` is named twice: each road set is validated on once",
                        crate::error::token(name)
                    ),
                ));
            }
            match spec.roads.iter().find(|r| &r.name == name) {
                None => {
                    let names: Vec<&str> = spec.roads.iter().map(|r| r.name.as_str()).collect();
                    return Err(sources.error(
                        &field,
                        format!(
                            "`{name}` is not a road set of the spec; expected one of {}",
                            names.join(", ")
                        ),
                    ));
                }
                Some(r) if r.stationary.is_some() => {
                    return Err(sources.error(
                        &field,
                        format!(
                            "`{name}` is stationary: it has no realisations to validate on; \
                             expected a sampled road set"
                        ),
                    ))
                }
                Some(_) => {}
            }
        }
    }
    if let Some(t) = &spec.tolerances {
        for (key, v) in [
            ("tolerances.stiffness", t.stiffness),
            ("tolerances.damping", t.damping),
        ] {
            if !(v.is_finite() && (0.0..=0.5).contains(&v)) {
                return Err(sources.error(
                    key,
                    format!("expected a relative tolerance from 0 to 0.5 (0.05: ±5 %), got {v}"),
                ));
            }
        }
        if !(1..=10_000).contains(&t.draws) {
            return Err(sources.error(
                "tolerances.draws",
                format!("expected 1 to 10000 draws, got {}", t.draws),
            ));
        }
    }
    if let Some(r) = &spec.round {
        for (key, v, most) in [
            ("round.stiffness", r.stiffness, 100_000.0),
            ("round.damping", r.damping, 10_000.0),
            ("round.rebound_ratio", r.rebound_ratio, 1.0),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0 && v <= most) {
                    return Err(sources.error(
                        key,
                        format!("expected a catalogue step above 0 and at most {most}, got {v}"),
                    ));
                }
            }
        }
    }
    if let Some(v) = &spec.verdict {
        if !(v.margin.is_finite() && (0.0..=100.0).contains(&v.margin)) {
            return Err(sources.error(
                "verdict.margin",
                format!("expected a margin in % from 0 to 100, got {}", v.margin),
            ));
        }
    }
    if let Some(r) = &spec.report.road {
        if !spec.roads.iter().any(|x| &x.name == r) {
            return Err(sources.error(
                "report.road",
                format!("expected the name of a road set, got `{r}`"),
            ));
        }
        if let Some(main) = variants.first().and_then(|v| v.car()) {
            if main.road(r).is_none() {
                let names: Vec<&str> = main.roads.iter().map(|x| x.name()).collect();
                return Err(sources.error(
                    "report.road",
                    format!(
                        "expected a road set the main variant `{}` runs ({}), got `{r}`",
                        variants[0].name,
                        names.join(", ")
                    ),
                ));
            }
        }
    }
    Ok(())
}
