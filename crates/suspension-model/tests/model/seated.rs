//! Seats with their own mass on a cushion (degrees of freedom of their own):
//! the general path against the kernels where both hold, a seat's
//! transmissibility against its hand solution, the rigid-cushion limit, and
//! the static loads by force balance.

use suspension_model::seats::{SeatComfort, SeatSpec, Seats};
use suspension_model::statics::{DesignPosition, G};
use suspension_model::vehicle::AntiRollBar;
use suspension_model::{Simulator, Suspension, Vehicle};

use crate::{inputs_for, paper_road};
use suspension_model::road::iso8608::Tracks;
use suspension_model::road::Track;

fn seat(name: &str, x: f64, y: f64, cushion: Option<(f64, f64, f64)>) -> SeatSpec {
    match cushion {
        Some((m, k, c)) => SeatSpec::cushioned(name, x, y, m, k, c),
        None => SeatSpec::point(name, x, y),
    }
}

fn with_seats(v: Vehicle, seats: &[SeatSpec]) -> Vehicle {
    Vehicle {
        seats: Seats::from_specs(seats).unwrap(),
        ..v
    }
}

/// A sine of `amp` m at `f` Hz on both tracks, the rear wheels delayed by the wheelbase.
fn sine(v: &Vehicle, f: f64, amp: f64, dt: f64, duration: f64) -> Vec<[f64; 4]> {
    let delay = (v.a + v.b) / v.speed;
    let h = |t: f64| {
        if t < 0.0 {
            0.0
        } else {
            amp * (std::f64::consts::TAU * f * t).sin()
        }
    };
    (0..=(duration / dt).round() as usize)
        .map(|k| {
            let t = k as f64 * dt;
            [h(t), h(t), h(t - delay), h(t - delay)]
        })
        .collect()
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

#[test]
fn the_general_path_measures_what_the_kernels_measure_where_both_hold() {
    // Without a seat mass the kernels hold the car; the general path run on
    // the same car (points on the body, bars, an asymmetric design) gives
    // every metric, the extended ones included, within rounding: the
    // definitions are the same.
    let v = with_seats(
        Vehicle {
            anti_roll_bar: AntiRollBar {
                front: 12_000.0,
                rear: 4_000.0,
            },
            ..Vehicle::default()
        },
        &[
            seat("driver", 0.4, 0.35, None),
            seat("rear", -0.7, -0.35, None),
        ],
    );
    let designs = [
        Suspension::paper_optimized(),
        Suspension {
            stiffness: [30_000.0, 31_000.0, 40_000.0, 41_000.0],
            damping: [2_000.0, 2_100.0, 2_200.0, 2_300.0],
            anti_roll_bar: None,
            rebound_ratio: None,
        },
    ];
    let u = inputs_for(
        &paper_road(Tracks::Independent, Track::Left),
        &v,
        0.001,
        15.0,
    );
    let sim = Simulator::new(v, 0.001, &u, true).with_extended(v);
    let kernel = sim.evaluate(&designs);
    let seated = sim.evaluate_general(&designs);
    for (k, s) in kernel.iter().zip(&seated) {
        for (i, (a, b)) in k.values().iter().zip(s.values()).enumerate() {
            if i == 9 {
                // lift_off: a share of samples, equal unless a sample sits on the threshold.
                assert!((a - b).abs() <= 1.0 / u.len() as f64, "lift_off {a} {b}");
            } else {
                assert!(
                    (a - b).abs() <= 1e-9 * a.abs().max(1e-12),
                    "metric {i}: {a} {b}"
                );
            }
        }
    }
}

#[test]
fn a_seat_mass_follows_its_point_by_the_cushions_transmissibility() {
    // The seat's own equation, m z̈ = −k (z − p) − c (ż − ṗ), makes its
    // acceleration the point's times T(jω) = (k + jωc) / (k − mω² + jωc)
    // in steady state, whatever the car does: below, at and above the
    // cushion's resonance (here 4 Hz, ζ = 0.2; peak |T| ≈ 2.7).
    let (m, fn_) = (70.0, 4.0);
    let w0 = std::f64::consts::TAU * fn_;
    let (k, c) = (m * w0 * w0, 2.0 * 0.2 * m * w0);
    let (x, y) = (0.5, 0.3);
    let v = with_seats(Vehicle::default(), &[seat("driver", x, y, Some((m, k, c)))]);
    let spec = v.seats.iter().next().copied().unwrap();
    let mut peak = (0.0, 0.0);
    for f in [1.5, 3.0, 3.8, 4.0, 6.0, 10.0] {
        let dt = 0.001;
        let u = sine(&v, f, 0.01, dt, 20.0);
        let (_, t) = Simulator::new(v, dt, &u, false).trace(&Suspension::baseline());
        let tail = u.len() - 10_000; // the last 10 s: transients have died out
        let seat_a = t.seat_accel(&spec);
        let point_a = t.point_accel(x, y);
        let got = rms(&seat_a[tail..]) / rms(&point_a[tail..]);
        let w = std::f64::consts::TAU * f;
        let want = ((k * k + (w * c).powi(2)) / ((k - m * w * w).powi(2) + (w * c).powi(2))).sqrt();
        assert!(
            (got / want - 1.0).abs() < 0.005,
            "{f} Hz: {got} against {want}"
        );
        if got > peak.1 {
            peak = (f, got);
        }
    }
    assert!(peak.0 == 3.8 || peak.0 == 4.0, "peak at {} Hz", peak.0);
    assert!(peak.1 > 2.5, "peak {}", peak.1);
}

#[test]
fn a_rigid_cushion_is_its_mass_on_the_body() {
    // A stiff cushion (190 Hz) at the centre of gravity carries its mass
    // with the body: the car then rides as one whose sprung mass is larger
    // by it, and the static tyre loads carry every mass (force balance).
    let m = 80.0;
    let v = with_seats(
        Vehicle::default(),
        &[seat("driver", 0.0, 0.0, Some((m, 1.2e8, 2.0e4)))],
    );
    let heavier = Vehicle {
        sprung_mass: Vehicle::default().sprung_mass + m,
        ..Vehicle::default()
    };
    let u = inputs_for(
        &paper_road(Tracks::Independent, Track::Left),
        &v,
        0.001,
        15.0,
    );
    for d in [Suspension::baseline(), Suspension::paper_optimized()] {
        let a = Simulator::new(v, 0.001, &u, true).evaluate(&[d])[0];
        let b = Simulator::new(heavier, 0.001, &u, true).evaluate(&[d])[0];
        for (p, q) in [
            (a.j1, b.j1),
            (a.j2, b.j2),
            (a.j3, b.j3),
            (a.wk_accel, b.wk_accel),
        ] {
            assert!((p / q - 1.0).abs() < 2e-3, "{p} {q}");
        }
        // The seat's mass feels what the body's centre feels, but for the
        // cushion's own 190 Hz ring at the bump's edges (0.2 % here).
        let (_, t) = Simulator::new(v, 0.001, &u, false).trace(&d);
        let s = v.seats.iter().next().unwrap();
        let seat = SeatComfort::of_signal(&t.seat_accel(s), 0.001).accel;
        assert!((seat / a.j1 - 1.0).abs() < 5e-3, "{seat} {}", a.j1);
        let at = DesignPosition::of(&v, &d);
        let total: f64 = at.tyre_load.iter().sum();
        let want = (v.sprung_mass + m + 4.0 * v.unsprung_mass) * G;
        assert!((total / want - 1.0).abs() < 1e-12, "{total} {want}");
    }
    // Off the centre, the seat's weight loads its own side and axle more.
    let front_left = with_seats(
        Vehicle::default(),
        &[seat("driver", 0.8, 0.5, Some((m, 45_000.0, 900.0)))],
    );
    let plain = DesignPosition::of(&Vehicle::default(), &Suspension::baseline());
    let seated = DesignPosition::of(&front_left, &Suspension::baseline());
    let extra: Vec<f64> = (0..4)
        .map(|w| seated.tyre_load[w] - plain.tyre_load[w])
        .collect();
    assert!((extra.iter().sum::<f64>() / (m * G) - 1.0).abs() < 1e-12);
    assert!(
        extra[0] > extra[1] && extra[0] > extra[3] && extra[2] < extra[1],
        "{extra:?}"
    );
}
