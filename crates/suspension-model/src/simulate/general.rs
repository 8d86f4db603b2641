//! The general path: the full car with its seats' own degrees of freedom and
//! its nonlinear elements, for the cars the kernels cannot hold.
//!
//! A seat with `mass` is the occupant's mass on a cushion spring and damper
//! to its point on the body, `x_c − y·θx − x·θy`; it pushes back on the
//! body, so the car has `7 + s` degrees of freedom. The nonlinear elements
//! (CONTRACT.md's "Nonlinear elements") are forces on top of the linear car
//! with the design's mean damping: per wheel, the damper's bump/rebound split
//! and the bump stop act along the suspension's compression, and a one-sided
//! tyre's correction (it never pulls) on the wheel.
//!
//! The time loop is the exact first-order hold of the linear part with the
//! nonlinear forces as eight more piecewise-linear inputs: each step's end
//! forces are the fixed point `f = F(O·x⁻ + R f)` of the state they give
//! (`x⁻` the step without them, `R = O·F1` their own response), found by
//! Newton rounds per channel from the last sample's forces (each force over
//! `1 − ∂F_i/∂f_i`; the forces are piecewise linear, so a round in the right
//! regime leaves only the small coupling between channels), until a round
//! changes none by more than 1e-12 of the force scale, or 12 rounds. Where a
//! force switches within a step its piecewise-linear assumption is what
//! errs, by O(dt²) at that step; docs/validation.md gives the convergence in
//! `dt` and the agreement with an independent solution.
//! Every metric is measured from the recorded response by the kernels'
//! definitions (the trapezoidal rule, the Wk cascade, [`TyresAndTravel::of`],
//! [`SeatComfort`]); on a linear car without a seat mass this path gives the
//! kernels' metrics within rounding (tested). Such a car never comes here.

use nalgebra::{DMatrix, DVector};

use super::Trace;
use crate::comfort::wk_weighted;
use crate::discrete::first_order_hold;
use crate::metrics::{Extended, Metrics};
use crate::seats::{trapezoid_rms, SeatComfort};
use crate::statics::{DesignPosition, TyresAndTravel};
use crate::vehicle::{
    Contact, Dampers, Suspension, Vehicle, DOF, HEAVE, INPUTS, PITCH, ROLL, WHEEL,
};

/// The nonlinear force channels: one along each wheel's compression (the
/// damper's split and the bump stop), one on each wheel (the tyre's correction).
pub(super) const CHANNELS: usize = 8;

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

/// What the nonlinear forces of one design need: its dampers at the wheel,
/// the split's coefficients, the stops and each tyre's static load.
pub(super) struct Nonlinear {
    /// Each wheel's mean damping at the wheel, Ns/m (what the linear part holds).
    pub(super) damping: [f64; 4],
    /// Each wheel's bump and rebound coefficients over the mean: `2/(1+r)`
    /// and `2r/(1+r)`, `r` its axle's rebound ratio.
    pub(super) split: [(f64, f64); 4],
    /// The dampers' curve (its split is `split`).
    pub(super) dampers: Dampers,
    /// Bump stops: clearance and stiffness.
    pub(super) stops: Option<(f64, f64)>,
    /// Rebound stops: clearance and stiffness.
    pub(super) rebound_stops: Option<(f64, f64)>,
    /// Each tyre's static load when the tyres are one-sided.
    pub(super) one_sided: Option<[f64; 4]>,
    /// The tyres' vertical stiffness, N/m.
    pub(super) tire_stiffness: f64,
    /// Each wheel's compression row over the displacements.
    pub(super) rows: [[f64; DOF]; 4],
}

impl Nonlinear {
    /// The nonlinear forces of `design` on `vehicle`; `None` for a linear design.
    pub(super) fn new(vehicle: &Vehicle, design: &Suspension) -> Option<Nonlinear> {
        vehicle
            .nonlinear_for(design)
            .then(|| Nonlinear::of(vehicle, design))
    }

    /// The forces of `design` on `vehicle` as channels, whether or not they
    /// are nonlinear (a linear design's are zero).
    pub(super) fn of(vehicle: &Vehicle, design: &Suspension) -> Nonlinear {
        let ratios = vehicle.rebound_ratios(design);
        let at = vehicle.at_wheel(design);
        Nonlinear {
            damping: at.damping,
            split: std::array::from_fn(|w| {
                let r = ratios[w / 2];
                (2.0 / (1.0 + r), 2.0 * r / (1.0 + r))
            }),
            dampers: vehicle.dampers,
            stops: vehicle.bump_stops.map(|b| (b.clearance, b.stiffness)),
            rebound_stops: vehicle.rebound_stops.map(|b| (b.clearance, b.stiffness)),
            one_sided: (vehicle.tyres.contact == Contact::OneSided)
                .then(|| DesignPosition::of(vehicle, design).tyre_load),
            tire_stiffness: vehicle.tire_stiffness,
            rows: std::array::from_fn(|w| {
                let g = vehicle.deflection_row(w);
                std::array::from_fn(|j| g[j])
            }),
        }
    }

