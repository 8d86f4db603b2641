//! The stationary evaluator against independent integrals, simulation and
//! limits.

use super::*;
use crate::vehicle::{INPUTS, STATES};

/// The same integral another way: the 14-state first-order model's
/// `C (jωI − A)⁻¹ B` by nalgebra's LU, on a fine uniform trapezoid grid.
fn independent(vehicle: &Vehicle, design: &Suspension, road: &StationaryRoad) -> [f64; 3] {
    let (a, b) = vehicle.state_space(design);
    let tau = vehicle.wheelbase() / vehicle.speed;
    let v = vehicle.speed;
    let (f1, f2) = (road.band[0] * v, road.band[1] * v);
    let n = 200_000;
    let df = (f2 - f1) / n as f64;
    let (mut j1, mut j2, mut j3) = (0.0, 0.0, 0.0);
    for k in 0..=n {
        let f = f1 + k as f64 * df;
        let w = 2.0 * std::f64::consts::PI * f;
        // jωI − A.
        let m = nalgebra::DMatrix::<C64>::from_fn(STATES, STATES, |i, j| {
            C64::new(-a[(i, j)], if i == j { w } else { 0.0 })
        });
        let bb = nalgebra::DMatrix::<C64>::from_fn(STATES, INPUTS, |i, j| C64::new(b[(i, j)], 0.0));
        let x = m.lu().solve(&bb).expect("regular");
        let delay = C64::from_polar(1.0, -w * tau);
        let s = road.temporal_psd(f, v) * if k == 0 || k == n { 0.5 } else { 1.0 } * df;
        let gamma = road
            .coherence
            .map(|c| c.at(f / v, vehicle.c + vehicle.d))
            .unwrap_or(0.0);
        // Each output's response to each track: [accel, tire 1–4, roll, pitch].
        let mut h = [[C64::new(0.0, 0.0); 7]; 2];
        for (t, (front, rear)) in [(0usize, 3usize), (1, 2)].into_iter().enumerate() {
            let col = |i: usize| x[(i, front)] + x[(i, rear)] * delay;
            // Acceleration: the heave velocity's derivative, jω·v_c.
            h[t][0] = col(DOF + HEAVE) * C64::new(0.0, w);
            for wheel in 0..4 {
                let road_h = if wheel == front {
                    C64::new(1.0, 0.0)
                } else if wheel == rear {
                    delay
                } else {
                    C64::new(0.0, 0.0)
                };
                h[t][1 + wheel] = col(WHEEL + wheel) - road_h;
            }
            h[t][5] = col(ROLL);
            h[t][6] = col(PITCH);
        }
        // E = S·(|H_L|² + |H_R|² + 2γ·Re(H_L H_R*)) per output.
        let e = |k: usize| {
            h[0][k].norm_sqr() + h[1][k].norm_sqr() + 2.0 * gamma * (h[0][k] * h[1][k].conj()).re
        };
        j1 += e(0) * s;
        j2 += (1..5).map(e).sum::<f64>() * s;
        j3 += (e(5) + e(6)) * s;
    }
    [j1.sqrt(), j2.sqrt(), j3.sqrt()]
}

#[test]
fn the_integral_agrees_with_an_independent_computation_to_a_tenth_of_a_percent() {
    let v = Vehicle::default();
    let road = StationaryRoad {
        gd0: 1024e-6,
        band: [0.011, 2.83],
        waviness: 2.0,
        coherence: None,
    };
    for design in [
        Suspension::baseline(),
        Suspension::paper_optimized(),
        Suspension::front_rear(21_000.0, 59_000.0, 1_100.0, 4_900.0),
        Suspension::front_rear(20_000.0, 20_000.0, 1_000.0, 1_000.0),
        Suspension::front_rear(60_000.0, 60_000.0, 5_000.0, 5_000.0),
        Suspension::front_rear(60_000.0, 20_000.0, 1_000.0, 5_000.0),
        Suspension {
            stiffness: [30_000.0, 31_000.0, 40_000.0, 41_000.0],
            damping: [2_000.0, 2_100.0, 2_200.0, 2_300.0],
            anti_roll_bar: None,
            rebound_ratio: None,
        },
    ] {
        let e = expected(&v, &design, &road);
        let r = independent(&v, &design, &road);
        let worst = [(e.j1, r[0]), (e.j2, r[1]), (e.j3, r[2])]
            .iter()
            .map(|(g, w)| (g / w - 1.0).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{} frequencies; J1 {} / {}, J2 {} / {}, J3 {} / {}: worst relative error {worst:.1e}",
            Quadrature::new(&v, &road).len(),
            e.j1,
            r[0],
            e.j2,
            r[1],
            e.j3,
            r[2]
        );
        for (got, want) in [(e.j1, r[0]), (e.j2, r[1]), (e.j3, r[2])] {
            // The quadrature's own error: 3e-5 at worst over these designs.
            assert!(
                (got / want - 1.0).abs() < 1e-4,
                "{design:?}: {got} against {want}"
            );
        }
    }
}

