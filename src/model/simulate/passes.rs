//! The split path without a trace: heave–pitch, roll and Wk each in a pass of
//! its own over the samples.

// Lane loops (`for l in 0..LANES`) index several arrays at once on purpose.
#![allow(clippy::needless_range_loop)]

use super::*;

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
#[inline(always)]
pub(super) fn split_passes<const WK: bool>(
    batch: &SplitBatch,
    springs: &Springs,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    peaks: &mut Vec<[Lanes; 2]>,
    accels: &mut Vec<Lanes>,
) -> (Sums, Sums) {
    let n = inputs.len();
    let (c, a, b) = (geo.arms[0].0, geo.arms[0].1, -geo.arms[2].1);
    let mut sums = Sums::default();
    if peaks.len() < n {
        peaks.resize(n, [[0.0; LANES]; 2]);
    }
    if WK && accels.len() < n {
        accels.resize(n, [0.0; LANES]);
    }

    // Heave and pitch: the body acceleration (kept for the Wk pass), the
    // symmetric halves of the tire and suspension deflections, the pitch.
    let mut s = [[0.0; LANES]; SYM];
    let mut ends = [[[0.0; LANES]; 4]; 2];
    let (kf, cf, kr, cr) = (
        &springs.stiffness[0],
        &springs.damping[0],
        &springs.stiffness[2],
        &springs.damping[2],
    );
    for k in 0..n {
        let (vs, _) = halves(&inputs[k]);
        if k > 0 {
            s = batch.heave_pitch(&s, &inputs[k - 1], &inputs[k]);
        }
        let mut accel = [0.0; LANES];
        let mut step = [[0.0; LANES]; 4];
        let mut peak_s = [[0.0; LANES]; 2];
        for l in 0..LANES {
            let sf = s[2][l] - s[0][l] + a * s[1][l];
            let sr = s[3][l] - s[0][l] - b * s[1][l];
            let sfd = s[6][l] - s[4][l] + a * s[5][l];
            let srd = s[7][l] - s[4][l] - b * s[5][l];
            let force = kf[l] * sf + cf[l] * sfd + kr[l] * sr + cr[l] * srd;
            accel[l] = 2.0 * force * geo.inv_sprung_mass;
            let (p0, p2) = (s[2][l] - vs[0], s[3][l] - vs[1]);
            step[0][l] = accel[l] * accel[l];
            step[1][l] = p0 * p0 + p2 * p2;
            step[2][l] = s[1][l] * s[1][l];
            step[3][l] = sf * sf + sr * sr;
            peak_s[0][l] = sf.abs();
            peak_s[1][l] = sr.abs();
        }
        if WK {
            accels[k] = accel;
        }
        for l in 0..LANES {
            sums.accel2[l] += step[0][l];
            sums.tire2[l] += step[1][l];
            sums.angle2[l] += step[2][l];
            sums.travel2[l] += step[3][l];
        }
        lanes_abs_max(&mut sums.max_pitch, &s[1]);
        peaks[k] = peak_s;
        if k == 0 || k + 1 == n {
            ends[(k != 0) as usize] = step;
        }
    }
    let last_accel2 = ends[1][0];
    let mut half = [[0.0; LANES]; 4];
    for (i, h) in half.iter_mut().enumerate() {
        for l in 0..LANES {
            h[l] = 0.5 * (ends[0][i][l] + ends[1][i][l]);
        }
    }

    // Roll: the antisymmetric halves, the roll, and the peak travel.
    let mut q = [[0.0; LANES]; ANTI];
    let mut anti = Sums::default();
    let mut ends = [[[0.0; LANES]; 3]; 2];
    for k in 0..n {
        let (_, va) = halves(&inputs[k]);
        if k > 0 {
            q = batch.roll(&q, &inputs[k - 1], &inputs[k]);
        }
        let mut step = [[0.0; LANES]; 3];
        let mut travel_abs = [0.0; LANES];
        let peak_s = &peaks[k];
        for l in 0..LANES {
            let af = q[1][l] + c * q[0][l];
            let ar = q[2][l] + c * q[0][l];
            let (p1, p3) = (q[1][l] - va[0], q[2][l] - va[1]);
            step[0][l] = p1 * p1 + p3 * p3;
            step[1][l] = q[0][l] * q[0][l];
            step[2][l] = af * af + ar * ar;
            travel_abs[l] = peak(peak_s[0][l] + af.abs(), peak_s[1][l] + ar.abs());
        }
        for l in 0..LANES {
            anti.tire2[l] += step[0][l];
            anti.angle2[l] += step[1][l];
            anti.travel2[l] += step[2][l];
        }
        lanes_abs_max(&mut sums.max_roll, &q[0]);
        lanes_abs_max(&mut sums.max_travel, &travel_abs);
        if k == 0 || k + 1 == n {
            ends[(k != 0) as usize] = step;
        }
    }
    // Trapezoidal rule per pass (the end points count half), then the halves
    // joined: `δ = S ± A` makes the sums of squares `2(S² + A²)`.
    for l in 0..LANES {
        let anti_half = |i: usize| 0.5 * (ends[0][i][l] + ends[1][i][l]);
        sums.accel2[l] -= half[0][l];
        sums.tire2[l] = 2.0 * ((sums.tire2[l] - half[1][l]) + (anti.tire2[l] - anti_half(0)));
        sums.angle2[l] = (sums.angle2[l] - half[2][l]) + (anti.angle2[l] - anti_half(1));
        sums.travel2[l] = 2.0 * ((sums.travel2[l] - half[3][l]) + (anti.travel2[l] - anti_half(2)));
    }
    if WK {
        // Wk: a pass of its own over the accelerations, whose eight filter
        // states then stay in registers (in the heave–pitch pass they spilled).
        let f = wk.expect("the kernel is asked for Wk only with a filter");
        let mut w: [Lanes; WK_ORDER] = [[0.0; LANES]; WK_ORDER];
        let first = weigh(f, &mut w, None, &accels[0]);
        let mut wk2 = first;
        let mut last = first;
        for k in 1..n {
            last = weigh(f, &mut w, Some(&accels[k - 1]), &accels[k]);
            for l in 0..LANES {
                wk2[l] += last[l];
            }
        }
        for l in 0..LANES {
            sums.wk2[l] = wk2[l] - 0.5 * (first[l] + last[l]);
        }
    }
    let last = Sums {
        accel2: last_accel2,
        ..Sums::default()
    };
    (sums, last)
}

