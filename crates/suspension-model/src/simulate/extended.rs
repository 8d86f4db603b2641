//! The extended metrics' pass: the tyres against their static deflections,
//! the travel from the design position and ISO 2631 comfort at the seats,
//! over the dense 14-state system (any design), for specs that ask for them.
//!
//! It is a pass of its own, beside the paper's metrics, so that a spec
//! without extended metrics takes today's kernels untouched (the same bits),
//! and one with them pays for them only. The definitions are those of
//! [`crate::statics::TyresAndTravel::of`] and [`crate::seats::SeatComfort`]
//! over a trace; a test holds the two within rounding.

// Lane loops (`for l in 0..W`) index several arrays at once on purpose.
#![allow(clippy::needless_range_loop)]

use super::*;
use crate::metrics::Extended;
use crate::statics::DesignPosition;
use crate::vehicle::HEAVE;

/// What the pass needs of each lane's design besides its matrices.
pub(super) struct Setup<const W: usize> {
    /// Each wheel's static tyre deflection: above it the tyre would pull.
    static_deflection: [Lanes<W>; 4],
    /// `kt / static load` of each wheel, for the dynamic load coefficient.
    kt_over_load: [Lanes<W>; 4],
    /// Each wheel's extra static compression under a load, toward bump.
    sag: [Lanes<W>; 4],
    /// The heave, roll and pitch accelerations as rows over `[q; q̇]`:
    /// `−(K, C)` of that row over its mass or inertia.
    rows: [[Lanes<W>; STATES]; 3],
    /// The seats' points `(x, y)` on the body.
    seats: Vec<(f64, f64)>,
}

impl<const W: usize> Setup<W> {
    /// The setup of a batch of `designs` on `vehicle`, whose extra sag is
    /// measured against `reference` (the vehicle as written).
    pub(super) fn new(vehicle: &Vehicle, reference: &Vehicle, designs: &[Suspension]) -> Self {
        let mut s = Setup {
            static_deflection: [[0.0; W]; 4],
            kt_over_load: [[0.0; W]; 4],
            sag: [[0.0; W]; 4],
            rows: [[[0.0; W]; STATES]; 3],
            seats: vehicle.seats.iter().map(|s| (s.x, s.y)).collect(),
        };
        let inertia = [
            vehicle.sprung_mass,
            vehicle.roll_inertia,
            vehicle.pitch_inertia,
        ];
        for lane in 0..W {
            let d = &designs[lane_design(lane, designs.len())];
            let at = DesignPosition::of(vehicle, d);
            let written = DesignPosition::of(reference, d);
            for w in 0..4 {
                s.static_deflection[w][lane] = at.tyre_deflection[w];
                s.kt_over_load[w][lane] = vehicle.tire_stiffness / at.tyre_load[w];
                s.sag[w][lane] = at.compression[w] - written.compression[w];
            }
            let (c, k) = vehicle.damping_stiffness(d);
            for (r, row) in [HEAVE, ROLL, PITCH].into_iter().enumerate() {
                for j in 0..DOF {
                    s.rows[r][j][lane] = -k[(row, j)] / inertia[r];
                    s.rows[r][DOF + j][lane] = -c[(row, j)] / inertia[r];
                }
            }
        }
        s
    }
}

/// One seat's running sums: the acceleration², the weighted acceleration²
/// and ⁴ (trapezoidal), the weighted acceleration's peak², and the filter;
/// the nonlinear kernel keeps the same.
pub(super) struct SeatSums<const W: usize> {
    pub(super) accel2: Lanes<W>,
    pub(super) wk2: Lanes<W>,
    pub(super) wk4: Lanes<W>,
    pub(super) peak2: Lanes<W>,
    pub(super) z: [Lanes<W>; WK_ORDER],
    pub(super) prev: Lanes<W>,
}

impl<const W: usize> SeatSums<W> {
    /// Every sum zero and the filter at rest.
    pub(super) fn zero() -> Self {
        let z = [0.0; W];
        SeatSums {
            accel2: z,
            wk2: z,
            wk4: z,
            peak2: z,
            z: [z; WK_ORDER],
            prev: z,
        }
    }

    /// Adds sample `k` (weight `h` in the trapezoidal rule) of the seat's
    /// vertical acceleration `a`.
    #[inline(always)]
    pub(super) fn add(&mut self, wk: &WkFilter, k: usize, h: f64, a: &Lanes<W>) {
        let y2 = weigh(wk, &mut self.z, (k > 0).then_some(&self.prev), a);
        self.prev = *a;
        for l in 0..W {
            self.accel2[l] += h * (a[l] * a[l]);
            self.wk2[l] += h * y2[l];
            self.wk4[l] += h * (y2[l] * y2[l]);
            self.peak2[l] = self.peak2[l].max(y2[l]);
        }
    }

