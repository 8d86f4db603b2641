//! Expected values on a stationary random road, without simulating: the
//! car's frequency response to each track, with the rear wheels' delay
//! `(a+b)/v` exact as a phase `e^{−jωτ}`, integrated against the road's PSD.
//!
//! The road is an ISO 8608 class as a random process: each track a one-sided
//! spatial PSD `Gd(n) = Gd(n0)·(n/n0)^−w` on a band of spatial frequencies
//! (cycles/m), 0 outside, the two tracks independent. At speed v the
//! temporal PSD is `Gd(f/v)/v` per Hz. For an output y with transfer
//! functions `H_yL`, `H_yR` from the left and right track heights,
//! `E[y²] = ∫ (|H_yL|² + |H_yR|²)·Gd(f/v)/v df`.
//!
//! This module is the evaluator alone, tested against a long time-domain
//! simulation and against an independent integration of the same integral;
//! it is not yet a road set a spec can name.

use nalgebra::{Complex, SMatrix, SVector};

use super::comfort::wk_gain;
use super::vehicle::{Suspension, Vehicle, DOF, HEAVE, PITCH, ROLL, WHEEL};

type C64 = Complex<f64>;

/// A stationary road: the class's `Gd(n0)` (m³), the band (cycles/m) and the waviness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationaryRoad {
    /// `Gd(n0)` in m³ at `n0 = 0.1` cycles/m.
    pub gd0: f64,
    /// `[n1, n2]` in cycles/m.
    pub band: [f64; 2],
    /// The PSD's exponent `w` (2 for ISO 8608).
    pub waviness: f64,
}

impl StationaryRoad {
    /// One track's temporal PSD per Hz at `f` Hz and speed `v` m/s.
    pub fn temporal_psd(&self, f: f64, v: f64) -> f64 {
        let n = f / v;
        if n < self.band[0] || n > self.band[1] {
            return 0.0;
        }
        self.gd0 * (n / 0.1).powf(-self.waviness) / v
    }
}

/// Expected (infinite-time) RMS values and standard deviations on a stationary road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Expected {
    /// `sqrt(E[ẍ_c²])`, m/s².
    pub j1: f64,
    /// `sqrt(Σ_i E[(x_wi − x_ri)²])`, m.
    pub j2: f64,
    /// `sqrt(E[θx²] + E[θy²])`, rad.
    pub j3: f64,
    /// `sqrt(Σ_i E[δ_i²])`, m.
    pub rms_suspension_travel: f64,
    /// ISO 2631-1 Wk-weighted RMS body acceleration, m/s².
    pub wk_accel: f64,
    /// Standard deviation of each wheel's suspension deflection, m.
    pub sigma_travel: [f64; 4],
    /// Standard deviation of roll θx, rad.
    pub sigma_roll: f64,
    /// Standard deviation of pitch θy, rad.
    pub sigma_pitch: f64,
}

/// The squared magnitudes of every output's response at one frequency, summed
/// over the two tracks: [accel, tire 1–4, travel 1–4, roll, pitch].
const OUTPUTS: usize = 11;

/// Solves the complex 7×7 system `Z q = b` by Gaussian elimination with
/// partial pivoting, for several right-hand sides at once.
fn solve<const R: usize>(
    mut z: SMatrix<C64, DOF, DOF>,
    mut b: SMatrix<C64, DOF, R>,
) -> SMatrix<C64, DOF, R> {
    for col in 0..DOF {
        let p = (col..DOF)
            .max_by(|&i, &j| z[(i, col)].norm().total_cmp(&z[(j, col)].norm()))
            .expect("rows");
        if p != col {
            z.swap_rows(p, col);
            b.swap_rows(p, col);
        }
        let d = z[(col, col)];
        for r in col + 1..DOF {
            let f = z[(r, col)] / d;
            if f == C64::new(0.0, 0.0) {
                continue;
            }
            for c in col..DOF {
                let v = z[(col, c)];
                z[(r, c)] -= f * v;
            }
            for c in 0..R {
                let v = b[(col, c)];
                b[(r, c)] -= f * v;
            }
        }
    }
    for col in (0..DOF).rev() {
        for c in 0..R {
            let mut s = b[(col, c)];
            for k in col + 1..DOF {
                s -= z[(col, k)] * b[(k, c)];
            }
            b[(col, c)] = s / z[(col, col)];
        }
    }
    b
}

/// The car's second-order description, built once per design.
struct Car {
    m: SMatrix<f64, DOF, DOF>,
    c: SMatrix<f64, DOF, DOF>,
    k: SMatrix<f64, DOF, DOF>,
    g: [SVector<f64, DOF>; 4],
    kt: f64,
    tau: f64,
}

impl Car {
    fn new(vehicle: &Vehicle, design: &Suspension) -> Car {
        let (c, k) = vehicle.damping_stiffness(design);
        Car {
            m: vehicle.mass_matrix(),
            c,
            k,
            g: std::array::from_fn(|w| vehicle.deflection_row(w)),
            kt: vehicle.tire_stiffness,
            tau: vehicle.wheelbase() / vehicle.speed,
        }
    }

