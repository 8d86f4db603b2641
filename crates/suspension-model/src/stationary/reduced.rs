//! A car in reduced coordinates (the wheels eliminated by a Schur complement)
//! and the small complex solve every frequency node takes.

// Small dense linear algebra reads best with indices.
#![allow(clippy::needless_range_loop)]

use super::C64;
use crate::vehicle::{Suspension, Vehicle, DOF, WHEEL};
/// A car in reduced coordinates `q = T_b p_b + T_w p_w`: body coordinates
/// (heave, roll, pitch or their symmetric or antisymmetric part) and wheel
/// coordinates, whose block is diagonal because a wheel couples only to the
/// body. The wheels are eliminated first (a Schur complement), so a solve is
/// `NW` complex divisions and an `NB×NB` system.
pub(super) struct Reduced<const NB: usize, const NW: usize, const R: usize> {
    pub(super) mb: [f64; NB],
    pub(super) kb: [[f64; NB]; NB],
    pub(super) cb: [[f64; NB]; NB],
    pub(super) kbw: [[f64; NW]; NB],
    pub(super) cbw: [[f64; NW]; NB],
    pub(super) mw: [f64; NW],
    pub(super) kw: [f64; NW],
    pub(super) cw: [f64; NW],
    /// Generalised wheel forces of each right-hand side's unit road input.
    pub(super) force: [[f64; R]; NW],
    /// Each right-hand side's road height under wheels 1–4.
    pub(super) road: [[f64; 4]; R],
    pub(super) tb: [[f64; DOF]; NB],
    pub(super) tw: [[f64; DOF]; NW],
}

/// An output in reduced coordinates: `y = row_b·p_b + row_w·p_w − road·u`.
#[derive(Clone, Copy)]
pub(super) struct Row<const NB: usize, const NW: usize> {
    pub(super) b: [f64; NB],
    pub(super) w: [f64; NW],
    /// The wheel whose road height is subtracted (tire deflection), if any.
    pub(super) minus_road: Option<usize>,
}

impl<const NB: usize, const NW: usize, const R: usize> Reduced<NB, NW, R> {
    /// Projects the 7-DOF car onto the columns `tb`, `tw` with right-hand sides
    /// of road heights `road` (wheels 1–4 each).
    pub(super) fn new(
        vehicle: &Vehicle,
        design: &Suspension,
        tb: [[f64; DOF]; NB],
        tw: [[f64; DOF]; NW],
        road: [[f64; 4]; R],
    ) -> Self {
        let (c7, k7) = vehicle.damping_stiffness(design);
        let m7 = vehicle.mass_matrix();
        let form = |a: &nalgebra::SMatrix<f64, DOF, DOF>, x: &[f64; DOF], y: &[f64; DOF]| {
            let mut s = 0.0;
            for p in 0..DOF {
                if x[p] == 0.0 {
                    continue;
                }
                for q in 0..DOF {
                    s += x[p] * a[(p, q)] * y[q];
                }
            }
            s
        };
        Reduced {
            mb: std::array::from_fn(|i| form(&m7, &tb[i], &tb[i])),
            kb: std::array::from_fn(|i| std::array::from_fn(|j| form(&k7, &tb[i], &tb[j]))),
            cb: std::array::from_fn(|i| std::array::from_fn(|j| form(&c7, &tb[i], &tb[j]))),
            kbw: std::array::from_fn(|i| std::array::from_fn(|j| form(&k7, &tb[i], &tw[j]))),
            cbw: std::array::from_fn(|i| std::array::from_fn(|j| form(&c7, &tb[i], &tw[j]))),
            mw: std::array::from_fn(|j| form(&m7, &tw[j], &tw[j])),
            kw: std::array::from_fn(|j| form(&k7, &tw[j], &tw[j])),
            cw: std::array::from_fn(|j| form(&c7, &tw[j], &tw[j])),
            force: std::array::from_fn(|j| {
                std::array::from_fn(|r| {
                    (0..4)
                        .map(|w| tw[j][WHEEL + w] * vehicle.tire_stiffness * road[r][w])
                        .sum()
                })
            }),
            road,
            tb,
            tw,
        }
    }

    /// The row of a full-coordinate output `g·q` (and a road height to subtract).
    pub(super) fn row(&self, g: &[f64; DOF], minus_road: Option<usize>) -> Row<NB, NW> {
        let dot = |t: &[f64; DOF]| (0..DOF).map(|p| g[p] * t[p]).sum();
        Row {
            b: std::array::from_fn(|i| dot(&self.tb[i])),
            w: std::array::from_fn(|j| dot(&self.tw[j])),
            minus_road,
        }
    }

