//! ISO 2631-1 frequency weighting Wk for vertical whole-body vibration, as a
//! continuous-time filter discretised exactly like the car.

// Matrix loops index rows and columns of several arrays together.
#![allow(clippy::needless_range_loop)]

use nalgebra::DMatrix;

use super::discrete::first_order_hold;

/// Order of the Wk filter: four second-order sections.
pub const WK_ORDER: usize = 8;

/// One second-order section `(n2 s² + n1 s + n0) / (s² + d1 s + d0)`.
#[derive(Debug, Clone, Copy)]
struct Biquad {
    n: [f64; 3],
    d: [f64; 2],
}

/// The four sections of Wk (ISO 2631-1:1997 Annex A): band limiting high pass at
/// 0.4 Hz and low pass at 100 Hz, the acceleration–velocity transition at 12.5 Hz
/// (Q 0.63) and the upward step between 2.37 and 3.35 Hz (Q 0.91), whose gain
/// rises from (2.37/3.35)² ≈ 0.5 at low frequency to 1.
fn wk_sections() -> [Biquad; 4] {
    let w = |f: f64| 2.0 * std::f64::consts::PI * f;
    let q1 = std::f64::consts::FRAC_1_SQRT_2;
    let (w1, w2, w3, w4, w5, w6) = (w(0.4), w(100.0), w(12.5), w(12.5), w(2.37), w(3.35));
    let (q4, q5, q6) = (0.63, 0.91, 0.91);
    [
        Biquad {
            n: [1.0, 0.0, 0.0],
            d: [w1 / q1, w1 * w1],
        },
        Biquad {
            n: [0.0, 0.0, w2 * w2],
            d: [w2 / q1, w2 * w2],
        },
        Biquad {
            n: [0.0, w4 * w4 / w3, w4 * w4],
            d: [w4 / q4, w4 * w4],
        },
        Biquad {
            n: [1.0, w5 / q5, w5 * w5],
            d: [w6 / q6, w6 * w6],
        },
    ]
}

/// The Wk weighting at frequency `f` (Hz): the magnitude of its transfer function.
pub fn wk_gain(f: f64) -> f64 {
    let omega = 2.0 * std::f64::consts::PI * f;
    let mut mag = 1.0;
    for q in wk_sections() {
        // At s = jω: numerator (n0 − n2 ω²) + j n1 ω, denominator (d0 − ω²) + j d1 ω.
        let num = (q.n[2] - q.n[0] * omega * omega).hypot(q.n[1] * omega);
        let den = (q.d[1] - omega * omega).hypot(q.d[0] * omega);
        mag *= num / den;
    }
    mag
}

/// Continuous state space `(A, B, C, D)` of the Wk filter: the sections in cascade.
fn wk_state_space() -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, f64) {
    let mut a = DMatrix::<f64>::zeros(0, 0);
    let mut b = DMatrix::<f64>::zeros(0, 1);
    let mut c = DMatrix::<f64>::zeros(1, 0);
    let mut d = 1.0;
    for q in wk_sections() {
        // Controllable canonical form of this section.
        let a2 = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -q.d[1], -q.d[0]]);
        let b2 = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let c2 =
            DMatrix::from_row_slice(1, 2, &[q.n[2] - q.n[0] * q.d[1], q.n[1] - q.n[0] * q.d[0]]);
        let d2 = q.n[0];
        // Series connection: the previous output drives this section.
        let n = a.nrows();
        let mut an = DMatrix::<f64>::zeros(n + 2, n + 2);
        an.view_mut((0, 0), (n, n)).copy_from(&a);
        an.view_mut((n, 0), (2, n)).copy_from(&(&b2 * &c));
        an.view_mut((n, n), (2, 2)).copy_from(&a2);
        let mut bn = DMatrix::<f64>::zeros(n + 2, 1);
        bn.view_mut((0, 0), (n, 1)).copy_from(&b);
        bn.view_mut((n, 0), (2, 1)).copy_from(&(&b2 * d));
        let mut cn = DMatrix::<f64>::zeros(1, n + 2);
        cn.view_mut((0, 0), (1, n)).copy_from(&(&c * d2));
        cn.view_mut((0, n), (1, 2)).copy_from(&c2);
        a = an;
        b = bn;
        c = cn;
        d *= d2;
    }
    (a, b, c, d)
}

