//! Exact discretisation of a linear system for a piecewise-linear input
//! (first-order hold), through the matrix exponential of an augmented matrix.

use nalgebra::{DMatrix, SMatrix};

use super::vehicle::{Suspension, Vehicle, INPUTS, STATES};

/// Discrete-time form `x_{k+1} = Φ x_k + G0 u_k + G1 u_{k+1}` of the full car, exact
/// when each road height varies linearly between samples.
#[derive(Debug, Clone)]
pub struct Discrete {
    /// State transition `Φ = e^{A·dt}`.
    pub phi: SMatrix<f64, STATES, STATES>,
    /// Weight of the input at the start of the step.
    pub g0: SMatrix<f64, STATES, INPUTS>,
    /// Weight of the input at the end of the step.
    pub g1: SMatrix<f64, STATES, INPUTS>,
}

/// Discretises `ẋ = A x + B u` with a first-order hold on `u` over a step `dt`,
/// returning `(Φ, G0, G1)` of `x_{k+1} = Φ x_k + G0 u_k + G1 u_{k+1}`.
///
/// The exponential of `[[A, B, 0], [0, 0, I/dt], [0, 0, 0]]·dt` holds `Φ`, `Γ1` and `Γ2`
/// of `x_{k+1} = Φ x_k + Γ1 u_k + Γ2 (u_{k+1} − u_k)`; regrouping gives `G0 = Γ1 − Γ2`
/// and `G1 = Γ2`. Works for any size, so the comfort filter uses it too.
pub fn first_order_hold(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    dt: f64,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let n = a.nrows();
    let m = b.ncols();
    let size = n + 2 * m;
    let mut aug = DMatrix::<f64>::zeros(size, size);
    aug.view_mut((0, 0), (n, n)).copy_from(&(a * dt));
    aug.view_mut((0, n), (n, m)).copy_from(&(b * dt));
    for i in 0..m {
        aug[(n + i, n + m + i)] = 1.0;
    }
    let e = aug.exp();
    let phi = e.view((0, 0), (n, n)).into_owned();
    let gamma1 = e.view((0, n), (n, m)).into_owned();
    let gamma2 = e.view((0, n + m), (n, m)).into_owned();
    (phi, &gamma1 - &gamma2, gamma2)
}

/// The first-order hold of `ẋ = A x + B u` over `dt` for a mechanical system
/// whose state is `[q; q̇]` (positions first, `N/2` of each), in fixed-size
/// arithmetic: the same `(Φ, G0, G1)` as [`first_order_hold`] (within 10⁻¹² of
/// the largest entry, tested; 4·10⁻¹⁴ seen) at a fraction of its cost, which
/// matters as every design of every generation is discretised.
///
/// With `J0 = ∫₀ʰ e^{Aτ} dτ B` and `J1 = ∫₀ʰ e^{Aτ} τ dτ B`, the hold gives
/// `G0 = J1/h` and `G1 = J0 − J1/h`. The velocities are scaled by a power of
/// two near the largest natural frequency (exact, and it makes `A·h` small in
/// every entry, where positions and velocities differ by the frequency), the
/// step is halved until `‖A h‖₁ ≤ ½`, `Φ`, `J0` and `J1` come from their
/// Taylor series to degree 13 (the first term left out below 10⁻¹⁵), and the
/// halvings are undone by `Φ(2h) = Φ²`, `J0(2h) = J0 + Φ J0` and
/// `J1(2h) = J1 + Φ (J1 + h J0)`.
pub fn hold_second_order<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    dt: f64,
) -> (SMatrix<f64, N, N>, SMatrix<f64, N, M>, SMatrix<f64, N, M>) {
    const DEGREE: usize = 13;
    let half = N / 2;
    // Velocity scale: v = α w, so the scaled system is D⁻¹ A D with D = diag(1, α).
    let stiff = (half..N)
        .flat_map(|i| (0..half).map(move |j| (i, j)))
        .fold(0.0_f64, |m, (i, j)| m.max(a[(i, j)].abs()));
    let alpha = if stiff > 0.0 {
        2.0_f64.powi(stiff.sqrt().log2().round() as i32)
    } else {
        1.0
    };
    let scale = |i: usize| if i < half { 1.0 } else { alpha };
    let mut x = SMatrix::<f64, N, N>::from_fn(|i, j| a[(i, j)] * scale(j) / scale(i) * dt);
    let bs = SMatrix::<f64, N, M>::from_fn(|i, j| b[(i, j)] / scale(i));
    let norm = (0..N)
        .map(|j| (0..N).map(|i| x[(i, j)].abs()).sum::<f64>())
        .fold(0.0_f64, f64::max);
    let mut halvings = 0;
    while norm / 2.0_f64.powi(halvings) > 0.5 && halvings < 60 {
        halvings += 1;
    }
    let shrink = 2.0_f64.powi(-halvings);
    x *= shrink;
    let mut h = dt * shrink;
    // φ1(X) = Σ X^k/(k+1)! by Horner; Φ = I + X φ1; J0 = h φ1 B;
    // J1 = h² Σ X^k (k+1)/(k+2)! B, by Horner on the N×M columns.
    let factorial = |n: usize| (1..=n).map(|k| k as f64).product::<f64>();
    let eye = SMatrix::<f64, N, N>::identity();
    let mut phi1 = eye / factorial(DEGREE + 1);
    let mut v = bs * ((DEGREE + 1) as f64 / factorial(DEGREE + 2));
    for k in (0..DEGREE).rev() {
        phi1 = x * phi1 + eye / factorial(k + 1);
        v = x * v + bs * ((k + 1) as f64 / factorial(k + 2));
    }
    let mut phi = eye + x * phi1;
    let mut j0 = phi1 * bs * h;
    let mut j1 = v * (h * h);
    for _ in 0..halvings {
        j1 += phi * (j1 + j0 * h);
        j0 += phi * j0;
        phi = phi * phi;
        h *= 2.0;
    }
    // Back to unscaled velocities: Φ = D Φ' D⁻¹, J = D J'.
    let phi = SMatrix::<f64, N, N>::from_fn(|i, j| phi[(i, j)] * scale(i) / scale(j));
    let j0 = SMatrix::<f64, N, M>::from_fn(|i, j| j0[(i, j)] * scale(i));
    let j1 = SMatrix::<f64, N, M>::from_fn(|i, j| j1[(i, j)] * scale(i));
    let g0 = j1 / dt;
    (phi, g0, j0 - g0)
}