    /// The responses `(p_b, p_w)` to each right-hand side at `w` rad/s.
    #[inline]
    pub(super) fn respond(&self, w: f64) -> ([[C64; R]; NB], [[C64; R]; NW]) {
        let zero = C64::new(0.0, 0.0);
        let w2 = w * w;
        // D⁻¹ of the wheels' diagonal block.
        let dinv: [C64; NW] = std::array::from_fn(|j| {
            C64::new(1.0, 0.0) / C64::new(self.kw[j] - w2 * self.mw[j], w * self.cw[j])
        });
        let zbw: [[C64; NW]; NB] = std::array::from_fn(|i| {
            std::array::from_fn(|j| C64::new(self.kbw[i][j], w * self.cbw[i][j]))
        });
        // Schur complement S = Z_bb − Z_bw D⁻¹ Z_wb and its right-hand side −Z_bw D⁻¹ F.
        let u: [[C64; NW]; NB] =
            std::array::from_fn(|i| std::array::from_fn(|k| zbw[i][k] * dinv[k]));
        let mut s = [[zero; NB]; NB];
        let mut rhs = [[zero; R]; NB];
        for i in 0..NB {
            for j in i..NB {
                let mut v = C64::new(
                    self.kb[i][j] - if i == j { w2 * self.mb[i] } else { 0.0 },
                    w * self.cb[i][j],
                );
                for k in 0..NW {
                    v -= u[i][k] * zbw[j][k];
                }
                s[i][j] = v;
                s[j][i] = v;
            }
            for r in 0..R {
                let mut v = zero;
                for k in 0..NW {
                    if self.force[k][r] != 0.0 {
                        v -= u[i][k] * self.force[k][r];
                    }
                }
                rhs[i][r] = v;
            }
        }
        let pb = solve(s, rhs);
        let pw = std::array::from_fn(|k| {
            std::array::from_fn(|r| {
                let mut v = C64::new(self.force[k][r], 0.0);
                for i in 0..NB {
                    v -= zbw[i][k] * pb[i][r];
                }
                v * dinv[k]
            })
        });
        (pb, pw)
    }

    /// An output's response to right-hand side `r`.
    #[inline]
    pub(super) fn output(
        &self,
        row: &Row<NB, NW>,
        p: &([[C64; R]; NB], [[C64; R]; NW]),
        r: usize,
    ) -> C64 {
        let mut v = C64::new(0.0, 0.0);
        for i in 0..NB {
            v += p.0[i][r] * row.b[i];
        }
        for k in 0..NW {
            v += p.1[k][r] * row.w[k];
        }
        if let Some(wheel) = row.minus_road {
            v -= self.road[r][wheel];
        }
        v
    }
}

/// Solves `Z x = b` (`N×N`, `R` right-hand sides) by Gaussian elimination with
/// partial pivoting.
#[inline]
pub(super) fn solve<const N: usize, const R: usize>(
    mut z: [[C64; N]; N],
    mut b: [[C64; R]; N],
) -> [[C64; R]; N] {
    // Cramer's rule for the small systems of the split car (N is a constant,
    // so only one branch is compiled in).
    if N == 1 {
        let inv = C64::new(1.0, 0.0) / z[0][0];
        return b.map(|row| row.map(|v| v * inv));
    }
    if N == 2 {
        let inv = C64::new(1.0, 0.0) / (z[0][0] * z[1][1] - z[0][1] * z[1][0]);
        let mut x = b;
        for r in 0..R {
            x[0][r] = (z[1][1] * b[0][r] - z[0][1] * b[1][r]) * inv;
            x[1][r] = (z[0][0] * b[1][r] - z[1][0] * b[0][r]) * inv;
        }
        return x;
    }
    for col in 0..N {
        let mut p = col;
        for r in col + 1..N {
            if z[r][col].norm_sqr() > z[p][col].norm_sqr() {
                p = r;
            }
        }
        z.swap(p, col);
        b.swap(p, col);
        let inv = C64::new(1.0, 0.0) / z[col][col];
        for r in col + 1..N {
            let f = z[r][col] * inv;
            for c in col + 1..N {
                let v = z[col][c];
                z[r][c] -= f * v;
            }
            for c in 0..R {
                let v = b[col][c];
                b[r][c] -= f * v;
            }
        }
    }
    for col in (0..N).rev() {
        let inv = C64::new(1.0, 0.0) / z[col][col];
        for c in 0..R {
            let mut s = b[col][c];
            for k in col + 1..N {
                s -= z[col][k] * b[k][c];
            }
            b[col][c] = s * inv;
        }
    }
    b
}
