//! The seated path: the full car with its seats' own degrees of freedom.
//!
//! A seat with `mass` is the occupant's mass on a cushion spring and damper
//! to its point on the body, `x_c − y·θx − x·θy`; it pushes back on the
//! body, so the car has `7 + s` degrees of freedom and neither the split
//! kernel nor the 14-state one holds it. This path discretises the enlarged
//! model exactly (first-order hold, as the kernels), steps one design at a
//! time in plain arithmetic, records the whole response and measures every
//! metric from it by the definitions the kernels follow (the trapezoidal
//! rule, the Wk cascade, [`TyresAndTravel::of`], [`SeatComfort`]); with no
//! seat mass it gives the kernels' metrics within rounding (tested). A spec
//! without a seat mass never comes here.

use nalgebra::{DMatrix, DVector};

use super::Trace;
use crate::comfort::wk_weighted;
use crate::discrete::first_order_hold;
use crate::metrics::{Extended, Metrics};
use crate::seats::{trapezoid_rms, SeatComfort};
use crate::statics::{DesignPosition, TyresAndTravel};
use crate::vehicle::{Suspension, Vehicle, DOF, HEAVE, INPUTS, PITCH, ROLL, WHEEL};

/// The enlarged model's mass (diagonal), damping and stiffness matrices,
/// `N = 7 + s` square: the car's, then one row per seat with its own mass,
/// in `vehicle.seats`' order, each coupled to its point by `g gᵀ` with
/// `g = [point row; −1 at the seat]`.
pub fn seated_matrices(
    vehicle: &Vehicle,
    design: &Suspension,
) -> (Vec<f64>, DMatrix<f64>, DMatrix<f64>) {
    let seats: Vec<_> = vehicle.seats.iter().filter(|s| s.has_mass()).collect();
    let n = DOF + seats.len();
    let (c7, k7) = vehicle.damping_stiffness(design);
    let m7 = vehicle.mass_matrix();
    let mut m = vec![0.0; n];
    let mut c = DMatrix::<f64>::zeros(n, n);
    let mut k = DMatrix::<f64>::zeros(n, n);
    for i in 0..DOF {
        m[i] = m7[(i, i)];
        for j in 0..DOF {
            c[(i, j)] = c7[(i, j)];
            k[(i, j)] = k7[(i, j)];
        }
    }
    for (s, seat) in seats.iter().enumerate() {
        let mut g = DVector::<f64>::zeros(n);
        for (j, r) in seat.row().into_iter().enumerate() {
            g[j] = r;
        }
        g[DOF + s] = -1.0;
        let ggt = &g * g.transpose();
        k += &ggt * seat.stiffness;
        c += &ggt * seat.damping;
        m[DOF + s] = seat.mass;
    }
    (m, c, k)
}

/// The response of one design over the inputs, about its design position:
/// the trace the report and `evaluate` read, every seat mass's acceleration
/// included.
pub(super) fn trace(
    vehicle: &Vehicle,
    design: &Suspension,
    inputs: &[[f64; INPUTS]],
    dt: f64,
) -> Trace {
    let (m, c, k) = seated_matrices(vehicle, design);
    let n = m.len();
    let mut a = DMatrix::<f64>::zeros(2 * n, 2 * n);
    let mut b = DMatrix::<f64>::zeros(2 * n, INPUTS);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -k[(i, j)] / m[i];
            a[(n + i, n + j)] = -c[(i, j)] / m[i];
        }
    }
    for w in 0..INPUTS {
        b[(n + WHEEL + w, w)] = vehicle.tire_stiffness / vehicle.unsprung_mass;
    }
    let (phi, g0, g1) = first_order_hold(&a, &b, dt);
    // The accelerations of the body's heave, roll and pitch and of each
    // seat mass: rows of `−M⁻¹ (K, C)` over the state (the road enters the
    // wheel rows only).
    let rows: Vec<usize> = [HEAVE, ROLL, PITCH].into_iter().chain(DOF..n).collect();
    let acc_rows = DMatrix::<f64>::from_fn(rows.len(), 2 * n, |r, j| a[(n + rows[r], j)]);
    let mut accel = DVector::<f64>::zeros(rows.len());
    let seats: Vec<String> = vehicle
        .seats
        .iter()
        .filter(|s| s.has_mass())
        .map(|s| s.name().to_string())
        .collect();
    let mut t = Trace {
        seat_masses: seats.into_iter().map(|s| (s, Vec::new())).collect(),
        ..Trace::default()
    };
    let mut x = DVector::<f64>::zeros(2 * n);
    let mut next = DVector::<f64>::zeros(2 * n);
    for (step, u) in inputs.iter().enumerate() {
        if step > 0 {
            let (u0, u1) = (&inputs[step - 1], u);
            next.gemv(1.0, &phi, &x, 0.0);
            for w in 0..INPUTS {
                for i in 0..2 * n {
                    next[i] += g0[(i, w)] * u0[w] + g1[(i, w)] * u1[w];
                }
            }
            std::mem::swap(&mut x, &mut next);
        }
        accel.gemv(1.0, &acc_rows, &x, 0.0);
        t.time.push(step as f64 * dt);
        t.heave.push(x[HEAVE]);
        t.roll.push(x[ROLL]);
        t.pitch.push(x[PITCH]);
        t.accel.push(accel[0]);
        t.roll_accel.push(accel[1]);
        t.pitch_accel.push(accel[2]);
        for (s, (_, a)) in t.seat_masses.iter_mut().enumerate() {
            a.push(accel[3 + s]);
        }
        for w in 0..4 {
            t.road[w].push(u[w]);
            t.tire_deflection[w].push(x[WHEEL + w] - u[w]);
            let g = vehicle.deflection_row(w);
            t.suspension_deflection[w].push((0..DOF).map(|j| g[j] * x[j]).sum());
        }
    }
    t
}

