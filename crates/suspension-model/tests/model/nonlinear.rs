//! The nonlinear elements (a damper's bump/rebound split, bump stops,
//! one-sided tyres, all three with bars and a seat, and with a seat mass)
//! against an independent solution of the equations with the forces written
//! out (`tests/data/nonlinear_reference.py`: RK4 at 20 µs), the convergence
//! of the time loop in `dt`, and the linear path untouched by the keys at
//! their linear values.

use std::path::Path;

use suspension_model::road::{file, WheelInputs};
use suspension_model::seats::{SeatSpec, Seats};
use suspension_model::vehicle::{AntiRollBar, BumpStops, Contact, Dampers, PerDirection, Tyres};
use suspension_model::{Metric, Simulator, Suspension, Vehicle};

fn data(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data")
        .join(name)
}

/// The reference road's wheel inputs at `dt` for 15 s.
fn inputs(v: &Vehicle, dt: f64) -> Vec<[f64; 4]> {
    let path = data("iso_c_left_bump.csv");
    let profile = file::read(&path).unwrap();
    let steps = (15.0 / dt).round() as usize;
    WheelInputs::new("r", &profile, v.speed, v.wheelbase(), dt, steps, &path)
        .unwrap()
        .u
}

/// The vehicle of one of the reference script's cases.
fn case(name: &str) -> Vehicle {
    let v = Vehicle::default();
    match name {
        "rebound_ratio" => Vehicle {
            dampers: Dampers {
                rebound_ratio: 3.0,
                ..Dampers::default()
            },
            ..v
        },
        "bump_stops" => Vehicle {
            bump_stops: Some(BumpStops {
                clearance: 0.02,
                stiffness: 250_000.0,
            }),
            ..v
        },
        "one_sided" => Vehicle {
            tyres: Tyres {
                contact: Contact::OneSided,
            },
            ..v
        },
        "all" => Vehicle {
            dampers: Dampers {
                rebound_ratio: 2.5,
                ..Dampers::default()
            },
            bump_stops: Some(BumpStops {
                clearance: 0.03,
                stiffness: 250_000.0,
            }),
            tyres: Tyres {
                contact: Contact::OneSided,
            },
            anti_roll_bar: AntiRollBar {
                front: 20_000.0,
                rear: 8_000.0,
            },
            seats: Seats::from_specs(&[SeatSpec::point("driver", 0.4, 0.35)]).unwrap(),
            ..v
        },
        "seat_mass" => Vehicle {
            seats: Seats::from_specs(&[SeatSpec::cushioned(
                "driver", 0.4, 0.35, 70.0, 45_000.0, 900.0,
            )])
            .unwrap(),
            ..case("all")
        },
        "digressive" => Vehicle {
            dampers: Dampers {
                rebound_ratio: 2.5,
                knee: Some(PerDirection::Each {
                    bump: 0.10,
                    rebound: 0.15,
                }),
                high_speed_ratio: Some(PerDirection::Each {
                    bump: 0.35,
                    rebound: 0.5,
                }),
            },
            bump_stops: Some(BumpStops {
                clearance: 0.03,
                stiffness: 250_000.0,
            }),
            rebound_stops: Some(BumpStops {
                clearance: 0.012,
                stiffness: 150_000.0,
            }),
            tyres: Tyres {
                contact: Contact::OneSided,
            },
            ..v
        },
        other => panic!("case {other}"),
    }
}

fn design(name: &str) -> Suspension {
    match name {
        "baseline" => Suspension::baseline(),
        "paper_optimized" => Suspension::paper_optimized(),
        other => panic!("design {other}"),
    }
}

fn metrics(v: Vehicle, d: &Suspension, dt: f64) -> suspension_model::Metrics {
    let u = inputs(&v, dt);
    Simulator::new(v, dt, &u, true)
        .with_extended(v)
        .evaluate(std::slice::from_ref(d))[0]
}

