//! The split path without a trace: heave–pitch, roll and Wk each in a pass of
//! its own over the samples.

// Lane loops (`for l in 0..W`) index several arrays at once on purpose.
#![allow(clippy::needless_range_loop)]

use super::*;

/// What the heave–pitch pass reads from one sample's state.
struct HeavePitchOut<const W: usize> {
    /// The body acceleration.
    accel: Lanes<W>,
    /// The integrands: acceleration², the symmetric tire deflections², the
    /// pitch², the symmetric suspension deflections².
    step: [Lanes<W>; 4],
    /// `|S_f|` and `|S_r|`, for the roll pass's peak travel.
    peak: [Lanes<W>; 2],
}

/// The heave–pitch outputs of the state `s` at a sample whose symmetric road
/// heights are `vs`.
#[inline(always)]
fn heave_pitch_out<const W: usize>(
    s: &[Lanes<W>; SYM],
    vs: &[f64; 2],
    springs: &Springs<W>,
    geo: &Geometry,
) -> HeavePitchOut<W> {
    let (a, b) = (geo.arms[0].1, -geo.arms[2].1);
    let (kf, cf, kr, cr) = (
        &springs.stiffness[0],
        &springs.damping[0],
        &springs.stiffness[2],
        &springs.damping[2],
    );
    let mut o = HeavePitchOut {
        accel: [0.0; W],
        step: [[0.0; W]; 4],
        peak: [[0.0; W]; 2],
    };
    for l in 0..W {
        let sf = s[2][l] - s[0][l] + a * s[1][l];
        let sr = s[3][l] - s[0][l] - b * s[1][l];
        let sfd = s[6][l] - s[4][l] + a * s[5][l];
        let srd = s[7][l] - s[4][l] - b * s[5][l];
        let force = kf[l] * sf + cf[l] * sfd + kr[l] * sr + cr[l] * srd;
        o.accel[l] = 2.0 * force * geo.inv_sprung_mass;
        let (p0, p2) = (s[2][l] - vs[0], s[3][l] - vs[1]);
        o.step[0][l] = o.accel[l] * o.accel[l];
        o.step[1][l] = p0 * p0 + p2 * p2;
        o.step[2][l] = s[1][l] * s[1][l];
        o.step[3][l] = sf * sf + sr * sr;
        o.peak[0][l] = sf.abs();
        o.peak[1][l] = sr.abs();
    }
    o
}

/// The roll pass's integrands of the state `q` at a sample whose antisymmetric
/// road heights are `va` (the antisymmetric tire deflections², the roll², the
/// antisymmetric suspension deflections²), and the peak travel, given the
/// sample's `|S_f|` and `|S_r|`.
#[inline(always)]
fn roll_out<const W: usize>(
    q: &[Lanes<W>; ANTI],
    va: &[f64; 2],
    peak_s: &[Lanes<W>; 2],
    geo: &Geometry,
) -> ([Lanes<W>; 3], Lanes<W>) {
    let c = geo.arms[0].0;
    let mut step = [[0.0; W]; 3];
    let mut travel_abs = [0.0; W];
    for l in 0..W {
        let af = q[1][l] + c * q[0][l];
        let ar = q[2][l] + c * q[0][l];
        let (p1, p3) = (q[1][l] - va[0], q[2][l] - va[1]);
        step[0][l] = p1 * p1 + p3 * p3;
        step[1][l] = q[0][l] * q[0][l];
        step[2][l] = af * af + ar * ar;
        travel_abs[l] = peak(peak_s[0][l] + af.abs(), peak_s[1][l] + ar.abs());
    }
    (step, travel_abs)
}

/// `acc += v`, lane by lane.
#[inline(always)]
fn add_lanes<const W: usize, const N: usize>(acc: &mut [Lanes<W>; N], v: &[Lanes<W>; N]) {
    for i in 0..N {
        for l in 0..W {
            acc[i][l] += v[i][l];
        }
    }
}