    /// The rows of the state `x = [q; q̇]` (N displacements first) the
    /// forces read: each wheel's compression, its rate and the wheel's
    /// displacement.
    pub(super) fn observed(&self, n: usize) -> DMatrix<f64> {
        let mut o = DMatrix::<f64>::zeros(OBSERVED, 2 * n);
        for w in 0..4 {
            for j in 0..DOF {
                o[(w, j)] = self.rows[w][j];
                o[(4 + w, n + j)] = self.rows[w][j];
            }
            o[(8 + w, WHEEL + w)] = 1.0;
        }
        o
    }

    /// The Newton factors of wheel `w`'s channels over the end forces'
    /// response `r` (`R = O·F1`): [`newton_factor`] of each force's slope in
    /// its own channel, for the damper in each regime and for the tyre off
    /// the road. The stops' slopes are left out: they change the factor by
    /// about `k·R_δδ` (10⁻³ at 250 kN/m), which costs the rounds nothing.
    pub(super) fn newton_factors(&self, w: usize, r: &DMatrix<f64>) -> NewtonFactors {
        let c = self.damping[w];
        let high = match self.dampers.high_speed_ratio {
            Some(h) if self.dampers.knee.is_some() => (h.bump(), h.rebound()),
            _ => (1.0, 1.0),
        };
        let (cb, cr) = (c * self.split[w].0, c * self.split[w].1);
        let damper = |slope: f64| newton_factor(-(slope - c) * r[(4 + w, w)]);
        NewtonFactors {
            dampers: [
                damper(cb),
                damper(cr),
                damper(cb * high.0),
                damper(cr * high.1),
            ],
            tyre: newton_factor(self.tire_stiffness * r[(8 + w, 4 + w)]),
        }
    }

    /// The channels' forces from the observed quantities `y` (each wheel's
    /// compression, its rate, the wheel's displacement) and the road heights
    /// `u`: along each compression, minus what the damper's split and curve
    /// and the stops add to the mean linear damper; on each wheel, what keeps
    /// a one-sided tyre from pulling. Beside them, each channel's Newton
    /// factor in the regime it is in, from `factors`.
    fn forces(
        &self,
        y: &[f64],
        u: &[f64; INPUTS],
        factors: &[NewtonFactors; 4],
    ) -> ([f64; CHANNELS], [f64; CHANNELS]) {
        let mut f = [0.0; CHANNELS];
        let mut g = [1.0; CHANNELS];
        for w in 0..4 {
            let (delta, rate) = (y[w], y[4 + w]);
            let c = self.damping[w];
            let mut along = self.dampers.force(self.split[w], c, rate) - c * rate;
            let bump = rate > 0.0;
            let below = match self.dampers.knee {
                Some(k) => rate.abs() <= if bump { k.bump() } else { k.rebound() },
                None => true,
            };
            g[w] = factors[w].dampers[usize::from(!bump) + if below { 0 } else { 2 }];
            if let Some((clearance, k)) = self.stops {
                along += k * (delta - clearance).max(0.0);
            }
            if let Some((clearance, k)) = self.rebound_stops {
                along -= k * (-delta - clearance).max(0.0);
            }
            f[w] = -along;
            if let Some(load) = self.one_sided {
                // The linear tyre's dynamic force kt·(u − x_w) may not fall below −load.
                let linear = self.tire_stiffness * (u[w] - y[8 + w]);
                f[4 + w] = (-load[w] - linear).max(0.0);
                if f[4 + w] > 0.0 {
                    g[4 + w] = factors[w].tyre;
                }
            }
        }
        (f, g)
    }
}

/// Wheel `w`'s Newton factors: its damper channel's in bump and in rebound
/// below the knee, then above it, and its tyre channel's off the road.
pub(super) struct NewtonFactors {
    /// `[bump, rebound, bump above the knee, rebound above the knee]`.
    pub(super) dampers: [f64; 4],
    /// The tyre's, where it is off the road (1 on it: the force is zero there).
    pub(super) tyre: f64,
}

/// The most rounds of a step's fixed point.
pub(super) const ROUNDS: usize = 12;

/// A channel's Newton factor `1/(1 − d)`, `d` its force's slope in its own
/// channel (held below ½, so that a round never overshoots): a round moves
/// the force by the factor times the change the state asks for.
pub(super) fn newton_factor(d: f64) -> f64 {
    1.0 / (1.0 - d.min(0.5))
}

/// The quantities the nonlinear forces read: 4 compressions, 4 rates, 4 wheels.
pub(super) const OBSERVED: usize = 12;