/// The Wk filter discretised at a time step as the cascade's exact first-order
/// hold, `w_{k+1} = Φ w_k + g0 a_k + g1 a_{k+1}`, `y_k = c·w_k + d·a_k` (with `a`
/// the body acceleration): the reference the time loop's [`WkFilter`] is built
/// from and tested against.
#[derive(Debug, Clone)]
pub struct WkCascade {
    /// State transition, row-major.
    pub phi: [[f64; WK_ORDER]; WK_ORDER],
    /// Weight of the input at the start of the step.
    pub g0: [f64; WK_ORDER],
    /// Weight of the input at the end of the step.
    pub g1: [f64; WK_ORDER],
    /// Output row.
    pub c: [f64; WK_ORDER],
    /// Direct feed-through.
    pub d: f64,
}

impl WkCascade {
    /// The cascade's first-order hold for a time step `dt` in seconds.
    pub fn new(dt: f64) -> Self {
        let (a, b, c, d) = wk_state_space();
        let (phi, g0, g1) = first_order_hold(&a, &b, dt);
        let mut f = WkCascade {
            phi: [[0.0; WK_ORDER]; WK_ORDER],
            g0: [0.0; WK_ORDER],
            g1: [0.0; WK_ORDER],
            c: [0.0; WK_ORDER],
            d,
        };
        for i in 0..WK_ORDER {
            for j in 0..WK_ORDER {
                f.phi[i][j] = phi[(i, j)];
            }
            f.g0[i] = g0[(i, 0)];
            f.g1[i] = g1[(i, 0)];
            f.c[i] = c[(0, i)];
        }
        f
    }
}

/// A sampled acceleration weighted by ISO 2631-1's Wk, through the
/// cascade's exact first-order hold from rest (what the time loop's filter
/// does to the body's acceleration, for any other signal: a seat's).
pub fn wk_weighted(signal: &[f64], dt: f64) -> Vec<f64> {
    let f = WkCascade::new(dt);
    let mut w = [0.0; WK_ORDER];
    let mut out = Vec::with_capacity(signal.len());
    for k in 0..signal.len() {
        out.push((0..WK_ORDER).map(|i| f.c[i] * w[i]).sum::<f64>() + f.d * signal[k]);
        if k + 1 < signal.len() {
            let mut next = [0.0; WK_ORDER];
            for (i, n) in next.iter_mut().enumerate() {
                *n = (0..WK_ORDER).map(|j| f.phi[i][j] * w[j]).sum::<f64>()
                    + f.g0[i] * signal[k]
                    + f.g1[i] * signal[k + 1];
            }
            w = next;
        }
    }
    out
}

/// The same discrete filter in the coordinates the time loop uses: the modes
/// of the cascade (its four complex pole pairs), where `Φ` is four 2×2 blocks,
/// each block's basis scaled so that the output reads its first state alone
/// (`c = [1, 0, 1, 0, …]`), and the state shifted by the end-of-step input,
/// `z_k = w_k − g1 a_k`, so that one input term remains: `z_{k+1} = Φ z_k + h a_k`,
/// `y_k = z_0 + z_2 + z_4 + z_6 + e·a_k`, with `h = Φ g1 + g0` and `e = c·g1 + d`. The same transfer function as
/// [`WkCascade`] (to rounding: a test holds them within 10⁻¹¹ of the peak) for 21
/// multiply-adds and 4 additions a step instead of 89 multiply-adds.
#[derive(Debug, Clone)]
pub struct WkFilter {
    /// The four diagonal blocks of the modal `Φ`, each row-major `[φ00, φ01, φ10, φ11]`.
    pub blocks: [[f64; 4]; WK_ORDER / 2],
    /// Input weight of the shifted state.
    pub h: [f64; WK_ORDER],
    /// The end-of-step input weight, which gives the shifted state at rest: `z_0 = −g1 a_0`.
    pub g1: [f64; WK_ORDER],
    /// Direct feed-through of the shifted form.
    pub e: f64,
}