#[test]
fn coherent_tracks_agree_with_the_independent_integral_and_have_the_right_limits() {
    let v = Vehicle::default();
    let road = |coherence| StationaryRoad {
        gd0: 1024e-6,
        band: [0.011, 2.83],
        waviness: 2.0,
        coherence,
    };
    let coherent = road(Some(Coherence::Exponential(1.5)));
    let asym = Suspension {
        stiffness: [30_000.0, 31_000.0, 40_000.0, 41_000.0],
        damping: [2_000.0, 2_100.0, 2_200.0, 2_300.0],
        anti_roll_bar: None,
        rebound_ratio: None,
    };
    for design in [Suspension::baseline(), Suspension::paper_optimized(), asym] {
        let e = expected(&v, &design, &coherent);
        let r = independent(&v, &design, &coherent);
        for (got, want) in [(e.j1, r[0]), (e.j2, r[1]), (e.j3, r[2])] {
            assert!(
                (got / want - 1.0).abs() < 1e-4,
                "{design:?}: {got} against {want}"
            );
        }
    }
    // The split and the 7-DOF path agree with coherence too.
    let q = Quadrature::new(&v, &coherent);
    let d = Suspension::paper_optimized();
    let (s, dense) = (expected_with(&q, &v, &d), expected_dense(&q, &v, &d));
    for (a, b) in [
        (s.j1, dense.j1),
        (s.j2, dense.j2),
        (s.j3, dense.j3),
        (s.wk_accel, dense.wk_accel),
    ] {
        assert!((a / b - 1.0).abs() < 1e-11, "split {a}, dense {b}");
    }
    // ρ = 0: identical tracks, so a symmetric car does not roll; a very
    // large ρ: independent tracks again.
    let same = expected(&v, &d, &road(Some(Coherence::Exponential(0.0))));
    let apart = expected(&v, &d, &road(None));
    assert!(
        same.sigma_roll < 1e-9 * apart.sigma_roll,
        "{}",
        same.sigma_roll
    );
    let far = expected(&v, &d, &road(Some(Coherence::Exponential(1e12))));
    for (a, b) in [(far.j1, apart.j1), (far.j2, apart.j2), (far.j3, apart.j3)] {
        assert!((a / b - 1.0).abs() < 1e-12);
    }
    // Coherence moves variance from the roll half to the heave–pitch half:
    // more body acceleration, less roll, than with independent tracks.
    let mid = expected(&v, &d, &coherent);
    assert!(mid.j1 > apart.j1 && mid.sigma_roll < apart.sigma_roll);
}

#[test]
fn the_left_right_split_equals_the_dense_system_and_needs_a_symmetric_car() {
    let road = StationaryRoad {
        gd0: 1024e-6,
        band: [0.011, 2.83],
        waviness: 2.0,
        coherence: None,
    };
    for (v, design) in [
        (Vehicle::default(), Suspension::baseline()),
        (Vehicle::default(), Suspension::paper_optimized()),
        (
            Vehicle {
                speed: 30.0,
                a: 1.2,
                b: 1.5,
                ..Vehicle::default()
            },
            Suspension::front_rear(60_000.0, 20_000.0, 1_000.0, 5_000.0),
        ),
    ] {
        assert!(splits(&v, &design));
        let q = Quadrature::new(&v, &road);
        let s = expected_with(&q, &v, &design);
        let d = expected_dense(&q, &v, &design);
        let pairs = [
            (s.j1, d.j1),
            (s.j2, d.j2),
            (s.j3, d.j3),
            (s.rms_suspension_travel, d.rms_suspension_travel),
            (s.wk_accel, d.wk_accel),
            (s.sigma_roll, d.sigma_roll),
            (s.sigma_pitch, d.sigma_pitch),
            (s.sigma_travel[0], d.sigma_travel[0]),
            (s.sigma_travel[3], d.sigma_travel[3]),
        ];
        for (a, b) in pairs {
            assert!(
                (a / b - 1.0).abs() < 1e-11,
                "{design:?}: split {a}, dense {b}"
            );
        }
    }
    // An off-centre body or one wheel different: the split does not apply.
    let off = Vehicle {
        c: 0.9,
        d: 1.1,
        ..Vehicle::default()
    };
    assert!(!splits(&off, &Suspension::baseline()));
    let mut odd = Suspension::baseline();
    odd.damping[3] *= 1.1;
    assert!(!splits(&Vehicle::default(), &odd));
}

