//! Expected values on a stationary random road, without simulating: the
//! car's frequency response to each track, with the rear wheels' delay
//! `(a+b)/v` exact as a phase `e^{−jωτ}`, integrated against the road's PSD.
//!
//! The road is an ISO 8608 class as a random process: each track a one-sided
//! spatial PSD `Gd(n) = Gd(n0)·(n/n0)^−w` on a band of spatial frequencies
//! (cycles/m), 0 outside, the two tracks independent. At speed v the
//! temporal PSD is `S(f) = Gd(f/v)/v` per Hz. An output's response to one
//! track is `A(f) + B(f)·e^{−jωτ}` (front wheel now, rear wheel later), so
//! `E[y²] = Σ_tracks ∫ S·(|A|² + |B|²) df + 2·Re ∫ S·A*B·e^{−jωτ} df`.
//!
//! [`Quadrature`] holds the design-independent part, built once per road and
//! speed: Gauss–Legendre nodes on panels a fixed ratio wide, with the PSD (and
//! the Wk weighting) in the weights, and for the oscillating cross term
//! Filon-type weights (the smooth factor `S·A*B` interpolated on each panel's
//! nodes, its product with `e^{−jωτ}` integrated exactly), so the panels need
//! only resolve the resonances, not the front–rear interference. A
//! left–right symmetric car on independent tracks splits into a 4-DOF
//! heave–pitch and a 3-DOF roll system driven by the tracks' half sum and half
//! difference (each with PSD `S/2`, uncorrelated), which is what
//! [`expected_with`] solves when it applies; [`expected_dense`] solves the
//! 7-DOF system for any car.

// Small dense linear algebra reads best with indices.
#![allow(clippy::needless_range_loop)]

use nalgebra::Complex;

use super::vehicle::{Suspension, Vehicle, DOF, HEAVE, PITCH, ROLL, WHEEL};

mod quadrature;
mod reduced;

pub use quadrature::Quadrature;
use quadrature::{add, add_cross, add_wk, Node};
use reduced::{Reduced, Row};

type C64 = Complex<f64>;

/// How the left and right tracks' heights are related: the coherence
/// `γ(n) = G_LR(n) / G(n)` of the two tracks at spatial frequency n (real, no
/// phase), a spec's one-key mapping.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Coherence {
    /// `γ(n) = exp(−ρ·n·B)` with B the track width `c + d`: long waves common
    /// to both tracks, short ones independent; the value is ρ (≥ 0; 0 makes the
    /// tracks identical).
    Exponential(f64),
}

impl Coherence {
    /// `γ(n)` for a track width `b` m.
    pub fn at(&self, n: f64, b: f64) -> f64 {
        match *self {
            Coherence::Exponential(rho) => (-rho * n * b).exp(),
        }
    }
}

/// A stationary road: the class's `Gd(n0)` (m³), the band (cycles/m), the
/// waviness and how the tracks cohere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationaryRoad {
    /// `Gd(n0)` in m³ at `n0 = 0.1` cycles/m.
    pub gd0: f64,
    /// `[n1, n2]` in cycles/m.
    pub band: [f64; 2],
    /// The PSD's exponent `w` (2 for ISO 8608).
    pub waviness: f64,
    /// The tracks' coherence; `None`: independent.
    pub coherence: Option<Coherence>,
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
    /// Standard deviation of each wheel's tyre deflection `x_w − x_r`, m.
    pub sigma_tire: [f64; 4],
    /// Standard deviation of roll θx, rad.
    pub sigma_roll: f64,
    /// Standard deviation of pitch θy, rad.
    pub sigma_pitch: f64,
    /// Each seat's (in `vehicle.seats`' order) RMS vertical acceleration and
    /// its Wk-weighted RMS, m/s², from the seat point's spectrum; NaN past
    /// the vehicle's seats.
    pub seats: [[f64; 2]; crate::seats::MAX_SEATS],
}

impl Expected {
    /// The largest RMS and Wk-weighted RMS acceleration over the seats (NaN
    /// without seats).
    pub fn worst_seat(&self) -> [f64; 2] {
        let mut w = [f64::NAN; 2];
        for s in self.seats.iter().take_while(|s| !s[0].is_nan()) {
            for k in 0..2 {
                w[k] = if w[k].is_nan() { s[k] } else { w[k].max(s[k]) };
            }
        }
        w
    }
}