/// Every metric of one design from its trace, as the kernels define them:
/// the Wk-weighted RMS when `wk`, and the extended metrics when `extended`
/// gives the vehicle as written (whose design position a load's sag counts
/// from).
pub(super) fn metrics(
    vehicle: &Vehicle,
    design: &Suspension,
    t: &Trace,
    dt: f64,
    wk: bool,
    extended: Option<&Vehicle>,
) -> Metrics {
    // `(∫ Σ s² dt / T)^½` of the signals by the trapezoidal rule, as J2 sums the wheels.
    let summed = |signals: &[&Vec<f64>]| -> f64 {
        let n = t.time.len();
        let v: Vec<f64> = (0..n)
            .map(|k| signals.iter().map(|s| s[k] * s[k]).sum::<f64>())
            .collect();
        if n < 2 {
            return f64::NAN;
        }
        let s = v.iter().sum::<f64>() - 0.5 * (v[0] + v[n - 1]);
        (s / (n - 1) as f64).max(0.0).sqrt()
    };
    let tires: Vec<&Vec<f64>> = t.tire_deflection.iter().collect();
    let travel: Vec<&Vec<f64>> = t.suspension_deflection.iter().collect();
    let peak = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let finite = t
        .accel
        .iter()
        .chain(&t.roll)
        .chain(&t.pitch)
        .all(|v| v.is_finite())
        && tires
            .iter()
            .chain(&travel)
            .all(|s| s.iter().all(|v| v.is_finite()));
    let mut out = Metrics {
        j1: trapezoid_rms(&t.accel),
        j2: summed(&tires),
        j3: summed(&[&t.roll, &t.pitch]),
        rms_suspension_travel: summed(&travel),
        wk_accel: if wk {
            trapezoid_rms(&wk_weighted(&t.accel, dt))
        } else {
            f64::NAN
        },
        max_suspension_travel: travel.iter().map(|s| peak(s)).fold(0.0, f64::max),
        max_roll: peak(&t.roll),
        max_pitch: peak(&t.pitch),
        extended: Extended::NONE,
        finite,
    };
    if let Some(written) = extended {
        let at = DesignPosition::of(vehicle, design);
        let as_written = DesignPosition::of(written, design);
        let sag = std::array::from_fn(|w| at.compression[w] - as_written.compression[w]);
        let tt = TyresAndTravel::of(t, &at, vehicle.tire_stiffness, sag);
        let mut e = Extended {
            dlc: tt.dlc,
            lift_off: tt.lift_off,
            max_bump_travel: tt.max_bump_travel,
            max_rebound_travel: tt.max_rebound_travel,
            ..Extended::NONE
        };
        let worst = |old: f64, new: f64| if old.is_nan() { new } else { old.max(new) };
        for seat in vehicle.seats.iter() {
            let s = SeatComfort::at(t, seat, dt);
            e.seat_accel = worst(e.seat_accel, s.accel);
            e.seat_wk = worst(e.seat_wk, s.wk);
            e.seat_vdv = worst(e.seat_vdv, s.vdv);
            e.seat_crest_factor = worst(e.seat_crest_factor, s.crest_factor);
        }
        out.extended = e;
    }
    out.or_nan_if_diverged()
}