/// The split path without a trace, in two passes over the samples: the
/// heave–pitch subsystem first, then the roll subsystem. The two are decoupled
/// and every output but the peak suspension travel is a sum of a part from
/// each, so each pass holds only its own state and sums in registers (the
/// single loop over both spilled its sums every step). The heave–pitch pass
/// leaves `|S_f|` and `|S_r|` of each sample in `peaks` for the roll pass, which
/// forms the peak travel `max(|S_f| + |A_f|, |S_r| + |A_r|)` from them. With
/// the Wk filter the heave–pitch pass also leaves the body acceleration in
/// `accels`, and a third pass runs the filter over it (its eight states
/// spilled when it ran in the heave–pitch pass).
///
/// Each iteration reads its sample's outputs before it advances the state: the
/// outputs' registers are free again when the step needs both the old and the
/// new state, so fewer values spill. The first and last samples' integrands,
/// which the trapezoidal rule counts half, are read again after the loop. (A
/// branch on the first sample before the outputs made the compiler take the
/// state apart into scalars; running the passes block by block, so that the
/// buffers stay in the level-1 cache, made it unroll and spill: 12 % slower.)
#[inline(always)]
pub(super) fn split_passes<const W: usize, const WK: bool>(
    batch: &SplitBatch<W>,
    springs: &Springs<W>,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    peaks: &mut [[Lanes<W>; 2]],
    accels: &mut [Lanes<W>],
) -> (Sums<W>, Sums<W>) {
    let n = inputs.len();
    let mut sums = Sums::<W>::zero();
    let peaks = &mut peaks[..n];
    let accels = if WK { &mut accels[..n] } else { accels };

    // Heave and pitch: the body acceleration (kept for the Wk pass), the
    // symmetric halves of the tire and suspension deflections, the pitch.
    let rest = [[0.0; W]; SYM];
    let mut s = rest;
    let mut hp = [[0.0; W]; 4];
    for k in 0..n {
        let o = heave_pitch_out(&s, &halves(&inputs[k]).0, springs, geo);
        add_lanes(&mut hp, &o.step);
        lanes_abs_max(&mut sums.max_pitch, &s[1]);
        peaks[k] = o.peak;
        if WK {
            accels[k] = o.accel;
        }
        if k + 1 == n {
            break;
        }
        s = batch.heave_pitch(&s, &inputs[k], &inputs[k + 1]);
    }
    let first = heave_pitch_out(&rest, &halves(&inputs[0]).0, springs, geo);
    let last = heave_pitch_out(&s, &halves(&inputs[n - 1]).0, springs, geo).step;
    let last_accel2 = last[0];
    let mut half = [[0.0; W]; 4];
    for (i, h) in half.iter_mut().enumerate() {
        for l in 0..W {
            h[l] = 0.5 * (first.step[i][l] + last[i][l]);
        }
    }
    [sums.accel2, sums.tire2, sums.angle2, sums.travel2] = hp;

    // Roll: the antisymmetric halves, the roll, and the peak travel.
    let rest = [[0.0; W]; ANTI];
    let mut q = rest;
    let mut anti = [[0.0; W]; 3];
    for k in 0..n {
        let (step, travel_abs) = roll_out(&q, &halves(&inputs[k]).1, &peaks[k], geo);
        add_lanes(&mut anti, &step);
        lanes_abs_max(&mut sums.max_roll, &q[0]);
        lanes_abs_max(&mut sums.max_travel, &travel_abs);
        if k + 1 == n {
            break;
        }
        q = batch.roll(&q, &inputs[k], &inputs[k + 1]);
    }
    let first = roll_out(&rest, &halves(&inputs[0]).1, &peaks[0], geo).0;
    let last = roll_out(&q, &halves(&inputs[n - 1]).1, &peaks[n - 1], geo).0;
    // Trapezoidal rule per pass (the end points count half), then the halves
    // joined: `δ = S ± A` makes the sums of squares `2(S² + A²)`.
    for l in 0..W {
        let anti_half = |i: usize| 0.5 * (first[i][l] + last[i][l]);
        sums.accel2[l] -= half[0][l];
        sums.tire2[l] = 2.0 * ((sums.tire2[l] - half[1][l]) + (anti[0][l] - anti_half(0)));
        sums.angle2[l] = (sums.angle2[l] - half[2][l]) + (anti[1][l] - anti_half(1));
        sums.travel2[l] = 2.0 * ((sums.travel2[l] - half[3][l]) + (anti[2][l] - anti_half(2)));
    }
    if WK {
        // Wk: a pass of its own over the accelerations, whose eight filter
        // states then stay in registers (in the heave–pitch pass they spilled).
        let f = wk.expect("the kernel is asked for Wk only with a filter");
        let mut w: [Lanes<W>; WK_ORDER] = [[0.0; W]; WK_ORDER];
        let first = weigh(f, &mut w, None, &accels[0]);
        let mut wk2 = first;
        let mut last = first;
        for k in 1..n {
            last = weigh(f, &mut w, Some(&accels[k - 1]), &accels[k]);
            for l in 0..W {
                wk2[l] += last[l];
            }
        }
        for l in 0..W {
            sums.wk2[l] = wk2[l] - 0.5 * (first[l] + last[l]);
        }
    }
    let last = Sums {
        accel2: last_accel2,
        ..Sums::zero()
    };
    (sums, last)
}