/// The displacement row of a seat point `(x, y)` on the body: `x_c − y·θx − x·θy`.
fn seat_row(x: f64, y: f64) -> [f64; DOF] {
    let mut r = unit(HEAVE);
    r[ROLL] = -y;
    r[PITCH] = -x;
    r
}

impl Expected {
    /// The metrics the optimiser and the results files see: the RMS values
    /// as they are, each peak estimated as `peak_factor` standard deviations
    /// (the largest wheel's for the travel).
    pub fn metrics(&self, peak_factor: f64) -> super::Metrics {
        super::Metrics {
            j1: self.j1,
            j2: self.j2,
            j3: self.j3,
            rms_suspension_travel: self.rms_suspension_travel,
            wk_accel: self.wk_accel,
            max_suspension_travel: peak_factor
                * self.sigma_travel.iter().copied().fold(0.0, f64::max),
            max_roll: peak_factor * self.sigma_roll,
            max_pitch: peak_factor * self.sigma_pitch,
            extended: crate::Extended::NONE,
            finite: [self.j1, self.j2, self.j3].iter().all(|x| x.is_finite()),
        }
        .or_nan_if_diverged()
    }
}

/// A stationary road set ready to evaluate designs on: its name, the peak
/// factor and the quadrature for the vehicle's speed.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The road set's name.
    pub name: String,
    /// Peaks are this many standard deviations.
    pub peak_factor: f64,
    /// Nodes and weights for the vehicle's speed.
    pub quadrature: Quadrature,
}

impl Prepared {
    /// Prepares `road` for `vehicle`.
    pub fn new(name: &str, road: StationaryRoad, peak_factor: f64, vehicle: &Vehicle) -> Prepared {
        Prepared {
            name: name.to_string(),
            peak_factor,
            quadrature: Quadrature::new(vehicle, &road),
        }
    }

    /// A design's metrics on this road.
    pub fn metrics(&self, vehicle: &Vehicle, design: &Suspension) -> super::Metrics {
        self.expected(vehicle, design).metrics(self.peak_factor)
    }

    /// A design's metrics on this road with the tyres' and the travel's
    /// extended metrics (a Gaussian response's: the expected DLC, the
    /// probability that some tyre is above its static deflection, the peaks
    /// as `peak_factor` standard deviations from the design position, a
    /// load's extra sag, against `reference`, toward bump; the seats' RMS
    /// and Wk-weighted RMS from their spectra). A Gaussian response has no
    /// VDV or crest factor of its own: those two are NaN.
    pub fn metrics_extended(
        &self,
        vehicle: &Vehicle,
        reference: &Vehicle,
        design: &Suspension,
    ) -> super::Metrics {
        let e = self.expected(vehicle, design);
        let mut m = e.metrics(self.peak_factor);
        if m.finite {
            let at = crate::statics::DesignPosition::of(vehicle, design);
            let written = crate::statics::DesignPosition::of(reference, design);
            let sag = std::array::from_fn(|w| at.compression[w] - written.compression[w]);
            let t = crate::statics::TyresAndTravel::expected(
                &e,
                &at,
                vehicle.tire_stiffness,
                self.peak_factor,
                sag,
            );
            m.extended = crate::Extended {
                dlc: t.dlc,
                lift_off: t.lift_off,
                max_bump_travel: t.max_bump_travel,
                max_rebound_travel: t.max_rebound_travel,
                seat_accel: e.worst_seat()[0],
                seat_wk: e.worst_seat()[1],
                ..crate::Extended::NONE
            };
        }
        m
    }

    /// A design's expected values and standard deviations on this road.
    pub fn expected(&self, vehicle: &Vehicle, design: &Suspension) -> Expected {
        expected_with(&self.quadrature, vehicle, design)
    }
}

/// True when the left–right split is exact: the body's centre of gravity on
/// the centre line and each axle's two wheels alike.
pub fn splits(vehicle: &Vehicle, design: &Suspension) -> bool {
    vehicle.c == vehicle.d
        && design.stiffness[0] == design.stiffness[1]
        && design.stiffness[2] == design.stiffness[3]
        && design.damping[0] == design.damping[1]
        && design.damping[2] == design.damping[3]
}

/// The expected metrics of `design` on `road`, at the vehicle's speed.
pub fn expected(vehicle: &Vehicle, design: &Suspension, road: &StationaryRoad) -> Expected {
    expected_with(&Quadrature::new(vehicle, road), vehicle, design)
}