#[test]
fn improvements_do_not_depend_on_the_class_only_on_the_spectrum_shape() {
    // Linear model: every RMS value scales with sqrt(Gd(n0)), so a design's
    // improvement over the baseline is the same on classes A to E.
    let v = Vehicle::default();
    let ratio = |gd0: f64| {
        let road = StationaryRoad {
            gd0,
            band: [0.011, 2.83],
            waviness: 2.0,
            coherence: None,
        };
        let b = expected(&v, &Suspension::baseline(), &road);
        let p = expected(&v, &Suspension::paper_optimized(), &road);
        [p.j1 / b.j1, p.j2 / b.j2, p.j3 / b.j3]
    };
    let (a, e) = (ratio(16e-6), ratio(4096e-6));
    for k in 0..3 {
        assert!((a[k] / e[k] - 1.0).abs() < 1e-12);
    }
}

#[test]
fn gains_are_the_integrands_of_the_expected_values() {
    // At low frequency the body follows the road: rolls by the tracks'
    // difference over the track width (√2/(c+d) per unit height of one of
    // two independent tracks), and the tire deflects only under the warp
    // the rear wheels' delay makes, 1 − e^{−jωτ} ≈ jωτ: in proportion to f.
    // Integrated against a narrow band, the gains give the expected value.
    let v = Vehicle::default();
    let d = Suspension::baseline();
    let (a, b) = (gains(&v, &d, 0.01), gains(&v, &d, 0.05));
    assert!(
        (a.roll / (2f64.sqrt() / (v.c + v.d)) - 1.0).abs() < 1e-3,
        "{a:?}"
    );
    assert!((a.tire / b.tire / 0.2 - 1.0).abs() < 0.01, "{a:?} {b:?}");
    let (f1, f2) = (9.9, 10.1);
    let road = StationaryRoad {
        gd0: 1024e-6,
        band: [f1 / v.speed, f2 / v.speed],
        waviness: 2.0,
        coherence: None,
    };
    let e = expected(&v, &d, &road);
    let g = gains(&v, &d, 10.0);
    let s: f64 = (0..=200)
        .map(|k| {
            let f = f1 + (f2 - f1) * k as f64 / 200.0;
            road.temporal_psd(f.clamp(f1 * 1.000001, f2 * 0.999999), v.speed)
                * if k == 0 || k == 200 { 0.5 } else { 1.0 }
        })
        .sum::<f64>()
        * (f2 - f1)
        / 200.0;
    assert!(
        (e.j2 / (g.tire * s.sqrt()) - 1.0).abs() < 0.01,
        "{} vs {}",
        e.j2,
        g.tire * s.sqrt()
    );
}

#[test]
fn mirrored_wheels_travel_alike_and_rms_values_scale_with_the_road() {
    // Tracks alike in law and a left-right symmetric car: roll comes from
    // the tracks' difference, so it is there, and mirrored wheels travel alike.
    let v = Vehicle::default();
    let road = StationaryRoad {
        gd0: 256e-6,
        band: [0.011, 2.83],
        waviness: 2.0,
        coherence: None,
    };
    let e = expected(&v, &Suspension::baseline(), &road);
    assert!(e.sigma_roll > 0.0 && e.sigma_pitch > 0.0);
    assert!((e.sigma_travel[0] / e.sigma_travel[1] - 1.0).abs() < 1e-9);
    assert!((e.sigma_travel[2] / e.sigma_travel[3] - 1.0).abs() < 1e-9);
    // Four times Gd(n0) doubles every RMS value (the model is linear).
    let e4 = expected(
        &v,
        &Suspension::baseline(),
        &StationaryRoad {
            gd0: 4.0 * 256e-6,
            ..road
        },
    );
    for (a, b) in [(e.j1, e4.j1), (e.j2, e4.j2), (e.j3, e4.j3)] {
        assert!((b / a - 2.0).abs() < 1e-12);
    }
}
