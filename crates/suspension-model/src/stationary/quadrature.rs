//! The design-independent half of an expected value: Gauss–Legendre nodes on
//! panels a fixed ratio wide with the road's PSD (and the Wk weighting) in
//! the weights, and Filon-type weights for the front–rear cross term.

use super::{StationaryRoad, C64};
use crate::comfort::wk_gain;
use crate::vehicle::Vehicle;
/// Nodes per panel.
pub(super) const NODES: usize = 4;
/// Each panel's upper edge over its lower edge.
pub(super) const RATIO: f64 = 1.3;

/// One quadrature node: its frequency and its weights with the road's PSD in them.
#[derive(Debug, Clone, Copy)]
pub(super) struct Node {
    /// Frequency, Hz.
    pub(super) f: f64,
    /// `w·S(f)` for the smooth terms.
    pub(super) smooth: f64,
    /// `w·S(f)·|Wk(f)|²`.
    pub(super) smooth_wk: f64,
    /// Filon weight of `e^{−jωτ}` times `S(f)`.
    pub(super) cross: C64,
    /// The same times `|Wk(f)|²`.
    pub(super) cross_wk: C64,
    /// The tracks' coherence γ at this frequency (0: independent).
    pub(super) gamma: f64,
}

/// The design-independent half of an expected-value computation: nodes and
/// weights for one road at one speed and wheelbase, built once and shared by
/// every design evaluated on that road.
#[derive(Debug, Clone)]
pub struct Quadrature {
    pub(super) nodes: Vec<Node>,
    pub(super) speed: f64,
    pub(super) tau: f64,
}

/// `n`-point Gauss–Legendre nodes and weights on [−1, 1] (Newton on the
/// three-term recurrence).
pub(super) fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

impl Quadrature {
    /// Nodes and weights for `road` under `vehicle` at its speed.
    pub fn new(vehicle: &Vehicle, road: &StationaryRoad) -> Quadrature {
        Self::with_rule(vehicle, road, NODES, RATIO)
    }

    /// The same with `per_panel` nodes on panels `ratio` wide.
    pub(super) fn with_rule(
        vehicle: &Vehicle,
        road: &StationaryRoad,
        per_panel: usize,
        ratio: f64,
    ) -> Quadrature {
        let v = vehicle.speed;
        let tau = vehicle.wheelbase() / v;
        let (f1, f2) = (road.band[0] * v, road.band[1] * v);
        let gauss = gauss_legendre(per_panel);
        // A fine rule for the Filon weights ∫ L_i(x) e^{−jβx} dx.
        let fine = gauss_legendre(48);
        let lagrange = |i: usize, x: f64| -> f64 {
            gauss
                .iter()
                .enumerate()
                .filter(|(k, _)| *k != i)
                .map(|(_, (xk, _))| (x - xk) / (gauss[i].0 - xk))
                .product()
        };
        let panels = ((f2 / f1).ln() / ratio.ln()).ceil().max(1.0) as usize;
        let r = (f2 / f1).powf(1.0 / panels as f64);
        let mut nodes = Vec::with_capacity(panels * per_panel);
        for p in 0..panels {
            let a = f1 * r.powi(p as i32);
            let b = if p + 1 == panels { f2 } else { a * r };
            let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
            let omega_tau = 2.0 * std::f64::consts::PI * tau;
            let beta = omega_tau * half;
            let phase = C64::from_polar(half, -omega_tau * mid);
            for (i, &(x, w)) in gauss.iter().enumerate() {
                let f = mid + half * x;
                // Strictly inside the band, so the PSD is not cut at an edge node.
                let s = road.temporal_psd(f, v);
                let wk2 = wk_gain(f).powi(2);
                let filon: C64 = fine
                    .iter()
                    .map(|&(y, wy)| C64::from_polar(wy * lagrange(i, y), -beta * y))
                    .sum();
                let cross = phase * filon * s;
                let gamma = road
                    .coherence
                    .map(|c| c.at(f / v, vehicle.c + vehicle.d))
                    .unwrap_or(0.0);
                nodes.push(Node {
                    f,
                    smooth: w * half * s,
                    smooth_wk: w * half * s * wk2,
                    cross,
                    cross_wk: cross * wk2,
                    gamma,
                });
            }
        }
        Quadrature {
            nodes,
            speed: v,
            tau,
        }
    }

    /// Number of frequencies a design is solved at.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when the band is empty (never for a validated road).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
}

/// Accumulates `k·E[y²]` of one output from its front and rear responses `A`, `B`.
#[inline]
pub(super) fn add(acc: &mut f64, n: &Node, k: f64, a: C64, b: C64) {
    *acc += k * (n.smooth * (a.norm_sqr() + b.norm_sqr()) + 2.0 * (n.cross * a.conj() * b).re);
}

/// The same with the Wk weighting.
#[inline]
pub(super) fn add_wk(acc: &mut f64, n: &Node, k: f64, a: C64, b: C64) {
    *acc +=
        k * (n.smooth_wk * (a.norm_sqr() + b.norm_sqr()) + 2.0 * (n.cross_wk * a.conj() * b).re);
}

/// Accumulates `2γ·E[Re(y_L y_R*)]`, the two tracks' cross term of one output,
/// from its front and rear responses to the left (`al`, `bl`) and right track.
#[inline]
pub(super) fn add_cross(
    acc: &mut f64,
    n: &Node,
    wk: bool,
    (al, bl): (C64, C64),
    (ar, br): (C64, C64),
) {
    let (smooth, cross) = if wk {
        (n.smooth_wk, n.cross_wk)
    } else {
        (n.smooth, n.cross)
    };
    // (A_L + B_L e)(A_R + B_R e)* = A_L A_R* + B_L B_R* + B_L A_R* e + (A_L* B_R e)*.
    *acc += 2.0
        * n.gamma
        * (smooth * (al * ar.conj() + bl * br.conj()).re
            + (cross * (bl * ar.conj() + al.conj() * br)).re);
}
