//! The single time loop over a batch's samples, for any stepper: the dense
//! path and every trace take it.

// Lane loops (`for l in 0..W`) index several arrays at once on purpose.
#![allow(clippy::needless_range_loop)]

use super::*;

/// What the time loop carries from one sample to the next besides the state.
pub(super) struct Accumulator<const W: usize> {
    sums: Sums<W>,
    w: [Lanes<W>; WK_ORDER],
    accel_prev: Lanes<W>,
}

impl<const W: usize> Accumulator<W> {
    /// One sample's outputs (advancing to it first when `k > 0`), added to the
    /// sums; returns the sample's integrands.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn sample<const WK: bool, const TRACE: bool, S: Stepper<W>>(
        &mut self,
        k: usize,
        x: &mut S::State,
        stepper: &S,
        springs: &Springs<W>,
        geo: &Geometry,
        inputs: &[[f64; INPUTS]],
        wk: Option<&WkFilter>,
        trace: &mut Vec<StepOut>,
    ) -> Sums<W> {
        if k > 0 {
            *x = stepper.advance(x, &inputs[k - 1], &inputs[k]);
        }
        let st = S::observe(x, springs, geo, &inputs[k]);
        let wk2 = if WK {
            let f = wk.expect("the kernel is asked for Wk only with a filter");
            let y = weigh(
                f,
                &mut self.w,
                (k > 0).then_some(&self.accel_prev),
                &st.accel,
            );
            self.accel_prev = st.accel;
            y
        } else {
            [0.0; W]
        };
        let sums = &mut self.sums;
        for l in 0..W {
            sums.accel2[l] += st.accel2[l];
            sums.tire2[l] += st.tire2[l];
            sums.angle2[l] += st.angle2[l];
            sums.travel2[l] += st.travel2[l];
            sums.wk2[l] += wk2[l];
        }
        lanes_abs_max(&mut sums.max_travel, &st.travel_abs);
        lanes_abs_max(&mut sums.max_roll, &st.roll);
        lanes_abs_max(&mut sums.max_pitch, &st.pitch);
        if TRACE {
            let p = S::physical(x);
            trace.push(StepOut {
                x: std::array::from_fn(|i| p[i][0]),
                accel: st.accel[0],
                travel: S::travel0(x, geo),
            });
        }
        Sums {
            accel2: st.accel2,
            tire2: st.tire2,
            angle2: st.angle2,
            travel2: st.travel2,
            wk2,
            ..Sums::zero()
        }
    }
}

/// The kernel proper; `WK` adds the ISO 2631 filter, `TRACE` records lane 0.
/// Returns the trapezoidal sums and peaks, and the final step's integrands
/// (whose finiteness tells whether the simulation stayed finite).
///
/// The first and last samples are taken outside the loop (they count half in
/// the trapezoidal rule and the first has no step before it), so the loop body
/// has no branch, no call and no store but the trace's.
#[inline(always)]
pub(super) fn kernel<const W: usize, const WK: bool, const TRACE: bool, S: Stepper<W>>(
    stepper: &S,
    springs: &Springs<W>,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    trace: &mut Vec<StepOut>,
) -> (Sums<W>, Sums<W>) {
    let n = inputs.len();
    let mut acc = Accumulator {
        sums: Sums::zero(),
        w: [[0.0; W]; WK_ORDER],
        accel_prev: [0.0; W],
    };
    let mut x = stepper.rest();
    let (s, g, i) = (stepper, springs, geo);
    let first = acc.sample::<WK, TRACE, S>(0, &mut x, s, g, i, inputs, wk, trace);
    for k in 1..n - 1 {
        acc.sample::<WK, TRACE, S>(k, &mut x, s, g, i, inputs, wk, trace);
    }
    let last = acc.sample::<WK, TRACE, S>(n - 1, &mut x, s, g, i, inputs, wk, trace);
    let mut sums = acc.sums;
    // Trapezoidal rule: the end points count half.
    for l in 0..W {
        sums.accel2[l] -= 0.5 * (first.accel2[l] + last.accel2[l]);
        sums.tire2[l] -= 0.5 * (first.tire2[l] + last.tire2[l]);
        sums.angle2[l] -= 0.5 * (first.angle2[l] + last.angle2[l]);
        sums.travel2[l] -= 0.5 * (first.travel2[l] + last.travel2[l]);
        sums.wk2[l] -= 0.5 * (first.wk2[l] + last.wk2[l]);
    }
    (sums, last)
}

isa_variants!(kernel_avx512, kernel_avx2 => kernel::<W, WK, TRACE, S>
    [const W: usize, const WK: bool, const TRACE: bool, S: Stepper<W>]
    (stepper: &S, springs: &Springs<W>, geo: &Geometry, inputs: &[[f64; INPUTS]],
     wk: Option<&WkFilter>, trace: &mut Vec<StepOut>) -> (Sums<W>, Sums<W>));

/// Runs the kernel with the instruction set [`isa`] chose. The variants differ
/// only in vector width and in whether `mul_add` is one instruction or an
/// equally rounded library call, never in the result.
pub(super) fn dispatch<const W: usize, const WK: bool, const TRACE: bool, S: Stepper<W>>(
    stepper: &S,
    springs: &Springs<W>,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    trace: &mut Vec<StepOut>,
) -> (Sums<W>, Sums<W>) {
    match isa() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `isa` picks AVX-512 only when the processor has AVX-512F and FMA.
        Isa::Avx512 => unsafe {
            kernel_avx512::<W, WK, TRACE, S>(stepper, springs, geo, inputs, wk, trace)
        },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `isa` picks AVX2 only when the processor has AVX2 and FMA.
        Isa::Avx2 => unsafe {
            kernel_avx2::<W, WK, TRACE, S>(stepper, springs, geo, inputs, wk, trace)
        },
        _ => kernel::<W, WK, TRACE, S>(stepper, springs, geo, inputs, wk, trace),
    }
}

/// Runs one batch with its stepper, with or without the Wk filter and the trace.
pub(super) fn run_batch<const W: usize, S: Stepper<W>>(
    stepper: &S,
    springs: &Springs<W>,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    trace: Option<&mut Vec<StepOut>>,
) -> (Sums<W>, Sums<W>) {
    let (s, g, i) = (stepper, springs, geo);
    match (wk.is_some(), trace) {
        (true, Some(t)) => dispatch::<W, true, true, S>(s, g, i, inputs, wk, t),
        (false, Some(t)) => dispatch::<W, false, true, S>(s, g, i, inputs, wk, t),
        (true, None) => dispatch::<W, true, false, S>(s, g, i, inputs, wk, &mut Vec::new()),
        (false, None) => dispatch::<W, false, false, S>(s, g, i, inputs, wk, &mut Vec::new()),
    }
}
