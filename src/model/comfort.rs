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

/// The Wk filter discretised at a time step: `w_{k+1} = Φ w_k + g0 a_k + g1 a_{k+1}`,
/// `y_k = c·w_k + d·a_k`, with `a` the body acceleration.
#[derive(Debug, Clone)]
pub struct WkFilter {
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

impl WkFilter {
    /// Builds the discretised Wk filter for a time step `dt` in seconds.
    pub fn new(dt: f64) -> Self {
        let (a, b, c, d) = wk_state_space();
        let (phi, g0, g1) = first_order_hold(&a, &b, dt);
        let mut f = WkFilter {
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

    /// Amplitude of the sampled Wk filter's steady response to a sampled sine,
    /// by projection on sin and cos over whole periods after 15 s of transient.
    fn sampled_gain(freq: f64, dt: f64) -> f64 {
        let f = WkFilter::new(dt);
        let mut w = [0.0; WK_ORDER];
        let input = |k: usize| (2.0 * std::f64::consts::PI * freq * k as f64 * dt).sin();
        let start = (15.0 / dt) as usize;
        let periods = (5.0 * freq).round();
        let n = start + (periods / freq / dt).round() as usize;
        let (mut s, mut c, mut count) = (0.0, 0.0, 0.0);
        for k in 0..n {
            let y: f64 = (0..WK_ORDER).map(|i| f.c[i] * w[i]).sum::<f64>() + f.d * input(k);
            if k >= start {
                let phase = 2.0 * std::f64::consts::PI * freq * k as f64 * dt;
                s += y * phase.sin();
                c += y * phase.cos();
                count += 1.0;
            }
            let mut next = [0.0; WK_ORDER];
            for i in 0..WK_ORDER {
                next[i] = (0..WK_ORDER).map(|j| f.phi[i][j] * w[j]).sum::<f64>()
                    + f.g0[i] * input(k)
                    + f.g1[i] * input(k + 1);
            }
            w = next;
        }
        2.0 * s.hypot(c) / count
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
            let got = sampled_gain(freq, dt);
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