/// The enlarged car's state-space form `ẋ = A x + B [u; f]` over `x = [q; q̇]`:
/// the road's inputs, then (where `nonlinear`) the force channels, along each
/// wheel's compression and on each wheel.
pub(super) fn system(
    vehicle: &Vehicle,
    (m, c, k): &(Vec<f64>, DMatrix<f64>, DMatrix<f64>),
    nonlinear: Option<&Nonlinear>,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = m.len();
    let channels = if nonlinear.is_some() { CHANNELS } else { 0 };
    let mut a = DMatrix::<f64>::zeros(2 * n, 2 * n);
    let mut b = DMatrix::<f64>::zeros(2 * n, INPUTS + channels);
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
    if let Some(nl) = nonlinear {
        for w in 0..4 {
            for j in 0..DOF {
                b[(n + j, INPUTS + w)] = nl.rows[w][j] / m[j];
            }
            b[(n + WHEEL + w, INPUTS + 4 + w)] = 1.0 / m[WHEEL + w];
        }
    }
    (a, b)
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
    let matrices = seated_matrices(vehicle, design);
    let n = matrices.0.len();
    let nonlinear = Nonlinear::new(vehicle, design);
    let channels = if nonlinear.is_some() { CHANNELS } else { 0 };
    let (a, b) = system(vehicle, &matrices, nonlinear.as_ref());
    let (phi, g0, g1) = first_order_hold(&a, &b, dt);
    // The road's weights on both ends of a step side by side, and the
    // forces' at its start and at its end.
    let mut road = DMatrix::<f64>::zeros(2 * n, 2 * INPUTS);
    road.columns_mut(0, INPUTS)
        .copy_from(&g0.columns(0, INPUTS));
    road.columns_mut(INPUTS, INPUTS)
        .copy_from(&g1.columns(0, INPUTS));
    let f0 = g0.columns(INPUTS, channels).into_owned();
    let f1 = g1.columns(INPUTS, channels).into_owned();
    // What the forces read of the state, and how the end-of-step forces move it.
    let observed = nonlinear.as_ref().map(|nl| nl.observed(n));
    let response = observed.as_ref().map(|o| o * &f1);
    let factors: Option<[NewtonFactors; 4]> = nonlinear
        .as_ref()
        .zip(response.as_ref())
        .map(|(nl, r)| std::array::from_fn(|w| nl.newton_factors(w, r)));
    // The accelerations of the body's heave, roll and pitch and of each
    // seat mass: rows of `−M⁻¹ (K, C)` over the state and of the channels'
    // input matrix (the road enters the wheel rows only).
    let rows: Vec<usize> = [HEAVE, ROLL, PITCH].into_iter().chain(DOF..n).collect();
    let acc_rows = DMatrix::<f64>::from_fn(rows.len(), 2 * n, |r, j| a[(n + rows[r], j)]);
    let acc_forces =
        DMatrix::<f64>::from_fn(rows.len(), channels, |r, j| b[(n + rows[r], INPUTS + j)]);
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
    let mut both = DVector::<f64>::zeros(2 * INPUTS);
    let mut f = DVector::<f64>::zeros(channels);
    let mut seen = DVector::<f64>::zeros(OBSERVED);
    let mut y = DVector::<f64>::zeros(OBSERVED);
    for (step, u) in inputs.iter().enumerate() {
        if step > 0 {
            let (u0, u1) = (&inputs[step - 1], u);
            for w in 0..INPUTS {
                both[w] = u0[w];
                both[INPUTS + w] = u1[w];
            }
            next.gemv(1.0, &phi, &x, 0.0);
            next.gemv(1.0, &road, &both, 1.0);
            if let (Some(nl), Some(o), Some(r), Some(factors)) =
                (&nonlinear, &observed, &response, &factors)
            {
                next.gemv(1.0, &f0, &f, 1.0);
                // The forces at the step's end, from the state they give:
                // the fixed point on the observed quantities alone.
                seen.gemv(1.0, o, &next, 0.0);
                let tolerance = 1e-12 * (1.0 + f.amax());
                let mut end: [f64; CHANNELS] = std::array::from_fn(|i| f[i]);
                for _ in 0..ROUNDS {
                    y.copy_from(&seen);
                    y.gemv(1.0, r, &DVector::from_column_slice(&end), 1.0);
                    let (again, g) = nl.forces(y.as_slice(), u1, factors);
                    let mut change = 0.0f64;
                    for i in 0..CHANNELS {
                        let step = (again[i] - end[i]) * g[i];
                        end[i] += step;
                        change = change.max(step.abs());
                    }
                    if change <= tolerance {
                        break;
                    }
                }
                f.copy_from_slice(&end);
                next.gemv(1.0, &f1, &f, 1.0);
            }
            std::mem::swap(&mut x, &mut next);
        } else if let (Some(nl), Some(o)) = (&nonlinear, &observed) {
            y.gemv(1.0, o, &x, 0.0);
            let factors = factors.as_ref().expect("with the forces");
            f.copy_from_slice(&nl.forces(y.as_slice(), u, factors).0);
        }
        accel.gemv(1.0, &acc_rows, &x, 0.0);
        if channels > 0 {
            accel.gemv(1.0, &acc_forces, &f, 1.0);
        }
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
            let deflection = x[WHEEL + w] - u[w];
            t.tire_deflection[w].push(deflection);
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
        let tt = TyresAndTravel::of(t, &at, vehicle, sag);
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