impl Discrete {
    /// Discretises the full car with a given design at time step `dt` (s).
    pub fn new(vehicle: &Vehicle, design: &Suspension, dt: f64) -> Self {
        let (a, b) = vehicle.state_space(design);
        let (phi, g0, g1) = hold_second_order(&a, &b, dt);
        Discrete { phi, g0, g1 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_first_order_system_matches_closed_form() {
        // ẋ = −x + u with u ramping from u0 to u1 over dt has a closed-form solution.
        let a = DMatrix::from_element(1, 1, -1.0);
        let b = DMatrix::from_element(1, 1, 1.0);
        let dt = 0.3;
        let (phi, g0, g1) = first_order_hold(&a, &b, dt);
        let (x0, u0, u1) = (0.7, 0.2, 1.1);
        let got = phi[(0, 0)] * x0 + g0[(0, 0)] * u0 + g1[(0, 0)] * u1;
        // x(t) = e^{-t} x0 + ∫ e^{-(t-s)} (u0 + (u1-u0) s/dt) ds
        let slope = (u1 - u0) / dt;
        let e = (-dt).exp();
        let exact = e * x0 + u0 * (1.0 - e) + slope * (dt - 1.0 + e);
        assert!((got - exact).abs() < 1e-14, "{got} vs {exact}");
    }

    /// Largest difference between two matrices, relative to the largest entry.
    fn apart(a: &[f64], b: &[f64]) -> f64 {
        let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let worst = a
            .iter()
            .zip(b)
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
        worst / scale
    }

    #[test]
    fn the_fixed_size_hold_is_the_augmented_exponential() {
        // Against the exponential of the augmented matrix (nalgebra's Padé
        // scaling and squaring), for designs across and beyond the paper's
        // bounds, a per-wheel one and steps from 0.1 to 10 ms (the last needs
        // the halvings).
        let v = Vehicle::default();
        let designs = [
            Suspension::baseline(),
            Suspension::paper_optimized(),
            Suspension::front_rear(60_000.0, 20_000.0, 5_000.0, 1_000.0),
            Suspension::front_rear(1_000.0, 1_000.0, 10.0, 10.0),
            Suspension::front_rear(1e6, 1e6, 1e5, 1e5),
            Suspension {
                stiffness: [30_000.0, 31_000.0, 40_000.0, 38_000.0],
                damping: [2_000.0, 2_100.0, 1_500.0, 1_400.0],
                anti_roll_bar: None,
                rebound_ratio: None,
            },
        ];
        let mut worst: f64 = 0.0;
        for d in &designs {
            for dt in [1e-4, 1e-3, 1e-2] {
                let (a, b) = v.state_space(d);
                let (phi, g0, g1) = first_order_hold(
                    &DMatrix::from_column_slice(STATES, STATES, a.as_slice()),
                    &DMatrix::from_column_slice(STATES, INPUTS, b.as_slice()),
                    dt,
                );
                let fast = Discrete::new(&v, d, dt);
                for (x, y) in [
                    (phi.as_slice(), fast.phi.as_slice()),
                    (g0.as_slice(), fast.g0.as_slice()),
                    (g1.as_slice(), fast.g1.as_slice()),
                ] {
                    let e = apart(x, y);
                    worst = worst.max(e);
                    assert!(e < 1e-12, "{d:?} at dt {dt}: {e:e} apart");
                }
            }
        }
        eprintln!("largest difference: {worst:.1e} of the largest entry");
    }
}

/// Number of states of the symmetric subsystem: heave, pitch, front and rear
/// wheel-pair means, and their velocities.
pub const SYM: usize = 8;
/// Number of states of the antisymmetric subsystem: roll, front and rear
/// wheel-pair half-differences, and their velocities.
pub const ANTI: usize = 6;

/// True when the car is left–right symmetric (c = d and each axle's two springs
/// and dampers equal), so that it decouples into [`Split`]'s two subsystems.
pub fn is_symmetric(vehicle: &Vehicle, design: &Suspension) -> bool {
    let (k, b) = (design.stiffness, design.damping);
    vehicle.c == vehicle.d && k[0] == k[1] && k[2] == k[3] && b[0] == b[1] && b[2] == b[3]
}

/// The state transformation `x = T z` with `z = [s, ṡ, a, ȧ]`, where
/// `s = [x_c, θy, (x_w1 + x_w2)/2, (x_w3 + x_w4)/2]` and
/// `a = [θx, (x_w1 − x_w2)/2, (x_w4 − x_w3)/2]`.
pub fn split_transform() -> DMatrix<f64> {
    // Displacements q = [x_c, θx, θy, w1, w2, w3, w4] from (s0..s3, a0..a2).
    let rows: [(usize, &[(usize, f64)]); 7] = [
        (0, &[(0, 1.0)]),
        (1, &[(4, 1.0)]),
        (2, &[(1, 1.0)]),
        (3, &[(2, 1.0), (5, 1.0)]),
        (4, &[(2, 1.0), (5, -1.0)]),
        (5, &[(3, 1.0), (6, -1.0)]),
        (6, &[(3, 1.0), (6, 1.0)]),
    ];
    // Column of s_j / a_j in z for displacements and for velocities.
    let pos = |j: usize| if j < 4 { j } else { SYM + (j - 4) };
    let vel = |j: usize| if j < 4 { 4 + j } else { SYM + 3 + (j - 4) };
    let mut t = DMatrix::<f64>::zeros(STATES, STATES);
    for (i, terms) in rows {
        for &(j, c) in terms {
            t[(i, pos(j))] = c;
            t[(7 + i, vel(j))] = c;
        }
    }
    t
}

/// The input transformation `u = P v` with `v = [(u1+u2)/2, (u3+u4)/2, (u1−u2)/2, (u4−u3)/2]`.
pub fn split_inputs() -> DMatrix<f64> {
    DMatrix::from_row_slice(
        4,
        4,
        &[
            1.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0,
        ],
    )
}

/// The 14 × 14 split transformation or its inverse.
type Transform = SMatrix<f64, STATES, STATES>;

/// A symmetric car discretised as two independent subsystems: exactly the same
/// motion as [`Discrete`], in half the arithmetic per step.
#[derive(Debug, Clone)]
pub struct Split {
    /// Symmetric subsystem `(Φ, G0, G1)`: 8 states, 2 inputs.
    pub sym: (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>),
    /// Antisymmetric subsystem `(Φ, G0, G1)`: 6 states, 2 inputs.
    pub anti: (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>),
}

impl Split {
    /// Discretises a symmetric design (see [`is_symmetric`]) at step `dt`.
    pub fn new(vehicle: &Vehicle, design: &Suspension, dt: f64) -> Self {
        let (a, b) = vehicle.state_space(design);
        // T and its inverse do not depend on the design: built once.
        static T: std::sync::OnceLock<(Transform, Transform)> = std::sync::OnceLock::new();
        let (t, tinv) = T.get_or_init(|| {
            let t = split_transform();
            let tinv = t
                .clone()
                .try_inverse()
                .expect("the split transformation is invertible");
            (
                SMatrix::from_column_slice(t.as_slice()),
                SMatrix::from_column_slice(tinv.as_slice()),
            )
        });
        let p = SMatrix::<f64, INPUTS, INPUTS>::from_column_slice(split_inputs().as_slice());
        let az = tinv * a * t;
        let bz = tinv * b * p;
        let sym = hold_second_order::<SYM, 2>(
            &az.fixed_view::<SYM, SYM>(0, 0).into_owned(),
            &bz.fixed_view::<SYM, 2>(0, 0).into_owned(),
            dt,
        );
        let anti = hold_second_order::<ANTI, 2>(
            &az.fixed_view::<ANTI, ANTI>(SYM, SYM).into_owned(),
            &bz.fixed_view::<ANTI, 2>(SYM, 2).into_owned(),
            dt,
        );
        let to_dynamic = |m: &[f64], r: usize, c: usize| DMatrix::from_column_slice(r, c, m);
        Split {
            sym: (
                to_dynamic(sym.0.as_slice(), SYM, SYM),
                to_dynamic(sym.1.as_slice(), SYM, 2),
                to_dynamic(sym.2.as_slice(), SYM, 2),
            ),
            anti: (
                to_dynamic(anti.0.as_slice(), ANTI, ANTI),
                to_dynamic(anti.1.as_slice(), ANTI, 2),
                to_dynamic(anti.2.as_slice(), ANTI, 2),
            ),
        }
    }
}
