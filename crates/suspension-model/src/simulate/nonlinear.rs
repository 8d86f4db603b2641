//! The nonlinear kernel: a batch of designs on a car with nonlinear elements
//! (a damper's bump/rebound split or digressive curve, bump and rebound
//! stops, one-sided tyres) and no seat mass, one design per SIMD lane.
//!
//! It is the general path's time loop ([`general`]) in the kernels' form:
//! the exact first-order hold of the linear car at the design's mean
//! damping, with the nonlinear forces as eight piecewise-linear input
//! channels, each step's end forces found by the same fixed point from the
//! state they give (1e-12 of the force scale, at most 12 rounds). Each lane
//! iterates until its own forces have converged and keeps them while the
//! others go on, so a design takes the same rounds, and gives the same bits,
//! in any lane, batch, instruction set or thread. The metrics are summed
//! on the fly by the general path's definitions, which it is tested against.

// Lane loops (`for l in 0..W`) index several arrays at once on purpose.
#![allow(clippy::needless_range_loop)]

use super::extended::SeatSums;
use super::general::{seated_matrices, system, Nonlinear, CHANNELS, OBSERVED};
use super::*;
use crate::discrete::first_order_hold;
use crate::metrics::Extended;
use crate::statics::DesignPosition;
use crate::vehicle::{Contact, HEAVE};

/// What every lane shares: the car's geometry and its nonlinear elements'
/// parameters (the design-dependent ones are the batch's lanes).
pub(super) struct Params {
    /// Each wheel's compression row over the displacements.
    rows: [[f64; DOF]; 4],
    /// The digressive curve: the knee velocities and the slopes above them,
    /// `[bump knee, rebound knee, bump slope, rebound slope]`.
    knee: Option<[f64; 4]>,
    /// Bump stops: clearance and stiffness.
    stops: Option<(f64, f64)>,
    /// Rebound stops: clearance and stiffness.
    rebound_stops: Option<(f64, f64)>,
    /// True for one-sided tyres.
    one_sided: bool,
    /// The tyres' stiffness, N/m.
    kt: f64,
    /// The seats' points `(x, y)` on the body.
    seats: Vec<(f64, f64)>,
}

impl Params {
    /// The shared parameters of `vehicle`.
    pub(super) fn new(vehicle: &Vehicle) -> Params {
        let d = &vehicle.dampers;
        Params {
            rows: std::array::from_fn(|w| {
                let g = vehicle.deflection_row(w);
                std::array::from_fn(|j| g[j])
            }),
            knee: match (d.knee, d.high_speed_ratio) {
                (Some(k), Some(h)) => Some([k.bump(), k.rebound(), h.bump(), h.rebound()]),
                _ => None,
            },
            stops: vehicle.bump_stops.map(|b| (b.clearance, b.stiffness)),
            rebound_stops: vehicle.rebound_stops.map(|b| (b.clearance, b.stiffness)),
            one_sided: vehicle.tyres.contact == Contact::OneSided,
            kt: vehicle.tire_stiffness,
            seats: vehicle.seats.iter().map(|s| (s.x, s.y)).collect(),
        }
    }
}

/// A batch's discrete system and its lanes' force coefficients, laid out
/// state-major like [`Dense`] (`phi[i][j][lane]`).
#[repr(C, align(64))]
pub(super) struct Batch<const W: usize> {
    phi: [[Lanes<W>; STATES]; STATES],
    g0: [[Lanes<W>; INPUTS]; STATES],
    g1: [[Lanes<W>; INPUTS]; STATES],
    /// The force channels' weights at a step's start and at its end.
    f0: [[Lanes<W>; CHANNELS]; STATES],
    f1: [[Lanes<W>; CHANNELS]; STATES],
    /// How the end forces move the observed quantities: `O·F1`.
    response: [[Lanes<W>; CHANNELS]; OBSERVED],
    /// The heave, roll and pitch accelerations: rows over the state and
    /// over the channels.
    acc: [[Lanes<W>; STATES]; 3],
    acc_forces: [[Lanes<W>; CHANNELS]; 3],
    /// Each wheel's mean damping, and its bump and rebound coefficients.
    damping: [Lanes<W>; 4],
    bump: [Lanes<W>; 4],
    rebound: [Lanes<W>; 4],
    /// Each damper channel's Newton factor in bump and in rebound, below
    /// the knee, then above it; and each tyre's while it is off the road.
    factor: [[Lanes<W>; 4]; 4],
    tyre_factor: [Lanes<W>; 4],
    /// Each tyre's static load (and the reciprocal), its static deflection
    /// and a load's extra sag toward bump.
    load: [Lanes<W>; 4],
    static_deflection: [Lanes<W>; 4],
    sag: [Lanes<W>; 4],
}