#[test]
fn every_metric_is_within_one_percent_of_an_independent_solution() {
    let text = std::fs::read_to_string(data("iso_c_left_bump.nonlinear.json")).unwrap();
    let rows: Vec<serde_json::Value> = serde_json::from_str(&text).unwrap();
    assert_eq!(rows.len(), 12);
    let mut worst = (0.0f64, String::new());
    for row in &rows {
        let (c, d) = (
            row["case"].as_str().unwrap(),
            row["design"].as_str().unwrap(),
        );
        let m = metrics(case(c), &design(d), 0.001);
        for (key, want) in row.as_object().unwrap() {
            let Some(want) = want.as_f64() else { continue };
            let metric = Metric::from_name(key).unwrap_or_else(|| panic!("{key}"));
            let got = metric.of(&m);
            if key == "lift_off" {
                assert!(
                    (got - want).abs() <= 0.002,
                    "{c}/{d} {key}: {got} against {want}"
                );
                continue;
            }
            let error = (got / want - 1.0).abs();
            assert!(error <= 0.01, "{c}/{d} {key}: {got} against {want}");
            if error > worst.0 {
                worst = (error, format!("{c}/{d} {key}"));
            }
        }
    }
    eprintln!("largest relative error {:.2e} ({})", worst.0, worst.1);
}

#[test]
fn the_nonlinear_loop_converges_in_the_time_step() {
    // The error at dt = 1 ms against dt = 0.1 ms, per metric, on the case
    // with every element: the loop's own error, apart from the reference's.
    let v = case("all");
    let d = Suspension::paper_optimized();
    let coarse = metrics(v, &d, 0.001);
    let fine = metrics(v, &d, 0.0001);
    for metric in Metric::ALL {
        let (a, b) = (metric.of(&coarse), metric.of(&fine));
        eprintln!(
            "{:>22}: {a:.6e} at 1 ms, {b:.6e} at 0.1 ms, {:+.2e}",
            metric.name(),
            a / b - 1.0
        );
        if metric == Metric::LiftOff {
            assert!((a - b).abs() <= 0.002, "lift_off {a} {b}");
        } else if b.is_finite() {
            // The Wk metrics' filter and the VDV change with dt on their own.
            let tol = if matches!(
                metric,
                Metric::WkAccel | Metric::SeatWk | Metric::SeatVdv | Metric::SeatCrestFactor
            ) {
                0.02
            } else {
                0.01
            };
            assert!(
                (a / b - 1.0).abs() <= tol,
                "{}: {a} at 1 ms, {b} at 0.1 ms",
                metric.name()
            );
        }
    }
}

#[test]
fn the_linear_values_of_the_keys_keep_the_kernels_bits() {
    // rebound_ratio 1, no stops and two-sided tyres are the linear car: it
    // takes today's kernel and gives its bits.
    let v = Vehicle {
        dampers: Dampers::default(),
        bump_stops: None,
        rebound_stops: None,
        tyres: Tyres {
            contact: Contact::TwoSided,
        },
        ..Vehicle::default()
    };
    assert!(v.nonlinear().is_none() && !v.needs_general_path());
    let d = [Suspension::baseline(), Suspension::paper_optimized()];
    let u = inputs(&v, 0.001);
    let a = Simulator::new(v, 0.001, &u, true).evaluate(&d);
    let b = Simulator::new(Vehicle::default(), 0.001, &u, true).evaluate(&d);
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.values().map(f64::to_bits), y.values().map(f64::to_bits));
    }
    // And a rebound ratio just off 1 takes the nonlinear loop, within
    // rounding of the linear car where the split is below the loop's error.
    let near = Vehicle {
        dampers: Dampers {
            rebound_ratio: 1.0 + 1e-9,
            ..Dampers::default()
        },
        ..v
    };
    let c = Simulator::new(near, 0.001, &u, true).evaluate(&d);
    for (x, y) in c.iter().zip(&b) {
        assert!((x.j1 / y.j1 - 1.0).abs() < 1e-6, "{} {}", x.j1, y.j1);
        assert!((x.j2 / y.j2 - 1.0).abs() < 1e-6, "{} {}", x.j2, y.j2);
    }
}

