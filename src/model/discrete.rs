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
        let e = (-dt as f64).exp();
        let exact = e * x0 + u0 * (1.0 - e) + slope * (dt - 1.0 + e);
        assert!((got - exact).abs() < 1e-14, "{got} vs {exact}");
    }
}