impl<const W: usize> Batch<W> {
    /// The batch of `designs` on `vehicle` at `dt`; `reference` is the
    /// vehicle as written, against whose design position a load's sag counts.
    pub(super) fn new(
        vehicle: &Vehicle,
        reference: &Vehicle,
        designs: &[Suspension],
        dt: f64,
    ) -> Box<Self> {
        let z = [0.0; W];
        let mut b = Box::new(Batch {
            phi: [[z; STATES]; STATES],
            g0: [[z; INPUTS]; STATES],
            g1: [[z; INPUTS]; STATES],
            f0: [[z; CHANNELS]; STATES],
            f1: [[z; CHANNELS]; STATES],
            response: [[z; CHANNELS]; OBSERVED],
            acc: [[z; STATES]; 3],
            acc_forces: [[z; CHANNELS]; 3],
            damping: [z; 4],
            bump: [z; 4],
            rebound: [z; 4],
            factor: [[z; 4]; 4],
            tyre_factor: [z; 4],
            load: [z; 4],
            static_deflection: [z; 4],
            sag: [z; 4],
        });
        for lane in 0..W {
            let design = &designs[lane_design(lane, designs.len())];
            let nl = Nonlinear::of(vehicle, design);
            let matrices = seated_matrices(vehicle, design);
            let (a, bm) = system(vehicle, &matrices, Some(&nl));
            let (phi, g0, g1) = first_order_hold(&a, &bm, dt);
            let observed = nl.observed(DOF);
            let response = &observed * g1.columns(INPUTS, CHANNELS);
            for i in 0..STATES {
                for j in 0..STATES {
                    b.phi[i][j][lane] = phi[(i, j)];
                }
                for j in 0..INPUTS {
                    b.g0[i][j][lane] = g0[(i, j)];
                    b.g1[i][j][lane] = g1[(i, j)];
                }
                for j in 0..CHANNELS {
                    b.f0[i][j][lane] = g0[(i, INPUTS + j)];
                    b.f1[i][j][lane] = g1[(i, INPUTS + j)];
                }
            }
            for i in 0..OBSERVED {
                for j in 0..CHANNELS {
                    b.response[i][j][lane] = response[(i, j)];
                }
            }
            for (r, row) in [HEAVE, ROLL, PITCH].into_iter().enumerate() {
                for j in 0..STATES {
                    b.acc[r][j][lane] = a[(DOF + row, j)];
                }
                for j in 0..CHANNELS {
                    b.acc_forces[r][j][lane] = bm[(DOF + row, INPUTS + j)];
                }
            }
            let at = DesignPosition::of(vehicle, design);
            let written = DesignPosition::of(reference, design);
            for w in 0..4 {
                b.damping[w][lane] = nl.damping[w];
                b.bump[w][lane] = nl.damping[w] * nl.split[w].0;
                b.rebound[w][lane] = nl.damping[w] * nl.split[w].1;
                let factors = nl.newton_factors(w, &response);
                for (r, v) in factors.dampers.iter().enumerate() {
                    b.factor[r][w][lane] = *v;
                }
                b.tyre_factor[w][lane] = factors.tyre;
                b.load[w][lane] = at.tyre_load[w];
                b.static_deflection[w][lane] = at.tyre_deflection[w];
                b.sag[w][lane] = at.compression[w] - written.compression[w];
            }
        }
        b
    }
}