    /// Lane `l`'s comfort at this seat over `steps` intervals of `dt`, each
    /// figure kept in `e` where it is the worst seat's so far.
    pub(super) fn worst_into(
        &self,
        e: &mut crate::metrics::Extended,
        l: usize,
        steps: f64,
        dt: f64,
    ) {
        let wk = (self.wk2[l] / steps).sqrt();
        let worst = |old: f64, new: f64| if old.is_nan() { new } else { old.max(new) };
        e.seat_accel = worst(e.seat_accel, (self.accel2[l] / steps).sqrt());
        e.seat_wk = worst(e.seat_wk, wk);
        e.seat_vdv = worst(e.seat_vdv, (self.wk4[l] * dt).powf(0.25));
        e.seat_crest_factor = worst(e.seat_crest_factor, self.peak2[l].sqrt() / wk);
    }
}

/// The pass proper over the dense stepper; the values per lane.
#[inline(always)]
pub(super) fn pass<const W: usize>(
    dense: &Dense<W>,
    setup: &Setup<W>,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: &WkFilter,
    dt: f64,
) -> [Extended; W] {
    let n = inputs.len();
    let mut tire2 = [[0.0; W]; 4];
    let mut lifted = [0.0; W];
    let mut bump = [f64::NEG_INFINITY; W];
    let mut rebound = [f64::NEG_INFINITY; W];
    let mut seats: Vec<SeatSums<W>> = setup.seats.iter().map(|_| SeatSums::zero()).collect();
    let mut x = dense.rest();
    for k in 0..n {
        if k > 0 {
            x = dense.advance(&x, &inputs[k - 1], &inputs[k]);
        }
        let u = &inputs[k];
        // The trapezoidal rule: the end points count half.
        let h = if k == 0 || k + 1 == n { 0.5 } else { 1.0 };
        let mut any = [false; W];
        for w in 0..4 {
            for l in 0..W {
                let e = x[WHEEL + w][l] - u[w];
                tire2[w][l] += h * (e * e);
                any[l] |= e > setup.static_deflection[w][l];
                let d = deflection(geo, &x, w, l) + setup.sag[w][l];
                bump[l] = bump[l].max(d);
                rebound[l] = rebound[l].max(-d);
            }
        }
        for l in 0..W {
            if any[l] {
                lifted[l] += 1.0;
            }
        }
        if seats.is_empty() {
            continue;
        }
        let mut acc = [[0.0; W]; 3];
        for r in 0..3 {
            for j in 0..STATES {
                for l in 0..W {
                    acc[r][l] += setup.rows[r][j][l] * x[j][l];
                }
            }
        }
        for (s, &(px, py)) in seats.iter_mut().zip(&setup.seats) {
            let mut a = [0.0; W];
            for l in 0..W {
                a[l] = acc[0][l] - py * acc[1][l] - px * acc[2][l];
            }
            s.add(wk, k, h, &a);
        }
    }
    let steps = (n - 1) as f64;
    std::array::from_fn(|l| {
        let dlc = (0..4)
            .map(|w| setup.kt_over_load[w][l] * (tire2[w][l] / steps).sqrt())
            .fold(0.0, f64::max);
        let mut e = Extended {
            dlc,
            lift_off: lifted[l] / n as f64,
            max_bump_travel: bump[l],
            max_rebound_travel: rebound[l],
            ..Extended::NONE
        };
        for s in &seats {
            s.worst_into(&mut e, l, steps, dt);
        }
        e
    })
}

isa_variants!(pass_avx512, pass_avx2 => pass::<W>
    [const W: usize]
    (dense: &Dense<W>, setup: &Setup<W>, geo: &Geometry, inputs: &[[f64; INPUTS]],
     wk: &WkFilter, dt: f64) -> [Extended; W]);

/// Runs [`pass`] with the instruction set [`isa`] chose (the dense stepper's
/// fused multiply-adds are one instruction there; the results are the same).
pub(super) fn run<const W: usize>(
    dense: &Dense<W>,
    setup: &Setup<W>,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: &WkFilter,
    dt: f64,
) -> [Extended; W] {
    match isa() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `isa` picks AVX-512 only when the processor has AVX-512F and FMA.
        Isa::Avx512 => unsafe { pass_avx512::<W>(dense, setup, geo, inputs, wk, dt) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `isa` picks AVX2 only when the processor has AVX2 and FMA.
        Isa::Avx2 => unsafe { pass_avx2::<W>(dense, setup, geo, inputs, wk, dt) },
        _ => pass::<W>(dense, setup, geo, inputs, wk, dt),
    }
}