/// The real modal basis of the cascade's `A`: for each pole pair `σ ± jω` with
/// eigenvector `p + jq`, the columns `p` and `q`, in which `A` is the block
/// `[[σ, ω], [−ω, σ]]`. The eigenvectors come from inverse iteration on the
/// known poles (the roots of each section's denominator).
fn modal_basis(a: &DMatrix<f64>) -> DMatrix<f64> {
    use nalgebra::Complex;
    let n = a.nrows();
    let mut t = DMatrix::<f64>::zeros(n, n);
    for (k, q) in wk_sections().iter().enumerate() {
        let disc = q.d[0] * q.d[0] - 4.0 * q.d[1];
        assert!(disc < 0.0, "every Wk section has a complex pole pair");
        let pole = Complex::new(-0.5 * q.d[0], 0.5 * (-disc).sqrt());
        // Shifted slightly off the pole so that the solve is regular; two
        // iterations from a generic vector converge to the eigenvector.
        let shift = pole * Complex::new(1.0 + 1e-9, 1e-9);
        let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
            let aij = Complex::new(a[(i, j)], 0.0);
            if i == j {
                aij - shift
            } else {
                aij
            }
        });
        let lu = m.lu();
        let mut v =
            DMatrix::<Complex<f64>>::from_fn(n, 1, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.3));
        for _ in 0..3 {
            v = lu.solve(&v).expect("the shifted matrix is regular");
            let norm = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            v /= Complex::new(norm, 0.0);
        }
        for i in 0..n {
            t[(i, 2 * k)] = v[(i, 0)].re;
            t[(i, 2 * k + 1)] = v[(i, 0)].im;
        }
    }
    // Within each block, the basis [r1, r2] = [p, q]·R with c·r1 = 1 and
    // c·r2 = 0: the output then reads one state of each block, with no
    // multiplication (the blocks stay blocks under any such R).
    let (.., c, _) = wk_state_space();
    let ct = &c * &t;
    for k in 0..n / 2 {
        let (a0, a1) = (ct[(0, 2 * k)], ct[(0, 2 * k + 1)]);
        let norm = a0 * a0 + a1 * a1;
        let (p, q) = (
            t.column(2 * k).clone_owned(),
            t.column(2 * k + 1).clone_owned(),
        );
        t.set_column(2 * k, &((&p * a0 + &q * a1) / norm));
        t.set_column(2 * k + 1, &(&p * -a1 + &q * a0));
    }
    t
}

/// The cascade's hold in its modal basis: the cascade itself, the basis `T`
/// and its inverse, and the full `T⁻¹ Φ T` (block-diagonal up to rounding).
fn modal_hold(dt: f64) -> (WkCascade, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let (a, ..) = wk_state_space();
    let cascade = WkCascade::new(dt);
    let t = modal_basis(&a);
    let ti = t
        .clone()
        .try_inverse()
        .expect("the modal basis is invertible");
    let phi = DMatrix::from_fn(WK_ORDER, WK_ORDER, |i, j| cascade.phi[i][j]);
    let phi_m = &ti * &phi * &t;
    (cascade, t, ti, phi_m)
}