/// The channels' forces of every lane from the observed quantities `y`
/// (compressions, rates, wheels) and the road heights `u`, as
/// [`Nonlinear`]'s, into `f`; and each channel's Newton factor into `g`
/// ([`general::newton_factor`], the batch's for the regime each lane is in).
/// Written as selects and comparisons, so that every line is one vector
/// instruction per lane group.
#[inline(always)]
fn forces<const W: usize>(
    b: &Batch<W>,
    p: &Params,
    y: &[Lanes<W>; OBSERVED],
    u: &[f64; INPUTS],
    f: &mut [Lanes<W>; CHANNELS],
    g: &mut [Lanes<W>; CHANNELS],
) {
    for w in 0..4 {
        let (delta, rate) = (&y[w], &y[4 + w]);
        let mut along = [0.0; W];
        match p.knee {
            Some([vb, vr, hb, hr]) => {
                for l in 0..W {
                    let r = rate[l];
                    let bump = r > 0.0;
                    let coefficient = if bump { b.bump[w][l] } else { b.rebound[w][l] };
                    let v_k = if bump { vb } else { vr };
                    let h = if bump { hb } else { hr };
                    let a = r.abs();
                    let below = a <= v_k;
                    let mag = if below { a } else { v_k + h * (a - v_k) };
                    let signed = if bump { mag } else { -mag };
                    along[l] = coefficient * signed - b.damping[w][l] * r;
                    let in_bump = if below {
                        b.factor[0][w][l]
                    } else {
                        b.factor[2][w][l]
                    };
                    let in_rebound = if below {
                        b.factor[1][w][l]
                    } else {
                        b.factor[3][w][l]
                    };
                    g[w][l] = if bump { in_bump } else { in_rebound };
                }
            }
            None => {
                for l in 0..W {
                    let r = rate[l];
                    let bump = r > 0.0;
                    let coefficient = if bump { b.bump[w][l] } else { b.rebound[w][l] };
                    along[l] = coefficient * r - b.damping[w][l] * r;
                    g[w][l] = if bump {
                        b.factor[0][w][l]
                    } else {
                        b.factor[1][w][l]
                    };
                }
            }
        }
        if let Some((clearance, k)) = p.stops {
            for l in 0..W {
                let over = delta[l] - clearance;
                along[l] += k * if over > 0.0 { over } else { 0.0 };
            }
        }
        if let Some((clearance, k)) = p.rebound_stops {
            for l in 0..W {
                let over = -delta[l] - clearance;
                along[l] -= k * if over > 0.0 { over } else { 0.0 };
            }
        }
        for l in 0..W {
            f[w][l] = -along[l];
        }
        if p.one_sided {
            for l in 0..W {
                let lifting = -b.load[w][l] - p.kt * (u[w] - y[8 + w][l]);
                let off = lifting > 0.0;
                f[4 + w][l] = if off { lifting } else { 0.0 };
                g[4 + w][l] = if off { b.tyre_factor[w][l] } else { 1.0 };
            }
        }
    }
}

/// The observed quantities of a state: each wheel's compression, its rate
/// and the wheel's displacement.
#[inline(always)]
fn observe<const W: usize>(p: &Params, x: &[Lanes<W>; STATES]) -> [Lanes<W>; OBSERVED] {
    let mut y = [[0.0; W]; OBSERVED];
    for w in 0..4 {
        for j in 0..DOF {
            let g = p.rows[w][j];
            if g != 0.0 {
                for l in 0..W {
                    y[w][l] = g.mul_add(x[j][l], y[w][l]);
                    y[4 + w][l] = g.mul_add(x[DOF + j][l], y[4 + w][l]);
                }
            }
        }
        y[8 + w] = x[WHEEL + w];
    }
    y
}

/// `next += m·v` for a channels' matrix `m`, over the channels `from..to`
/// (the others' forces are zero in every lane, and a zero adds nothing).
#[inline(always)]
fn add_product<const W: usize, const N: usize>(
    m: &[[Lanes<W>; CHANNELS]; N],
    v: &[Lanes<W>; CHANNELS],
    next: &mut [Lanes<W>; N],
    to: usize,
) {
    for j in 0..to {
        for i in 0..N {
            for l in 0..W {
                next[i][l] = m[i][j][l].mul_add(v[j][l], next[i][l]);
            }
        }
    }
}

/// The channels a batch's forces use now: the dampers and stops always, the
/// tyres' too where some lane's tyre is off the road (their forces are zero
/// in every lane otherwise).
#[inline(always)]
fn active<const W: usize>(p: &Params, f: &[Lanes<W>; CHANNELS]) -> usize {
    if !p.one_sided {
        return 4;
    }
    let mut any = false;
    for i in 4..CHANNELS {
        for l in 0..W {
            any |= f[i][l] != 0.0;
        }
    }
    if !any {
        4
    } else {
        CHANNELS
    }
}

/// `y += R·f` over the rows the forces read: the rates always, the
/// compressions where there are stops, the wheels where tyres are one-sided.
#[inline(always)]
fn respond<const W: usize>(
    b: &Batch<W>,
    p: &Params,
    f: &[Lanes<W>; CHANNELS],
    y: &mut [Lanes<W>; OBSERVED],
    to: usize,
) {
    let stops = p.stops.is_some() || p.rebound_stops.is_some();
    for j in 0..to {
        for i in 0..OBSERVED {
            let needed = match i {
                0..=3 => stops,
                4..=7 => true,
                _ => p.one_sided,
            };
            if needed {
                for l in 0..W {
                    y[i][l] = b.response[i][j][l].mul_add(f[j][l], y[i][l]);
                }
            }
        }
    }
}

