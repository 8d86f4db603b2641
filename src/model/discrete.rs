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

impl Discrete {
    /// Discretises the full car with a given design at time step `dt` (s).
    pub fn new(vehicle: &Vehicle, design: &Suspension, dt: f64) -> Self {
        let (a, b) = vehicle.state_space(design);
        let (phi, g0, g1) = first_order_hold(
            &DMatrix::from_column_slice(STATES, STATES, a.as_slice()),
            &DMatrix::from_column_slice(STATES, INPUTS, b.as_slice()),
            dt,
        );
        Discrete {
            phi: SMatrix::from_column_slice(phi.as_slice()),
            g0: SMatrix::from_column_slice(g0.as_slice()),
            g1: SMatrix::from_column_slice(g1.as_slice()),
        }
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
        let a = DMatrix::from_column_slice(STATES, STATES, a.as_slice());
        let b = DMatrix::from_column_slice(STATES, INPUTS, b.as_slice());
        let t = split_transform();
        let tinv = t
            .clone()
            .try_inverse()
            .expect("the split transformation is invertible");
        let az = &tinv * &a * &t;
        let bz = &tinv * &b * split_inputs();
        let sub = |r0: usize, n: usize, c0: usize| {
            first_order_hold(
                &az.view((r0, r0), (n, n)).into_owned(),
                &bz.view((r0, c0), (n, 2)).into_owned(),
                dt,
            )
        };
        Split {
            sym: sub(0, SYM, 0),
            anti: sub(SYM, ANTI, 2),
        }
    }
}