#[test]
fn a_one_sided_tyre_never_pulls_and_a_bump_stop_only_pushes() {
    // On the one-sided car a lifted wheel's tyre gives no force: its
    // clipped dynamic force is −load there; and a stop whose clearance is
    // beyond every compression changes nothing.
    let v = case("one_sided");
    let u = inputs(&v, 0.001);
    let d = Suspension::paper_optimized();
    let two = Simulator::new(Vehicle::default(), 0.001, &u, true)
        .with_extended(Vehicle::default())
        .evaluate(std::slice::from_ref(&d))[0];
    let one = Simulator::new(v, 0.001, &u, true)
        .with_extended(v)
        .evaluate(std::slice::from_ref(&d))[0];
    assert!(
        two.extended.lift_off > 0.0,
        "the published design lifts a wheel"
    );
    assert!(
        one.extended.dlc < two.extended.dlc,
        "{} {}",
        one.extended.dlc,
        two.extended.dlc
    );
    assert_ne!(one.j1, two.j1);
    let far = Vehicle {
        bump_stops: Some(BumpStops {
            clearance: 0.9,
            stiffness: 250_000.0,
        }),
        ..Vehicle::default()
    };
    let stopped = Simulator::new(far, 0.001, &u, true)
        .with_extended(far)
        .evaluate(std::slice::from_ref(&d))[0];
    for (metric, (a, b)) in Metric::ALL
        .iter()
        .zip(stopped.values().iter().zip(two.values()))
    {
        // The lift-off share counts samples: one on the threshold may differ.
        let tol = if *metric == Metric::LiftOff {
            1e-4
        } else {
            1e-9 * b.abs().max(1e-12)
        };
        assert!(
            (a - b).abs() <= tol || (a.is_nan() && b.is_nan()),
            "{}: {a} {b}",
            metric.name()
        );
    }
}

#[test]
fn the_nonlinear_kernel_is_the_general_loop_and_a_lane_does_not_see_its_batch() {
    // Every case without a seat mass takes the SIMD kernel; its metrics are
    // the general path's (the loop written out one design at a time) within
    // rounding, and a design's bits do not depend on the designs beside it.
    let designs: Vec<Suspension> = vec![
        Suspension::baseline(),
        Suspension::paper_optimized(),
        Suspension {
            stiffness: [30_000.0, 31_000.0, 40_000.0, 41_000.0],
            damping: [2_000.0, 2_100.0, 2_200.0, 2_300.0],
            ..Suspension::baseline()
        },
        Suspension {
            rebound_ratio: Some([1.5, 3.5]),
            ..Suspension::paper_optimized()
        },
    ];
    for name in [
        "rebound_ratio",
        "bump_stops",
        "one_sided",
        "all",
        "digressive",
    ] {
        let v = case(name);
        let u = inputs(&v, 0.001);
        let sim = Simulator::new(v, 0.001, &u, true).with_extended(v);
        let kernel = sim.evaluate(&designs);
        let general = sim.evaluate_general(&designs);
        for (d, (k, g)) in kernel.iter().zip(&general).enumerate() {
            for (metric, (a, b)) in Metric::ALL.iter().zip(k.values().iter().zip(g.values())) {
                let tol = if *metric == Metric::LiftOff {
                    1e-4
                } else {
                    1e-9 * b.abs().max(1e-12)
                };
                assert!(
                    (a - b).abs() <= tol || (a.is_nan() && b.is_nan()),
                    "{name}, design {d}, {}: kernel {a}, general {b}",
                    metric.name()
                );
            }
        }
        // Alone, or in a full batch in another order, the same bits.
        let mut shuffled: Vec<Suspension> = designs.iter().rev().copied().collect();
        shuffled.extend(designs.iter().copied());
        let batch = sim.evaluate(&shuffled);
        for (i, d) in designs.iter().enumerate() {
            let alone = sim.evaluate(std::slice::from_ref(d))[0];
            let bits = |m: &suspension_model::Metrics| m.values().map(f64::to_bits);
            assert_eq!(bits(&alone), bits(&kernel[i]), "{name}, design {i} alone");
            assert_eq!(
                bits(&batch[designs.len() - 1 - i]),
                bits(&kernel[i]),
                "{name}, design {i} in another batch"
            );
            assert_eq!(
                bits(&batch[designs.len() + i]),
                bits(&kernel[i]),
                "{name}, design {i} in another lane"
            );
        }
    }
}