/// The end forces of a step whose state before them is `next`: the fixed
/// point `f = F(O·next + R f)` by Newton rounds per channel from the last
/// sample's forces, in place in `f`; each lane stops once a round changes
/// none of its forces by more than 1e-12 of `1 + max|f|` at the step's
/// start, as on the general path.
#[inline(always)]
fn end_forces<const W: usize>(
    b: &Batch<W>,
    p: &Params,
    next: &[Lanes<W>; STATES],
    f: &mut [Lanes<W>; CHANNELS],
    u: &[f64; INPUTS],
) {
    let seen = observe(p, next);
    let mut tolerance = [0.0f64; W];
    for i in 0..CHANNELS {
        for l in 0..W {
            let a = f[i][l].abs();
            tolerance[l] = if a > tolerance[l] { a } else { tolerance[l] };
        }
    }
    for l in 0..W {
        tolerance[l] = 1e-12 * (1.0 + tolerance[l]);
    }
    // 1.0 where a lane is still iterating, 0.0 once it has converged.
    let mut going = [1.0f64; W];
    let mut again = [[0.0; W]; CHANNELS];
    let mut factor = [[1.0; W]; CHANNELS];
    for _ in 0..general::ROUNDS {
        let mut y = seen;
        respond(b, p, f, &mut y, active(p, f));
        forces(b, p, &y, u, &mut again, &mut factor);
        let mut change = [0.0f64; W];
        for i in 0..CHANNELS {
            for l in 0..W {
                let step = (again[i][l] - f[i][l]) * factor[i][l];
                let a = step.abs();
                change[l] = if a > change[l] { a } else { change[l] };
                f[i][l] = if going[l] != 0.0 {
                    f[i][l] + step
                } else {
                    f[i][l]
                };
            }
        }
        let mut left = false;
        for l in 0..W {
            going[l] = if change[l] <= tolerance[l] {
                0.0
            } else {
                going[l]
            };
            left |= going[l] != 0.0;
        }
        if !left {
            break;
        }
    }
}