    /// |H|² of every output at `f` Hz, summed over the left and right tracks.
    fn response(&self, f: f64) -> [f64; OUTPUTS] {
        let w = 2.0 * std::f64::consts::PI * f;
        let z = SMatrix::<C64, DOF, DOF>::from_fn(|i, j| {
            C64::new(self.k[(i, j)] - w * w * self.m[(i, j)], w * self.c[(i, j)])
        });
        // Unit height at each wheel: the tire pushes its wheel with K_T.
        let mut b = SMatrix::<C64, DOF, 4>::zeros();
        for wheel in 0..4 {
            b[(WHEEL + wheel, wheel)] = C64::new(self.kt, 0.0);
        }
        let q = solve(z, b);
        let delay = C64::from_polar(1.0, -w * self.tau);
        let mut out = [0.0; OUTPUTS];
        // Left track: wheel 1 now, wheel 4 later; right: wheel 2 now, wheel 3 later.
        for (front, rear) in [(0usize, 3usize), (1, 2)] {
            let resp: SVector<C64, DOF> = q.column(front) + q.column(rear) * delay;
            let mut road = [C64::new(0.0, 0.0); 4];
            road[front] = C64::new(1.0, 0.0);
            road[rear] = delay;
            out[0] += (resp[HEAVE] * w * w).norm_sqr();
            for wheel in 0..4 {
                out[1 + wheel] += (resp[WHEEL + wheel] - road[wheel]).norm_sqr();
                let travel: C64 = (0..DOF).map(|i| resp[i] * self.g[wheel][i]).sum();
                out[5 + wheel] += travel.norm_sqr();
            }
            out[9] += resp[ROLL].norm_sqr();
            out[10] += resp[PITCH].norm_sqr();
        }
        out
    }
}

/// The nodes and weights of the 8-point Gauss–Legendre rule on [−1, 1].
const GAUSS8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_2, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_2, 0.101_228_536_290_376_26),
];

/// Panel edges on `[f1, f2]` Hz, each with 8 Gauss nodes: at most 20 % of the frequency wide (resolving
/// the resonances at low frequency) and at most a quarter of the delay's
/// period `1/τ` (resolving the front–rear interference at high frequency).
fn panels(f1: f64, f2: f64, tau: f64) -> Vec<f64> {
    let cap = 1.0 / (4.0 * tau);
    let mut edges = vec![f1];
    let mut f = f1;
    while f < f2 {
        f = (f + (0.2 * f).min(cap)).min(f2);
        edges.push(f);
    }
    edges
}

/// The expected metrics of `design` on `road`, at the vehicle's speed.
pub fn expected(vehicle: &Vehicle, design: &Suspension, road: &StationaryRoad) -> Expected {
    let car = Car::new(vehicle, design);
    let v = vehicle.speed;
    let (f1, f2) = (road.band[0] * v, road.band[1] * v);
    let mut acc = [0.0; OUTPUTS];
    let mut wk = 0.0;
    let edges = panels(f1, f2, car.tau);
    for pair in edges.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        for (x, wgt) in GAUSS8 {
            let f = mid + half * x;
            let s = road.temporal_psd(f, v) * wgt * half;
            let h = car.response(f);
            for (o, v) in acc.iter_mut().zip(h) {
                *o += v * s;
            }
            wk += h[0] * wk_gain(f).powi(2) * s;
        }
    }
    Expected {
        j1: acc[0].sqrt(),
        j2: acc[1..5].iter().sum::<f64>().sqrt(),
        j3: (acc[9] + acc[10]).sqrt(),
        rms_suspension_travel: acc[5..9].iter().sum::<f64>().sqrt(),
        wk_accel: wk.sqrt(),
        sigma_travel: std::array::from_fn(|w| acc[5 + w].sqrt()),
        sigma_roll: acc[9].sqrt(),
        sigma_pitch: acc[10].sqrt(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::vehicle::{INPUTS, STATES};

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
            let bb =
                nalgebra::DMatrix::<C64>::from_fn(STATES, INPUTS, |i, j| C64::new(b[(i, j)], 0.0));
            let x = m.lu().solve(&bb).expect("regular");
            let delay = C64::from_polar(1.0, -w * tau);
            let s = road.temporal_psd(f, v) * if k == 0 || k == n { 0.5 } else { 1.0 } * df;
            for (front, rear) in [(0usize, 3usize), (1, 2)] {
                let col = |i: usize| x[(i, front)] + x[(i, rear)] * delay;
                // Acceleration: the heave velocity's derivative, jω·v_c.
                j1 += (col(DOF + HEAVE) * C64::new(0.0, w)).norm_sqr() * s;
                for wheel in 0..4 {
                    let road_h = if wheel == front {
                        C64::new(1.0, 0.0)
                    } else if wheel == rear {
                        delay
                    } else {
                        C64::new(0.0, 0.0)
                    };
                    j2 += (col(WHEEL + wheel) - road_h).norm_sqr() * s;
                }
                j3 += (col(ROLL).norm_sqr() + col(PITCH).norm_sqr()) * s;
            }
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
        };
        for design in [
            Suspension::baseline(),
            Suspension::paper_optimized(),
            Suspension::front_rear(21_000.0, 59_000.0, 1_100.0, 4_900.0),
            Suspension {
                stiffness: [30_000.0, 31_000.0, 40_000.0, 41_000.0],
                damping: [2_000.0, 2_100.0, 2_200.0, 2_300.0],
            },
        ] {
            let e = expected(&v, &design, &road);
            let r = independent(&v, &design, &road);
            eprintln!(
                "J1 {} / {}, J2 {} / {}, J3 {} / {}",
                e.j1, r[0], e.j2, r[1], e.j3, r[2]
            );
            for (got, want) in [(e.j1, r[0]), (e.j2, r[1]), (e.j3, r[2])] {
                assert!(
                    (got / want - 1.0).abs() < 1e-5,
                    "{design:?}: {got} against {want}"
                );
            }
        }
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
}