/// The expected metrics of `design` on a prepared quadrature: the 4 + 3 DOF
/// split when [`splits`] holds, the 7-DOF system otherwise.
pub fn expected_with(quad: &Quadrature, vehicle: &Vehicle, design: &Suspension) -> Expected {
    if splits(vehicle, design) {
        expected_split(quad, vehicle, design)
    } else {
        expected_dense(quad, vehicle, design)
    }
}

/// A unit vector of the seven displacements.
fn unit(i: usize) -> [f64; DOF] {
    std::array::from_fn(|p| if p == i { 1.0 } else { 0.0 })
}

/// Wheel `a` and wheel `b` (0-based) with signs `sa`, `sb`.
fn pair(a: usize, sa: f64, b: usize, sb: f64) -> [f64; DOF] {
    let mut t = [0.0; DOF];
    t[WHEEL + a] = sa;
    t[WHEEL + b] = sb;
    t
}

/// Wheel `w`'s suspension travel as a row of the seven displacements.
fn travel_row(vehicle: &Vehicle, w: usize) -> [f64; DOF] {
    let g = vehicle.deflection_row(w);
    std::array::from_fn(|p| g[p])
}

/// The left–right split: heave–pitch (`x_c`, `θy`, front and rear wheel pair)
/// driven by the tracks' half sum, roll (`θx`, front and rear wheel
/// difference) by their half difference. Right-hand sides: front, rear.
fn expected_split(quad: &Quadrature, vehicle: &Vehicle, design: &Suspension) -> Expected {
    debug_assert!(quad.speed == vehicle.speed && quad.tau == vehicle.wheelbase() / vehicle.speed);
    // Wheels 1 FL, 2 FR, 3 RR, 4 RL.
    let sym: Reduced<2, 2, 2> = Reduced::new(
        vehicle,
        design,
        [unit(HEAVE), unit(PITCH)],
        [pair(0, 1.0, 1, 1.0), pair(2, 1.0, 3, 1.0)],
        [[1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 1.0]],
    );
    let anti: Reduced<1, 2, 2> = Reduced::new(
        vehicle,
        design,
        [unit(ROLL)],
        [pair(0, 1.0, 1, -1.0), pair(2, -1.0, 3, 1.0)],
        [[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 1.0]],
    );
    // Wheels 1 and 4 stand for their axles (their mirror images alike).
    let sym_rows = [
        sym.row(&unit(PITCH), None),
        sym.row(&unit(WHEEL), Some(0)),
        sym.row(&unit(WHEEL + 3), Some(3)),
        sym.row(&travel_row(vehicle, 0), None),
        sym.row(&travel_row(vehicle, 3), None),
    ];
    let anti_rows = [
        anti.row(&unit(ROLL), None),
        anti.row(&unit(WHEEL), Some(0)),
        anti.row(&unit(WHEEL + 3), Some(3)),
        anti.row(&travel_row(vehicle, 0), None),
        anti.row(&travel_row(vehicle, 3), None),
    ];
    let heave = sym.row(&unit(HEAVE), None);
    // A seat at (x, y): its heave-and-pitch part `x_c − x·θy` moves with the
    // half sum, its roll part `−y·θx` with the half difference.
    let seat_rows: Vec<_> = vehicle
        .seats
        .iter()
        .map(|st| {
            let mut sym_part = seat_row(st.x, 0.0);
            sym_part[ROLL] = 0.0;
            let mut anti_part = [0.0; DOF];
            anti_part[ROLL] = -st.y;
            (sym.row(&sym_part, None), anti.row(&anti_part, None))
        })
        .collect();
    // Per seat: [accel, wk] of each half.
    let mut seat_sums = vec![[[0.0; 2]; 2]; seat_rows.len()];
    // [accel, wk, pitch, tire 1, tire 4, travel 1, travel 4]; [roll, tire 1, tire 4, travel 1, travel 4].
    let mut s = [0.0; 7];
    let mut a = [0.0; 5];
    for n in &quad.nodes {
        let w = 2.0 * std::f64::consts::PI * n.f;
        // With coherence γ the half sum carries (1 + γ)·S/2, the half difference (1 − γ)·S/2.
        let (ks, ka) = (1.0 + n.gamma, 1.0 - n.gamma);
        let p = sym.respond(w);
        let acc = |r| sym.output(&heave, &p, r) * (w * w);
        let (a0, a1) = (acc(0), acc(1));
        add(&mut s[0], n, ks, a0, a1);
        add_wk(&mut s[1], n, ks, a0, a1);
        for (k, row) in sym_rows.iter().enumerate() {
            add(
                &mut s[2 + k],
                n,
                ks,
                sym.output(row, &p, 0),
                sym.output(row, &p, 1),
            );
        }
        for ((row, _), sums) in seat_rows.iter().zip(seat_sums.iter_mut()) {
            let (a0, a1) = (
                sym.output(row, &p, 0) * (w * w),
                sym.output(row, &p, 1) * (w * w),
            );
            add(&mut sums[0][0], n, ks, a0, a1);
            add_wk(&mut sums[0][1], n, ks, a0, a1);
        }
        if ka == 0.0 {
            continue;
        }
        let q = anti.respond(w);
        for ((_, row), sums) in seat_rows.iter().zip(seat_sums.iter_mut()) {
            let (a0, a1) = (
                anti.output(row, &q, 0) * (w * w),
                anti.output(row, &q, 1) * (w * w),
            );
            add(&mut sums[1][0], n, ka, a0, a1);
            add_wk(&mut sums[1][1], n, ka, a0, a1);
        }
        for (k, row) in anti_rows.iter().enumerate() {
            add(
                &mut a[k],
                n,
                ka,
                anti.output(row, &q, 0),
                anti.output(row, &q, 1),
            );
        }
    }
    // Half sum and half difference each carry half a track's PSD (times 1 ± γ).
    let (s, a) = (s.map(|v| 0.5 * v), a.map(|v| 0.5 * v));
    let travel_front = s[5] + a[3];
    let travel_rear = s[6] + a[4];
    let tire = 2.0 * (s[3] + a[1] + s[4] + a[2]);
    Expected {
        j1: s[0].sqrt(),
        j2: tire.sqrt(),
        j3: (s[2] + a[0]).sqrt(),
        rms_suspension_travel: (2.0 * (travel_front + travel_rear)).sqrt(),
        wk_accel: s[1].sqrt(),
        sigma_travel: [
            travel_front.sqrt(),
            travel_front.sqrt(),
            travel_rear.sqrt(),
            travel_rear.sqrt(),
        ],
        sigma_tire: {
            let (front, rear) = ((s[3] + a[1]).sqrt(), (s[4] + a[2]).sqrt());
            [front, front, rear, rear]
        },
        sigma_roll: a[0].sqrt(),
        sigma_pitch: s[2].sqrt(),
        seats: seats_of(seat_sums.iter().map(|h| {
            // The halves carry half a track's PSD each, as above.
            [0.5 * (h[0][0] + h[1][0]), 0.5 * (h[0][1] + h[1][1])]
        })),
    }
}