isa_variants!(split_passes_avx512, split_passes_avx2 => split_passes::<W, WK>
    [const W: usize, const WK: bool]
    (batch: &SplitBatch<W>, springs: &Springs<W>, geo: &Geometry, inputs: &[[f64; INPUTS]],
     wk: Option<&WkFilter>, peaks: &mut [[Lanes<W>; 2]], accels: &mut [Lanes<W>]) -> (Sums<W>, Sums<W>));

/// Runs [`split_passes`] with the instruction set [`isa`] chose, with or
/// without the Wk filter, and buffers for the peaks and accelerations kept per
/// thread (as plain values, cut into vectors of the batch's width here).
pub(super) fn run_split<const W: usize>(
    batch: &SplitBatch<W>,
    springs: &Springs<W>,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
) -> (Sums<W>, Sums<W>) {
    thread_local! {
        static BUFFERS: std::cell::RefCell<(Vec<f64>, Vec<f64>)> =
            const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
    }
    BUFFERS.with_borrow_mut(|(peaks, accels)| {
        let n = inputs.len();
        if peaks.len() < 2 * n * W {
            peaks.resize(2 * n * W, 0.0);
        }
        if wk.is_some() && accels.len() < n * W {
            accels.resize(n * W, 0.0);
        }
        let p = peaks.as_chunks_mut::<W>().0.as_chunks_mut::<2>().0;
        let acc = accels.as_chunks_mut::<W>().0;
        let (b, s, g, u) = (batch, springs, geo, inputs);
        match (isa(), wk.is_some()) {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `isa` picks AVX-512 only when the processor has AVX-512F and FMA.
            (Isa::Avx512, true) => unsafe {
                split_passes_avx512::<W, true>(b, s, g, u, wk, p, acc)
            },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above.
            (Isa::Avx512, false) => unsafe {
                split_passes_avx512::<W, false>(b, s, g, u, wk, p, acc)
            },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `isa` picks AVX2 only when the processor has AVX2 and FMA.
            (Isa::Avx2, true) => unsafe { split_passes_avx2::<W, true>(b, s, g, u, wk, p, acc) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above.
            (Isa::Avx2, false) => unsafe { split_passes_avx2::<W, false>(b, s, g, u, wk, p, acc) },
            (_, true) => split_passes::<W, true>(b, s, g, u, wk, p, acc),
            (_, false) => split_passes::<W, false>(b, s, g, u, wk, p, acc),
        }
    })
}