/// The time loop over a batch: each lane's metrics, the extended ones
/// where `extended` (the Wk-weighted RMS where `wk` is given).
#[inline(always)]
pub(super) fn pass<const W: usize>(
    b: &Batch<W>,
    p: &Params,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    extended: Option<&WkFilter>,
    dt: f64,
) -> [Metrics; W] {
    let n = inputs.len();
    let z = [0.0; W];
    let (mut accel2, mut tire2, mut angle2, mut travel2, mut wk2) = (z, z, z, z, z);
    let (mut max_travel, mut max_roll, mut max_pitch) = (z, z, z);
    let mut filter = [z; WK_ORDER];
    let mut accel_prev = z;
    // The extended metrics: each tyre's squared force (or deflection), the
    // samples with a wheel off the road, the peak bump and rebound.
    let mut tyre2 = [z; 4];
    let mut lifted = z;
    let (mut bump, mut rebound) = (z, z);
    let mut seats: Vec<SeatSums<W>> = match extended {
        Some(_) => p.seats.iter().map(|_| SeatSums::zero()).collect(),
        None => Vec::new(),
    };
    let mut x = [z; STATES];
    let mut f = [z; CHANNELS];
    forces(
        b,
        p,
        &observe(p, &x),
        &inputs[0],
        &mut f,
        &mut [z; CHANNELS],
    );
    for k in 0..n {
        let u = &inputs[k];
        if k > 0 {
            let mut next =
                recurrence::<W, false, STATES, INPUTS>(&b.phi, &b.g0, &b.g1, &x, &inputs[k - 1], u);
            add_product(&b.f0, &f, &mut next, active(p, &f));
            end_forces(b, p, &next, &mut f, u);
            add_product(&b.f1, &f, &mut next, active(p, &f));
            x = next;
        }
        // The trapezoidal rule: the end points count half.
        let h = if k == 0 || k + 1 == n { 0.5 } else { 1.0 };
        let mut acc = [z; 3];
        for r in 0..3 {
            for j in 0..STATES {
                for l in 0..W {
                    acc[r][l] = b.acc[r][j][l].mul_add(x[j][l], acc[r][l]);
                }
            }
            for j in 0..CHANNELS {
                for l in 0..W {
                    acc[r][l] = b.acc_forces[r][j][l].mul_add(f[j][l], acc[r][l]);
                }
            }
        }
        let y = observe(p, &x);
        for l in 0..W {
            accel2[l] += h * (acc[0][l] * acc[0][l]);
            let (roll, pitch) = (x[ROLL][l], x[PITCH][l]);
            angle2[l] += h * (roll * roll + pitch * pitch);
            max_roll[l] = max_roll[l].max(roll.abs());
            max_pitch[l] = max_pitch[l].max(pitch.abs());
        }
        let mut any = [false; W];
        for w in 0..4 {
            for l in 0..W {
                let e = x[WHEEL + w][l] - u[w];
                tire2[l] += h * (e * e);
                let d = y[w][l];
                travel2[l] += h * (d * d);
                max_travel[l] = max_travel[l].max(d.abs());
            }
            if extended.is_some() {
                for l in 0..W {
                    let e = x[WHEEL + w][l] - u[w];
                    let force = if p.one_sided {
                        (-p.kt * e).max(-b.load[w][l])
                    } else {
                        e
                    };
                    tyre2[w][l] += h * (force * force);
                    any[l] |= e > b.static_deflection[w][l];
                    let d = y[w][l] + b.sag[w][l];
                    bump[l] = bump[l].max(d);
                    rebound[l] = rebound[l].max(-d);
                }
            }
        }
        if let Some(filter_wk) = wk {
            let y2 = weigh(
                filter_wk,
                &mut filter,
                (k > 0).then_some(&accel_prev),
                &acc[0],
            );
            accel_prev = acc[0];
            for l in 0..W {
                wk2[l] += h * y2[l];
            }
        }
        if let Some(filter_seat) = extended {
            for l in 0..W {
                if any[l] {
                    lifted[l] += 1.0;
                }
            }
            for (s, &(px, py)) in seats.iter_mut().zip(&p.seats) {
                let mut a = z;
                for l in 0..W {
                    a[l] = acc[0][l] - py * acc[1][l] - px * acc[2][l];
                }
                s.add(filter_seat, k, h, &a);
            }
        }
    }
    let steps = (n - 1) as f64;
    let rms = |s: f64| (s / steps).max(0.0).sqrt();
    std::array::from_fn(|l| {
        let finite = [accel2[l], tire2[l], angle2[l], travel2[l]]
            .iter()
            .all(|v| v.is_finite());
        let extended = match extended {
            None => Extended::NONE,
            Some(_) => {
                let dlc = (0..4)
                    .map(|w| {
                        let r = rms(tyre2[w][l]);
                        if p.one_sided {
                            r / b.load[w][l]
                        } else {
                            p.kt * r / b.load[w][l]
                        }
                    })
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
            }
        };
        Metrics {
            j1: rms(accel2[l]),
            j2: rms(tire2[l]),
            j3: rms(angle2[l]),
            rms_suspension_travel: rms(travel2[l]),
            wk_accel: if wk.is_some() { rms(wk2[l]) } else { f64::NAN },
            max_suspension_travel: max_travel[l],
            max_roll: max_roll[l],
            max_pitch: max_pitch[l],
            extended,
            finite,
        }
        .or_nan_if_diverged()
    })
}

isa_variants!(pass_avx512, pass_avx2 => pass::<W>
    [const W: usize]
    (b: &Batch<W>, p: &Params, inputs: &[[f64; INPUTS]], wk: Option<&WkFilter>,
     extended: Option<&WkFilter>, dt: f64) -> [Metrics; W]);

/// Runs [`pass`] with the instruction set [`isa`] chose; the results are
/// the same on every one.
pub(super) fn run<const W: usize>(
    b: &Batch<W>,
    p: &Params,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    extended: Option<&WkFilter>,
    dt: f64,
) -> [Metrics; W] {
    match isa() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `isa` picks AVX-512 only when the processor has AVX-512F and FMA.
        Isa::Avx512 => unsafe { pass_avx512::<W>(b, p, inputs, wk, extended, dt) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `isa` picks AVX2 only when the processor has AVX2 and FMA.
        Isa::Avx2 => unsafe { pass_avx2::<W>(b, p, inputs, wk, extended, dt) },
        _ => pass::<W>(b, p, inputs, wk, extended, dt),
    }
}