/// The seats' `[accel, wk]` RMS from their mean squares.
fn seats_of(mean_squares: impl Iterator<Item = [f64; 2]>) -> [[f64; 2]; crate::seats::MAX_SEATS] {
    let mut out = [[f64::NAN; 2]; crate::seats::MAX_SEATS];
    for (o, m) in out.iter_mut().zip(mean_squares) {
        *o = m.map(f64::sqrt);
    }
    out
}

/// The 7-DOF system for any car: a unit height under each wheel as the four
/// right-hand sides, each track's front and rear wheel combined.
pub fn expected_dense(quad: &Quadrature, vehicle: &Vehicle, design: &Suspension) -> Expected {
    debug_assert!(quad.speed == vehicle.speed && quad.tau == vehicle.wheelbase() / vehicle.speed);
    let car: Reduced<3, 4, 4> = Reduced::new(
        vehicle,
        design,
        [unit(HEAVE), unit(ROLL), unit(PITCH)],
        std::array::from_fn(|w| unit(WHEEL + w)),
        std::array::from_fn(|r| std::array::from_fn(|w| if w == r { 1.0 } else { 0.0 })),
    );
    let heave = car.row(&unit(HEAVE), None);
    // [tire 1–4, travel 1–4, roll, pitch]
    let rows: [Row<3, 4>; 10] = std::array::from_fn(|k| match k {
        0..=3 => car.row(&unit(WHEEL + k), Some(k)),
        4..=7 => car.row(&travel_row(vehicle, k - 4), None),
        8 => car.row(&unit(ROLL), None),
        _ => car.row(&unit(PITCH), None),
    });
    let seat_rows: Vec<_> = vehicle
        .seats
        .iter()
        .map(|st| car.row(&seat_row(st.x, st.y), None))
        .collect();
    let mut seat_sums = vec![[0.0; 2]; seat_rows.len()];
    // [accel, wk, tire 1–4, travel 1–4, roll, pitch]
    let mut acc = [0.0; 12];
    for n in &quad.nodes {
        let w = 2.0 * std::f64::consts::PI * n.f;
        let p = car.respond(w);
        // Each output's (front, rear) responses to the left track (wheel 1 now,
        // wheel 4 later) and to the right (wheel 2 now, wheel 3 later).
        let tracks = |out: &dyn Fn(usize) -> C64| [(out(0), out(3)), (out(1), out(2))];
        let [left, right] = tracks(&|r| car.output(&heave, &p, r) * (w * w));
        for (a0, a1) in [left, right] {
            add(&mut acc[0], n, 1.0, a0, a1);
            add_wk(&mut acc[1], n, 1.0, a0, a1);
        }
        if n.gamma != 0.0 {
            add_cross(&mut acc[0], n, false, left, right);
            add_cross(&mut acc[1], n, true, left, right);
        }
        for (k, row) in rows.iter().enumerate() {
            let [left, right] = tracks(&|r| car.output(row, &p, r));
            for (a0, a1) in [left, right] {
                add(&mut acc[2 + k], n, 1.0, a0, a1);
            }
            if n.gamma != 0.0 {
                add_cross(&mut acc[2 + k], n, false, left, right);
            }
        }
        for (row, sums) in seat_rows.iter().zip(seat_sums.iter_mut()) {
            let [left, right] = tracks(&|r| car.output(row, &p, r) * (w * w));
            for (a0, a1) in [left, right] {
                add(&mut sums[0], n, 1.0, a0, a1);
                add_wk(&mut sums[1], n, 1.0, a0, a1);
            }
            if n.gamma != 0.0 {
                add_cross(&mut sums[0], n, false, left, right);
                add_cross(&mut sums[1], n, true, left, right);
            }
        }
    }
    Expected {
        j1: acc[0].sqrt(),
        j2: acc[2..6].iter().sum::<f64>().sqrt(),
        j3: (acc[10] + acc[11]).sqrt(),
        rms_suspension_travel: acc[6..10].iter().sum::<f64>().sqrt(),
        wk_accel: acc[1].sqrt(),
        sigma_travel: std::array::from_fn(|w| acc[6 + w].sqrt()),
        sigma_tire: std::array::from_fn(|w| acc[2 + w].sqrt()),
        sigma_roll: acc[10].sqrt(),
        sigma_pitch: acc[11].sqrt(),
        seats: seats_of(seat_sums.into_iter()),
    }
}