isa_variants!(split_passes_avx512, split_passes_avx2 => split_passes::<WK>
    [const WK: bool]
    (batch: &SplitBatch, springs: &Springs, geo: &Geometry, inputs: &[[f64; INPUTS]],
     wk: Option<&WkFilter>, peaks: &mut Vec<[Lanes; 2]>, accels: &mut Vec<Lanes>) -> (Sums, Sums));

/// Runs [`split_passes`] with the instruction set [`isa`] chose, with or
/// without the Wk filter, and a buffer for the peaks kept per thread.
pub(super) fn run_split(
    batch: &SplitBatch,
    springs: &Springs,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
) -> (Sums, Sums) {
    thread_local! {
        static BUFFERS: std::cell::RefCell<(Vec<[Lanes; 2]>, Vec<Lanes>)> =
            const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
    }
    BUFFERS.with_borrow_mut(|(p, acc)| {
        let (b, s, g, u) = (batch, springs, geo, inputs);
        match (isa(), wk.is_some()) {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `isa` picks AVX-512 only when the processor has AVX-512F and FMA.
            (Isa::Avx512, true) => unsafe { split_passes_avx512::<true>(b, s, g, u, wk, p, acc) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above.
            (Isa::Avx512, false) => unsafe { split_passes_avx512::<false>(b, s, g, u, wk, p, acc) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `isa` picks AVX2 only when the processor has AVX2 and FMA.
            (Isa::Avx2, true) => unsafe { split_passes_avx2::<true>(b, s, g, u, wk, p, acc) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above.
            (Isa::Avx2, false) => unsafe { split_passes_avx2::<false>(b, s, g, u, wk, p, acc) },
            (_, true) => split_passes::<true>(b, s, g, u, wk, p, acc),
            (_, false) => split_passes::<false>(b, s, g, u, wk, p, acc),
        }
    })
}
