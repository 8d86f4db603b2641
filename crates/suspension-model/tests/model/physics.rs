//! What the chassis engineer's additions to the model do, each against a
//! hand solution or an invariant: the Gaussian tyre keys against long
//! simulations, anti-roll bars, seats as points on the body, and motion
//! ratios.

use suspension_model::road::iso8608::{IsoSegment, Tracks};
use suspension_model::road::{RoadSpec, Segment};
use suspension_model::{Simulator, Suspension, Vehicle};

use crate::{inputs_for, road};

/// An ISO 8608 road of one class over the whole band, faded in over 5 m.
fn iso_road(class: char, length: f64, seed: u64, tracks: Tracks, terms: usize) -> RoadSpec {
    road(
        vec![Segment::Iso8608(IsoSegment {
            class,
            length,
            seed,
            tracks,
            taper: 5.0,
            terms,
            band: [0.011, 2.83],
            realisation: 0,
        })],
        vec![],
    )
}

#[test]
fn stationary_tyre_keys_match_long_simulations_of_the_same_class() {
    // ISO class D (the paper road's random part): the expected DLC per wheel
    // and the Gaussian probability that a tyre's deflection exceeds its
    // static one, against 8 realisations of 120 s each, traced. The DLC's
    // mean square must lie within three standard errors of the
    // realisations' mean plus 1 % (as J1–J3 above); the lift-off shares,
    // rarer events in runs of 20–50 ms, within three standard errors plus
    // 10 % of the expectation (the response is a sum of sinusoids, Gaussian
    // only in the limit).
    // The seats' RMS and Wk-weighted RMS, from each seat point's spectrum,
    // the same way against the realisations' mean squares (within three
    // standard errors plus 1 %).
    use suspension_model::seats::{SeatComfort, SeatSpec, Seats};
    use suspension_model::statics::{DesignPosition, TyresAndTravel};
    use suspension_model::stationary::{expected, StationaryRoad};
    let mut v = Vehicle::default();
    let seat = |name: &str, x: f64, y: f64| SeatSpec {
        name: name.into(),
        x,
        y,
        mass: None,
        stiffness: None,
        damping: None,
    };
    v.seats = Seats::from_specs(&[seat("driver", 0.4, 0.35), seat("rear", -0.9, -0.35)]).unwrap();
    let duration = 120.0;
    let designs = [Suspension::baseline(), Suspension::paper_optimized()];
    let seeds = 8u64;
    let mut dlc2 = vec![[(); 4].map(|_| Vec::new()); designs.len()];
    let mut lift = vec![[(); 4].map(|_| Vec::new()); designs.len()];
    let mut seat2 = vec![[(); 4].map(|_| Vec::new()); designs.len()];
    for seed in 1..=seeds {
        let spec = iso_road(
            'D',
            v.speed * duration + 20.0,
            seed,
            Tracks::Independent,
            1000,
        );
        let u = inputs_for(&spec, &v, 0.001, duration);
        let sim = Simulator::new(v, 0.001, &u, false);
        for (k, d) in designs.iter().enumerate() {
            let at = DesignPosition::of(&v, d);
            let (_, trace) = sim.trace(d);
            let t = TyresAndTravel::of(&trace, &at, &v, [0.0; 4]);
            for w in 0..4 {
                dlc2[k][w].push(t.dlc_per_wheel[w].powi(2));
                lift[k][w].push(t.lift_off_per_wheel[w]);
            }
            for (i, st) in v.seats.iter().enumerate() {
                let c = SeatComfort::at(&trace, st, 0.001);
                seat2[k][2 * i].push(c.accel.powi(2));
                seat2[k][2 * i + 1].push(c.wk.powi(2));
            }
        }
    }
    let class_d = StationaryRoad {
        gd0: 1024e-6,
        band: [0.011, 2.83],
        waviness: 2.0,
        coherence: None,
    };
    let mean_se = |xs: &[f64]| {
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let sd = (xs.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        (mean, sd / n.sqrt())
    };
    for (k, d) in designs.iter().enumerate() {
        let at = DesignPosition::of(&v, d);
        let ex = expected(&v, d, &class_d);
        for (i, what) in ["accel", "wk", "accel", "wk"].iter().enumerate() {
            let (mean, se) = mean_se(&seat2[k][i]);
            let x = ex.seats[i / 2][i % 2];
            eprintln!(
                "seat {} {what}: expected {x:.4}, realisations {:.4}",
                i / 2,
                mean.sqrt()
            );
            assert!(
                (x * x - mean).abs() < 3.0 * se + 0.01 * mean,
                "{d:?} seat {} {what}: expected {x}, realisations {} ± {}",
                i / 2,
                mean.sqrt(),
                se / mean
            );
        }
        let e = TyresAndTravel::expected(&ex, &at, v.tire_stiffness, 3.0, [0.0; 4]);
        for w in 0..4 {
            let (mean, se) = mean_se(&dlc2[k][w]);
            let x = e.dlc_per_wheel[w];
            eprintln!(
                "wheel {w} DLC: expected {x:.4}, realisations {:.4}",
                mean.sqrt()
            );
            assert!(
                (x * x - mean).abs() < 3.0 * se + 0.01 * mean,
                "{d:?} wheel {w}: DLC expected {x}, realisations {} ± {}",
                mean.sqrt(),
                se / mean
            );
            let (mean, se) = mean_se(&lift[k][w]);
            let p = e.lift_off_per_wheel[w];
            eprintln!("wheel {w} lift-off: expected {p:.5}, realisations {mean:.5} ± {se:.5}");
            assert!(
                (p - mean).abs() < 3.0 * se + 0.1 * p,
                "{d:?} wheel {w}: lift-off expected {p}, realisations {mean} ± {se}"
            );
        }
    }
}

#[test]
fn anti_roll_bars_leave_in_phase_motion_alone_and_stiffen_roll() {
    // On identical tracks the car does not roll, so a bar (a spring between
    // the left and right compressions) carries nothing: every metric is the
    // bar-less car's. On independent tracks it acts, and it stiffens the
    // roll mode (its frequency rises).
    use suspension_model::vehicle::AntiRollBar;
    let plain = Vehicle::default();
    let barred = Vehicle {
        anti_roll_bar: AntiRollBar {
            front: 30_000.0,
            rear: 15_000.0,
        },
        ..plain
    };
    let designs = [Suspension::baseline(), Suspension::paper_optimized()];
    for (tracks, same) in [(Tracks::Identical, true), (Tracks::Independent, false)] {
        let spec = iso_road('C', 260.0, 3, tracks, 500);
        let u = inputs_for(&spec, &plain, 0.001, 15.0);
        let a = Simulator::new(plain, 0.001, &u, false).evaluate(&designs);
        let b = Simulator::new(barred, 0.001, &u, false).evaluate(&designs);
        for (x, y) in a.iter().zip(&b) {
            if same {
                for (p, q) in [
                    (x.j1, y.j1),
                    (x.j2, y.j2),
                    (x.max_suspension_travel, y.max_suspension_travel),
                ] {
                    assert!((p - q).abs() <= 1e-9 * p.abs(), "{p} {q}");
                }
                assert!(y.max_roll < 1e-12 && x.max_roll < 1e-12);
            } else {
                // The road rolls the body through the springs and the bars:
                // a stiffer roll path isolates road roll less (a bar's gain is
                // in cornering, a static moment), so roll changes, not
                // necessarily for the better.
                assert!((y.j3 / x.j3 - 1.0).abs() > 0.01, "{} {}", y.j3, x.j3);
            }
        }
    }
    use suspension_model::modes::{mode_of, modes, ModeKind};
    let d = Suspension::baseline();
    let f0 = mode_of(&modes(&plain, &d), ModeKind::Roll)
        .unwrap()
        .frequency;
    let f1 = mode_of(&modes(&barred, &d), ModeKind::Roll)
        .unwrap()
        .frequency;
    assert!(f1 > f0 * 1.2, "{f0} {f1}");
}

#[test]
fn a_designs_own_bars_are_the_vehicles_bars_and_override_them() {
    // Bars as design variables: a design that carries its own bars behaves
    // exactly as the same springs on a vehicle with those bars (every metric,
    // the extended ones included, to the bit, on the split and the dense
    // path), whatever the vehicle's own bars; one without keeps the vehicle's.
    use suspension_model::modes::per_axle;
    use suspension_model::vehicle::AntiRollBar;
    let bars = AntiRollBar {
        front: 28_000.0,
        rear: 9_000.0,
    };
    let plain = Vehicle::default();
    let written = Vehicle {
        anti_roll_bar: bars,
        ..plain
    };
    let other = Vehicle {
        anti_roll_bar: AntiRollBar {
            front: 3_000.0,
            rear: 40_000.0,
        },
        ..plain
    };
    let lopsided = Suspension {
        stiffness: [30_000.0, 31_000.0, 40_000.0, 41_000.0],
        damping: [2_000.0, 2_100.0, 2_200.0, 2_300.0],
        anti_roll_bar: None,
        rebound_ratio: None,
    };
    let designs = [Suspension::paper_optimized(), lopsided];
    let own: Vec<Suspension> = designs
        .iter()
        .map(|d| Suspension {
            anti_roll_bar: Some(bars),
            ..*d
        })
        .collect();
    let spec = iso_road('C', 260.0, 3, Tracks::Independent, 500);
    let u = inputs_for(&spec, &plain, 0.001, 15.0);
    let want = Simulator::new(written, 0.001, &u, true)
        .with_extended(written)
        .evaluate(&designs);
    let got = Simulator::new(other, 0.001, &u, true)
        .with_extended(other)
        .evaluate(&own);
    let kept = Simulator::new(other, 0.001, &u, true)
        .with_extended(other)
        .evaluate(&designs);
    for ((w, g), k) in want.iter().zip(&got).zip(&kept) {
        let bits = |m: &suspension_model::Metrics| m.values().map(f64::to_bits);
        assert_eq!(bits(w), bits(g));
        assert_ne!(
            w.j3, k.j3,
            "the vehicle's other bars roll the car otherwise"
        );
    }
    // The roll-stiffness share counts the design's bars: the front's springs
    // 2 × 27 800 plus 28 000 · (c + d)², over both axles'.
    let s = per_axle(&other, &own[0]).roll_share[0];
    let front = 2.0 * 27_800.0 + 28_000.0 * 4.0;
    let rear = 2.0 * 32_150.0 + 9_000.0 * 4.0;
    assert!((s - front / (front + rear)).abs() < 1e-12, "{s}");
    // A bar below zero or beyond 1e9 N/m is refused, naming the axle.
    let bad = Suspension {
        anti_roll_bar: Some(AntiRollBar {
            front: -1.0,
            rear: 0.0,
        }),
        ..designs[0]
    };
    assert!(bad.validate().unwrap_err().contains("front anti-roll bar"));
    assert!(own[0].validate().is_ok());
}

#[test]
fn a_seat_at_the_centre_of_gravity_feels_j1_and_wk_and_off_it_pitch_and_roll() {
    // A point on the body at (x, y) moves x_c − y·θx − x·θy. At (0, 0) its
    // RMS acceleration is J1 and its Wk-weighted RMS the time loop's
    // wk_accel; the angular accelerations the trace derives from the state
    // are the second differences of its angles.
    use suspension_model::seats::SeatComfort;
    let v = Vehicle::default();
    let spec = iso_road('C', 260.0, 5, Tracks::Independent, 500);
    let u = inputs_for(&spec, &v, 0.001, 15.0);
    for d in [
        Suspension::baseline(),
        Suspension {
            stiffness: [30_000.0, 31_000.0, 40_000.0, 41_000.0],
            damping: [2_000.0, 2_100.0, 2_200.0, 2_300.0],
            anti_roll_bar: None,
            rebound_ratio: None,
        },
    ] {
        let m = Simulator::new(v, 0.001, &u, true).evaluate(&[d])[0];
        let (_, trace) = Simulator::new(v, 0.001, &u, false).trace(&d);
        let centre = SeatComfort::of_signal(&trace.point_accel(0.0, 0.0), 0.001);
        assert!(
            (centre.accel - m.j1).abs() < 1e-12 * m.j1,
            "{} {}",
            centre.accel,
            m.j1
        );
        assert!(
            (centre.wk - m.wk_accel).abs() < 1e-9 * m.wk_accel,
            "{} {}",
            centre.wk,
            m.wk_accel
        );
        // θ̈ against the angles' central second differences (O(dt²) apart).
        let dt2 = 1e-6;
        let mut worst: f64 = 0.0;
        for k in 1..trace.roll.len() - 1 {
            for (angle, accel) in [
                (&trace.roll, &trace.roll_accel),
                (&trace.pitch, &trace.pitch_accel),
            ] {
                let fd = (angle[k + 1] - 2.0 * angle[k] + angle[k - 1]) / dt2;
                worst = worst.max((fd - accel[k]).abs());
            }
        }
        let scale = trace.roll_accel.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        assert!(worst < 0.02 * scale, "{worst} of {scale}");
        // Off the centre the seat feels the angles: at the front left it
        // differs from the centre, and a seat's crest factor is at least 1.
        let front_left = SeatComfort::of_signal(&trace.point_accel(1.2, 0.5), 0.001);
        assert!((front_left.accel / centre.accel - 1.0).abs() > 0.01);
        assert!(front_left.crest_factor >= 1.0 && front_left.vdv > 0.0);
    }
}

#[test]
fn a_motion_ratio_is_its_springs_and_dampers_at_the_wheel() {
    // Springs and dampers of rates k and c behind a motion ratio r act at
    // the wheel as r²·k and r²·c: a car with ratios (0.8, 0.9) and a design
    // moves as the car without ratios on that design's wheel rates, in the
    // time loop, the stationary path, the modes and the static position.
    use suspension_model::modes::{modes, per_axle};
    use suspension_model::statics::DesignPosition;
    use suspension_model::stationary::{expected, StationaryRoad};
    use suspension_model::vehicle::MotionRatio;
    let plain = Vehicle::default();
    let ratio = Vehicle {
        motion_ratio: MotionRatio {
            front: 0.8,
            rear: 0.9,
        },
        ..plain
    };
    let d = Suspension::front_rear(40_000.0, 45_000.0, 2_500.0, 2_600.0);
    let at = ratio.at_wheel(&d);
    assert_eq!(at.stiffness[0], 40_000.0 * 0.8f64.powi(2));
    assert_eq!(at.damping[3], 2_600.0 * 0.9f64.powi(2));
    let spec = iso_road('C', 260.0, 9, Tracks::Independent, 500);
    let u = inputs_for(&spec, &plain, 0.001, 15.0);
    let a = Simulator::new(ratio, 0.001, &u, true).evaluate(&[d])[0];
    let b = Simulator::new(plain, 0.001, &u, true).evaluate(&[at])[0];
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * y.abs().max(1e-12);
    // Every metric measured (the extended ones are not: NaN in both).
    for (x, y) in a.values().iter().zip(b.values()) {
        assert!(close(*x, y) || (x.is_nan() && y.is_nan()), "{x} {y}");
    }
    let class_c = StationaryRoad {
        gd0: 256e-6,
        band: [0.011, 2.83],
        waviness: 2.0,
        coherence: None,
    };
    let (ea, eb) = (
        expected(&ratio, &d, &class_c),
        expected(&plain, &at, &class_c),
    );
    assert!(close(ea.j1, eb.j1) && close(ea.j2, eb.j2) && close(ea.j3, eb.j3));
    for (x, y) in modes(&ratio, &d).iter().zip(modes(&plain, &at)) {
        assert!(close(x.frequency, y.frequency) && close(x.damping_ratio, y.damping_ratio));
    }
    let (pa, pb) = (
        DesignPosition::of(&ratio, &d),
        DesignPosition::of(&plain, &at),
    );
    for w in 0..4 {
        assert!(close(pa.compression[w], pb.compression[w]));
    }
    let (qa, qb) = (per_axle(&ratio, &d), per_axle(&plain, &at));
    assert!(
        close(qa.ride_frequency[0], qb.ride_frequency[0]) && qa.wheel_rate[1] == qb.wheel_rate[1]
    );
    // The default changes nothing, to the bit.
    assert_eq!(plain.at_wheel(&d), d);
    let bad = Vehicle {
        motion_ratio: MotionRatio {
            front: 0.0,
            rear: 1.0,
        },
        ..plain
    };
    assert_eq!(bad.validate().unwrap_err().0, "motion_ratio.front");
}

#[test]
fn the_extended_pass_measures_what_the_trace_measures() {
    // The run's extended metrics (a pass of their own over the dense system,
    // eight designs a batch) against the same definitions over a traced
    // response: the tyres, the travel from the design position with a
    // load's sag, and the seats. Both sum the same samples; only rounding
    // and the two realisations of the Wk filter (within 10⁻¹¹) differ. The
    // paper's metrics keep their bits.
    use suspension_model::road::Track;
    use suspension_model::seats::{SeatComfort, SeatSpec, Seats};
    use suspension_model::statics::{DesignPosition, TyresAndTravel};
    let mut v = Vehicle {
        seats: Seats::from_specs(&[
            SeatSpec {
                name: "driver".into(),
                x: 0.4,
                y: 0.35,
                mass: None,
                stiffness: None,
                damping: None,
            },
            SeatSpec {
                name: "rear".into(),
                x: -0.7,
                y: -0.35,
                mass: None,
                stiffness: None,
                damping: None,
            },
        ])
        .unwrap(),
        ..Vehicle::default()
    };
    v.anti_roll_bar.front = 12_000.0;
    let mut loaded = v;
    loaded.sprung_mass += 250.0;
    let spec = crate::paper_road(Tracks::Independent, Track::Left);
    let u = inputs_for(&spec, &v, 0.001, 15.0);
    let designs: Vec<Suspension> = (0..9)
        .map(|i| {
            let f = i as f64 / 8.0;
            let mut s = Suspension::front_rear(
                18_000.0 + 30_000.0 * f,
                40_000.0,
                900.0 + 3_000.0 * f,
                2_500.0,
            );
            if i % 2 == 1 {
                s.damping[1] *= 1.2;
            }
            s
        })
        .collect();
    for (vehicle, reference) in [(v, v), (loaded, v)] {
        let plain = Simulator::new(vehicle, 0.001, &u, false).evaluate(&designs);
        let sim = Simulator::new(vehicle, 0.001, &u, false).with_extended(reference);
        let ext = sim.evaluate(&designs);
        for (k, d) in designs.iter().enumerate() {
            let (p, e) = (plain[k], ext[k]);
            assert_eq!(p.j1.to_bits(), e.j1.to_bits());
            assert_eq!(
                p.max_suspension_travel.to_bits(),
                e.max_suspension_travel.to_bits()
            );
            assert!(p.extended.dlc.is_nan() && !e.extended.dlc.is_nan());
            let (_, trace) = sim.trace(d);
            let at = DesignPosition::of(&vehicle, d);
            let written = DesignPosition::of(&reference, d);
            let sag = std::array::from_fn(|w| at.compression[w] - written.compression[w]);
            let t = TyresAndTravel::of(&trace, &at, &vehicle, sag);
            let x = e.extended;
            let close = |a: f64, b: f64, tol: f64, what: &str| {
                assert!(
                    (a - b).abs() <= tol * b.abs(),
                    "design {k} {what}: {a} against {b}"
                );
            };
            close(x.dlc, t.dlc, 1e-12, "dlc");
            assert_eq!(x.lift_off, t.lift_off, "design {k}");
            close(x.max_bump_travel, t.max_bump_travel, 1e-12, "bump");
            close(x.max_rebound_travel, t.max_rebound_travel, 1e-12, "rebound");
            let seats: Vec<SeatComfort> = vehicle
                .seats
                .iter()
                .map(|s| SeatComfort::at(&trace, s, 0.001))
                .collect();
            let worst = |f: fn(&SeatComfort) -> f64| seats.iter().map(f).fold(0.0, f64::max);
            close(x.seat_accel, worst(|s| s.accel), 1e-9, "seat_accel");
            close(x.seat_wk, worst(|s| s.wk), 1e-9, "seat_wk");
            close(x.seat_vdv, worst(|s| s.vdv), 1e-9, "seat_vdv");
            close(
                x.seat_crest_factor,
                worst(|s| s.crest_factor),
                1e-9,
                "crest",
            );
            // The loaded car sags toward bump: its bump travel counts it.
            if vehicle != reference {
                assert!(sag.iter().all(|s| *s > 0.0), "{sag:?}");
            }
        }
        // Lift-off happens on this road (the bump) for some design.
        assert!(ext.iter().any(|m| m.extended.lift_off > 0.0));
    }
}

#[test]
fn a_stationary_seat_at_the_centre_is_j1_and_both_paths_agree_off_it() {
    // A seat at (0, 0) is the body's heave: its expected RMS is J1 and its
    // weighted RMS wk_accel. Off the centre the split path (half sum and
    // half difference) and the dense 7-DOF path give the same values for a
    // symmetric design, which takes the split path.
    use suspension_model::seats::{SeatSpec, Seats};
    use suspension_model::stationary::{
        expected_dense, expected_with, splits, Quadrature, StationaryRoad,
    };
    let seat = |name: &str, x: f64, y: f64| SeatSpec {
        name: name.into(),
        x,
        y,
        mass: None,
        stiffness: None,
        damping: None,
    };
    let v = Vehicle {
        seats: Seats::from_specs(&[seat("centre", 0.0, 0.0), seat("driver", 0.5, 0.4)]).unwrap(),
        ..Vehicle::default()
    };
    let road = StationaryRoad {
        gd0: 256e-6,
        band: [0.011, 2.83],
        waviness: 2.0,
        coherence: None,
    };
    let q = Quadrature::new(&v, &road);
    let d = Suspension::paper_optimized();
    assert!(splits(&v, &d));
    let (split, dense) = (expected_with(&q, &v, &d), expected_dense(&q, &v, &d));
    for e in [split, dense] {
        assert!(
            (e.seats[0][0] / e.j1 - 1.0).abs() < 1e-12,
            "{:?} {}",
            e.seats[0],
            e.j1
        );
        assert!((e.seats[0][1] / e.wk_accel - 1.0).abs() < 1e-12);
        assert!(e.seats[2][0].is_nan(), "no third seat");
    }
    for k in 0..2 {
        let (a, b) = (split.seats[1][k], dense.seats[1][k]);
        assert!((a / b - 1.0).abs() < 1e-9, "{k}: {a} {b}");
    }
    // Off the centre the seat feels pitch and roll too.
    assert!((split.seats[1][0] / split.j1 - 1.0).abs() > 0.01);
}