/// A design's gains per unit road height at one frequency, each the square
/// root of the output's PSD over one track's PSD (the two tracks independent,
/// the rear wheels' delay included): what multiplies the road's spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Body acceleration, (m/s²)/m.
    pub accel: f64,
    /// Tire deflection summed over the wheels as J2 sums it, m/m.
    pub tire: f64,
    /// Suspension travel summed like J2, m/m.
    pub travel: f64,
    /// Pitch, rad/m.
    pub pitch: f64,
    /// Roll, rad/m.
    pub roll: f64,
}

/// The gains of `design` at `f` Hz (the 7-DOF system, any car).
pub fn gains(vehicle: &Vehicle, design: &Suspension, f: f64) -> Gains {
    // One node of unit weight and no cross term gives Σ_tracks(|A|² + |B|²);
    // the cross term is added with the delay's exact phase.
    let tau = vehicle.wheelbase() / vehicle.speed;
    let w = 2.0 * std::f64::consts::PI * f;
    let delay = C64::from_polar(1.0, -w * tau);
    let node = Node {
        f,
        smooth: 1.0,
        smooth_wk: 1.0,
        cross: delay,
        cross_wk: delay,
        gamma: 0.0,
    };
    let quad = Quadrature {
        nodes: vec![node],
        speed: vehicle.speed,
        tau,
    };
    let e = expected_dense(&quad, vehicle, design);
    Gains {
        accel: e.j1,
        tire: e.j2,
        travel: e.rms_suspension_travel,
        pitch: e.sigma_pitch,
        roll: e.sigma_roll,
    }
}

#[cfg(test)]
mod tests;