impl WkFilter {
    /// Builds the discretised Wk filter for a time step `dt` in seconds.
    pub fn new(dt: f64) -> Self {
        let (cascade, t, ti, phi_m) = modal_hold(dt);
        let col = |v: &[f64; WK_ORDER]| DMatrix::from_fn(WK_ORDER, 1, |i, _| v[i]);
        let (g0, g1) = (&ti * col(&cascade.g0), &ti * col(&cascade.g1));
        let h = &phi_m * &g1 + &g0;
        let c = DMatrix::from_fn(1, WK_ORDER, |_, j| cascade.c[j]) * &t;
        let e = (&c * &g1)[(0, 0)] + cascade.d;
        WkFilter {
            blocks: std::array::from_fn(|b| {
                let r = 2 * b;
                [
                    phi_m[(r, r)],
                    phi_m[(r, r + 1)],
                    phi_m[(r + 1, r)],
                    phi_m[(r + 1, r + 1)],
                ]
            }),
            h: std::array::from_fn(|i| h[(i, 0)]),
            g1: std::array::from_fn(|i| g1[(i, 0)]),
            e,
        }
    }

    /// The largest entry of the modal `Φ` outside its 2×2 blocks, relative to
    /// the largest inside: rounding only, if the basis is right.
    pub fn off_block_residual(dt: f64) -> f64 {
        let (.., m) = modal_hold(dt);
        let (mut inside, mut outside) = (0.0_f64, 0.0_f64);
        for i in 0..WK_ORDER {
            for j in 0..WK_ORDER {
                if i / 2 == j / 2 {
                    inside = inside.max(m[(i, j)].abs());
                } else {
                    outside = outside.max(m[(i, j)].abs());
                }
            }
        }
        outside / inside
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wk_matches_the_standards_table() {
        // ISO 2631-1:1997 Table 3, Wk factors (×1000) at one-third-octave centres.
        // The table is rounded to three digits (up to 0.12 % at 418); the
        // filter formula here agrees with it within 0.1 %, so 0.2 % is tight.
        let mut worst: f64 = 0.0;
        for (f, factor) in [
            (0.5, 418.0),
            (1.0, 482.0),
            (2.0, 531.0),
            (4.0, 967.0),
            (8.0, 1036.0),
            (16.0, 768.0),
            (31.5, 405.0),
        ] {
            let g = wk_gain(f) * 1000.0;
            let e = (g - factor).abs() / factor;
            worst = worst.max(e);
            assert!(e < 0.002, "Wk({f} Hz) = {g}, table {factor}");
        }
        eprintln!("largest difference from the table: {:.3} %", 100.0 * worst);
    }

    /// The weighted acceleration of a sampled input through the cascade's
    /// first-order hold, sample by sample (the reference).
    fn through_cascade(input: &[f64], dt: f64) -> Vec<f64> {
        let f = WkCascade::new(dt);
        let mut w = [0.0; WK_ORDER];
        let mut out = Vec::with_capacity(input.len());
        for k in 0..input.len() {
            out.push((0..WK_ORDER).map(|i| f.c[i] * w[i]).sum::<f64>() + f.d * input[k]);
            if k + 1 < input.len() {
                let mut next = [0.0; WK_ORDER];
                for i in 0..WK_ORDER {
                    next[i] = (0..WK_ORDER).map(|j| f.phi[i][j] * w[j]).sum::<f64>()
                        + f.g0[i] * input[k]
                        + f.g1[i] * input[k + 1];
                }
                w = next;
            }
        }
        out
    }

    /// The same through the time loop's modal, shifted form.
    fn through_modal(input: &[f64], dt: f64) -> Vec<f64> {
        let f = WkFilter::new(dt);
        let mut z: [f64; WK_ORDER] = std::array::from_fn(|i| -f.g1[i] * input[0]);
        let mut out = Vec::with_capacity(input.len());
        for k in 0..input.len() {
            if k > 0 {
                let mut next = [0.0; WK_ORDER];
                for (b, p) in f.blocks.iter().enumerate() {
                    let (r, s) = (2 * b, 2 * b + 1);
                    next[r] = p[0] * z[r] + p[1] * z[s] + f.h[r] * input[k - 1];
                    next[s] = p[2] * z[r] + p[3] * z[s] + f.h[s] * input[k - 1];
                }
                z = next;
            }
            out.push(z[0] + z[2] + z[4] + z[6] + f.e * input[k]);
        }
        out
    }

    /// Amplitude of a filter's steady response to a sampled sine, by
    /// projection on sin and cos over whole periods after 15 s of transient.
    fn sampled_gain(freq: f64, dt: f64, filter: fn(&[f64], f64) -> Vec<f64>) -> f64 {
        let start = (15.0 / dt) as usize;
        let periods = (5.0 * freq).round();
        let n = start + (periods / freq / dt).round() as usize;
        let phase = |k: usize| 2.0 * std::f64::consts::PI * freq * k as f64 * dt;
        let input: Vec<f64> = (0..n).map(|k| phase(k).sin()).collect();
        let y = filter(&input, dt);
        let (mut s, mut c) = (0.0, 0.0);
        for (k, y) in y.iter().enumerate().skip(start) {
            s += y * phase(k).sin();
            c += y * phase(k).cos();
        }
        2.0 * s.hypot(c) / (n - start) as f64
    }

    #[test]
    fn modal_form_is_the_cascade_to_rounding() {
        // The blocks the loop keeps are all of Φ: what the basis change leaves
        // outside them is rounding.
        let residual = WkFilter::off_block_residual(1e-3);
        eprintln!("modal Φ off its blocks: {residual:.1e} of its largest entry");
        assert!(residual < 1e-12, "modal Φ off its blocks: {residual:e}");
        // A broad-band input (a sum of incommensurate sines and a step) through
        // both forms, 20 s at 1 ms: the same weighted signal sample by sample.
        let dt = 1e-3;
        let input: Vec<f64> = (0..20_000)
            .map(|k| {
                let t = k as f64 * dt;
                (2.1 * t).sin()
                    + 0.5 * (37.0 * t).sin()
                    + 0.2 * (311.0 * t).cos()
                    + if t > 3.0 { 0.7 } else { 0.0 }
            })
            .collect();
        let (a, b) = (through_cascade(&input, dt), through_modal(&input, dt));
        let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let worst = a
            .iter()
            .zip(&b)
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
        eprintln!("largest difference {:.1e} of a peak {scale:.3}", worst);
        assert!(
            worst < 1e-11 * scale,
            "modal and cascade differ by {worst:e}"
        );
    }

    #[test]
    fn discrete_filter_reproduces_the_gain_of_a_sine_at_the_simulations_step() {
        // At dt = 1 ms, the step every simulation uses. The exact first-order-hold
        // discretisation is the continuous filter driven by the linear
        // interpolation of the samples, whose fundamental is the sine's times
        // sinc²(f·dt) (sinc(x) = sin πx / πx); its images near 1/dt and above
        // alias back at 10⁻⁵ of that or less. So the sampled gain must be
        // |Wk(f)|·sinc²(f·dt) closely, and at 31.5 Hz the sinc² term (−0.33 %)
        // is larger than the tolerance: a wrong hold would show.
        let dt = 1e-3;
        for freq in [1.0, 5.0, 16.0, 31.5] {
            let x = std::f64::consts::PI * freq * dt;
            let hold = (x.sin() / x).powi(2);
            let expected = wk_gain(freq) * hold;
            let got = sampled_gain(freq, dt, through_modal);
            let reference = sampled_gain(freq, dt, through_cascade);
            assert!(
                (got / reference - 1.0).abs() < 1e-9,
                "{freq} Hz: modal {got}, cascade {reference}"
            );
            eprintln!(
                "{freq} Hz: {:+.1e} against |Wk|·sinc², {:+.1e} against |Wk| alone",
                got / expected - 1.0,
                got / wk_gain(freq) - 1.0
            );
            assert!(
                (got / expected - 1.0).abs() < 1e-4,
                "{freq} Hz: sampled gain {got}, expected {expected} (|Wk| {})",
                wk_gain(freq)
            );
        }
    }
}
