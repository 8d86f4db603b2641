//! The steppers: a batch's discrete system in the dense 14-state form or split
//! into its heave–pitch and roll halves, one step of it, and the outputs a
//! sample reads from its state.

// Lane loops (`for l in 0..W`) index several arrays at once on purpose.
#![allow(clippy::needless_range_loop)]

use super::*;

/// Advances a batch of designs one step and shows their physical state.
///
/// The matrices live in the stepper and the state is a value the kernel keeps
/// in registers: nothing in the time loop goes through memory but the inputs
/// and the matrices' loads.
pub(super) trait Stepper<const W: usize> {
    /// The batch's state in the stepper's own coordinates.
    type State: Copy;
    /// The state at rest (every design starts in static equilibrium).
    fn rest(&self) -> Self::State;
    /// `x ← Φ x + G0 u_k + G1 u_{k+1}` in the stepper's own coordinates (and
    /// inputs: the split path reads [`split_input`] rows).
    fn advance(&self, x: &Self::State, u0: &[f64; INPUTS], u1: &[f64; INPUTS]) -> Self::State;
    /// The state in the paper's coordinates `[q; q̇]`.
    fn physical(x: &Self::State) -> [Lanes<W>; STATES];
    /// The outputs at the current sample, whose road heights are `u`.
    #[inline(always)]
    fn observe(
        x: &Self::State,
        springs: &Springs<W>,
        geo: &Geometry,
        u: &[f64; INPUTS],
    ) -> Step<W> {
        observe(springs, geo, &Self::physical(x), u)
    }
    /// Lane 0's suspension deflection at each wheel, as the trace records it.
    #[inline(always)]
    fn travel0(x: &Self::State, geo: &Geometry) -> [f64; 4] {
        let x = Self::physical(x);
        std::array::from_fn(|w| deflection(geo, &x, w, 0))
    }
}

/// Any design: the full 14-state system, laid out state-major (`phi[i][j][lane]`).
/// Aligned to a cache line, as every field is a whole number of lanes' vectors:
/// each of the loop's 512-bit loads then reads one line, not two.
#[repr(C, align(64))]
pub(super) struct Dense<const W: usize> {
    phi: [[Lanes<W>; STATES]; STATES],
    g0: [[Lanes<W>; INPUTS]; STATES],
    g1: [[Lanes<W>; INPUTS]; STATES],
}

impl<const W: usize> Dense<W> {
    pub(super) fn new(vehicle: &Vehicle, designs: &[Suspension], dt: f64) -> Box<Self> {
        let mut b = Box::new(Dense {
            phi: [[[0.0; W]; STATES]; STATES],
            g0: [[[0.0; W]; INPUTS]; STATES],
            g1: [[[0.0; W]; INPUTS]; STATES],
        });
        for lane in 0..W {
            let d = Discrete::new(vehicle, &designs[lane_design(lane, designs.len())], dt);
            for i in 0..STATES {
                for j in 0..STATES {
                    b.phi[i][j][lane] = d.phi[(i, j)];
                }
                for j in 0..INPUTS {
                    b.g0[i][j][lane] = d.g0[(i, j)];
                    b.g1[i][j][lane] = d.g1[(i, j)];
                }
            }
        }
        b
    }
}

/// `next += Φ x`, column by column (a closure here would not be inlined into
/// the kernels' instruction sets, and `mul_add` would become a library call).
#[inline(always)]
pub(super) fn products<const W: usize, const N: usize>(
    phi: &[[Lanes<W>; N]; N],
    x: &[Lanes<W>; N],
    next: &mut [Lanes<W>; N],
) {
    for j in 0..N {
        let xj = x[j];
        for i in 0..N {
            for l in 0..W {
                next[i][l] = phi[i][j][l].mul_add(xj[l], next[i][l]);
            }
        }
    }
}

/// `next = Φ x + G0 u0 + G1 u1` for one subsystem. The column loop is outside
/// the row loop so that the rows accumulate as independent FMA chains; each
/// lane sums every row in the same order. With `INPUTS_FIRST` the input terms
/// come first: they do not depend on the state, so the processor computes them
/// while the previous step is still finishing, and the chain from one step's
/// state to the next is only the `N` products `Φ x`. That is what the split
/// path's passes, each over one small subsystem, gain from (3 %, measured);
/// the dense 14-state loop loses 20 % with it and keeps the products first.
#[inline(always)]
pub(super) fn recurrence<
    const W: usize,
    const INPUTS_FIRST: bool,
    const N: usize,
    const M: usize,
>(
    phi: &[[Lanes<W>; N]; N],
    g0: &[[Lanes<W>; M]; N],
    g1: &[[Lanes<W>; M]; N],
    x: &[Lanes<W>; N],
    u0: &[f64; M],
    u1: &[f64; M],
) -> [Lanes<W>; N] {
    let mut next: [Lanes<W>; N] = [[0.0; W]; N];
    if !INPUTS_FIRST {
        products(phi, x, &mut next);
    }
    for j in 0..M {
        for i in 0..N {
            for l in 0..W {
                next[i][l] = g0[i][j][l].mul_add(u0[j], next[i][l]);
            }
        }
    }
    for j in 0..M {
        for i in 0..N {
            for l in 0..W {
                next[i][l] = g1[i][j][l].mul_add(u1[j], next[i][l]);
            }
        }
    }
    if INPUTS_FIRST {
        products(phi, x, &mut next);
    }
    next
}

impl<const W: usize> Stepper<W> for Dense<W> {
    type State = [Lanes<W>; STATES];
    fn rest(&self) -> Self::State {
        [[0.0; W]; STATES]
    }
    #[inline(always)]
    fn advance(&self, x: &Self::State, u0: &[f64; INPUTS], u1: &[f64; INPUTS]) -> Self::State {
        recurrence::<W, false, STATES, INPUTS>(&self.phi, &self.g0, &self.g1, x, u0, u1)
    }
    #[inline(always)]
    fn physical(x: &Self::State) -> [Lanes<W>; STATES] {
        *x
    }
}

/// Left–right symmetric designs: two decoupled subsystems (see [`Split`]),
/// aligned to a cache line like [`Dense`].
#[repr(C, align(64))]
pub(super) struct SplitBatch<const W: usize> {
    sphi: [[Lanes<W>; SYM]; SYM],
    sg0: [[Lanes<W>; 2]; SYM],
    sg1: [[Lanes<W>; 2]; SYM],
    aphi: [[Lanes<W>; ANTI]; ANTI],
    ag0: [[Lanes<W>; 2]; ANTI],
    ag1: [[Lanes<W>; 2]; ANTI],
}

impl<const W: usize> SplitBatch<W> {
    pub(super) fn new(vehicle: &Vehicle, designs: &[Suspension], dt: f64) -> Box<Self> {
        let mut b = Box::new(SplitBatch {
            sphi: [[[0.0; W]; SYM]; SYM],
            sg0: [[[0.0; W]; 2]; SYM],
            sg1: [[[0.0; W]; 2]; SYM],
            aphi: [[[0.0; W]; ANTI]; ANTI],
            ag0: [[[0.0; W]; 2]; ANTI],
            ag1: [[[0.0; W]; 2]; ANTI],
        });
        for lane in 0..W {
            let d = Split::new(vehicle, &designs[lane_design(lane, designs.len())], dt);
            for i in 0..SYM {
                for j in 0..SYM {
                    b.sphi[i][j][lane] = d.sym.0[(i, j)];
                }
                for j in 0..2 {
                    b.sg0[i][j][lane] = d.sym.1[(i, j)];
                    b.sg1[i][j][lane] = d.sym.2[(i, j)];
                }
            }
            for i in 0..ANTI {
                for j in 0..ANTI {
                    b.aphi[i][j][lane] = d.anti.0[(i, j)];
                }
                for j in 0..2 {
                    b.ag0[i][j][lane] = d.anti.1[(i, j)];
                    b.ag1[i][j][lane] = d.anti.2[(i, j)];
                }
            }
        }
        b
    }
}

/// The split inputs `[v_sym front, v_sym rear, v_anti front, v_anti rear]` of a
/// row of wheel heights: what the split path reads instead of the row, computed
/// once per simulator rather than twice per step and batch.
pub(super) fn split_input(u: &[f64; INPUTS]) -> [f64; INPUTS] {
    [
        0.5 * (u[0] + u[1]),
        0.5 * (u[2] + u[3]),
        0.5 * (u[0] - u[1]),
        0.5 * (u[3] - u[2]),
    ]
}

/// The symmetric and antisymmetric halves of a split input row.
#[inline(always)]
pub(super) fn halves(u: &[f64; INPUTS]) -> ([f64; 2], [f64; 2]) {
    ([u[0], u[1]], [u[2], u[3]])
}

/// The axles' symmetric and antisymmetric deflections `(S_f, S_r, A_f, A_r)` of
/// one lane, from the split coordinates.
#[inline(always)]
pub(super) fn split_deflections<const W: usize>(
    geo: &Geometry,
    s: &[Lanes<W>; SYM],
    q: &[Lanes<W>; ANTI],
    l: usize,
) -> [f64; 4] {
    let (c, a, b) = (geo.arms[0].0, geo.arms[0].1, -geo.arms[2].1);
    [
        s[2][l] - s[0][l] + a * s[1][l],
        s[3][l] - s[0][l] - b * s[1][l],
        q[1][l] + c * q[0][l],
        q[2][l] + c * q[0][l],
    ]
}

impl<const W: usize> Stepper<W> for SplitBatch<W> {
    type State = ([Lanes<W>; SYM], [Lanes<W>; ANTI]);

    fn rest(&self) -> Self::State {
        ([[0.0; W]; SYM], [[0.0; W]; ANTI])
    }

    /// The outputs straight from the split coordinates: with `S` the symmetric and
    /// `A` the antisymmetric part of an axle's deflection, `δ = S ± A`, so the sums
    /// of squares are `2(S² + A²)`, the peak is `|S| + |A|`, and the antisymmetric
    /// parts cancel in the heave force.
    #[inline(always)]
    fn observe(
        x: &Self::State,
        springs: &Springs<W>,
        geo: &Geometry,
        u: &[f64; INPUTS],
    ) -> Step<W> {
        let (vs, va) = halves(u);
        let (a, b) = (geo.arms[0].1, -geo.arms[2].1);
        let (s, q) = x;
        let mut st = Step {
            accel: [0.0; W],
            accel2: [0.0; W],
            tire2: [0.0; W],
            angle2: [0.0; W],
            travel2: [0.0; W],
            travel_abs: [0.0; W],
            roll: q[0],
            pitch: s[1],
        };
        for l in 0..W {
            let [sf, sr, af, ar] = split_deflections(geo, s, q, l);
            let sfd = s[6][l] - s[4][l] + a * s[5][l];
            let srd = s[7][l] - s[4][l] - b * s[5][l];
            let force = springs.stiffness[0][l] * sf
                + springs.damping[0][l] * sfd
                + springs.stiffness[2][l] * sr
                + springs.damping[2][l] * srd;
            st.accel[l] = 2.0 * force * geo.inv_sprung_mass;
            st.accel2[l] = st.accel[l] * st.accel[l];
            let (p0, p1, p2, p3) = (
                s[2][l] - vs[0],
                q[1][l] - va[0],
                s[3][l] - vs[1],
                q[2][l] - va[1],
            );
            st.tire2[l] = 2.0 * (p0 * p0 + p1 * p1 + p2 * p2 + p3 * p3);
            st.travel2[l] = 2.0 * (sf * sf + af * af + sr * sr + ar * ar);
            st.travel_abs[l] = peak(sf.abs() + af.abs(), sr.abs() + ar.abs());
            st.angle2[l] = q[0][l] * q[0][l] + s[1][l] * s[1][l];
        }
        st
    }

    #[inline(always)]
    fn travel0(x: &Self::State, geo: &Geometry) -> [f64; 4] {
        let [sf, sr, af, ar] = split_deflections(geo, &x.0, &x.1, 0);
        [sf + af, sf - af, sr - ar, sr + ar]
    }

    #[inline(always)]
    fn advance(&self, x: &Self::State, u0: &[f64; INPUTS], u1: &[f64; INPUTS]) -> Self::State {
        let ((s0, a0), (s1, a1)) = (halves(u0), halves(u1));
        (
            recurrence::<W, false, SYM, 2>(&self.sphi, &self.sg0, &self.sg1, &x.0, &s0, &s1),
            recurrence::<W, false, ANTI, 2>(&self.aphi, &self.ag0, &self.ag1, &x.1, &a0, &a1),
        )
    }

    #[inline(always)]
    fn physical(x: &Self::State) -> [Lanes<W>; STATES] {
        let mut out = [[0.0; W]; STATES];
        for (off, (s, a)) in [(0, (0, 0)), (DOF, (4, 3))] {
            let (s, a) = (&x.0[s..s + 4], &x.1[a..a + 3]);
            for l in 0..W {
                out[off][l] = s[0][l];
                out[off + ROLL][l] = a[0][l];
                out[off + PITCH][l] = s[1][l];
                out[off + WHEEL][l] = s[2][l] + a[1][l];
                out[off + WHEEL + 1][l] = s[2][l] - a[1][l];
                out[off + WHEEL + 2][l] = s[3][l] - a[2][l];
                out[off + WHEEL + 3][l] = s[3][l] + a[2][l];
            }
        }
        out
    }
}

/// The suspension deflection of `wheel` in lane `l` (the paper's spring argument).
#[inline(always)]
pub(super) fn deflection<const W: usize>(
    geo: &Geometry,
    x: &[Lanes<W>; STATES],
    wheel: usize,
    l: usize,
) -> f64 {
    let (s, lv) = geo.arms[wheel];
    x[WHEEL + wheel][l] - x[0][l] + s * x[ROLL][l] + lv * x[PITCH][l]
}

/// The outputs at one sample: accelerations, deflections and their squares.
#[inline(always)]
pub(super) fn observe<const W: usize>(
    springs: &Springs<W>,
    geo: &Geometry,
    x: &[Lanes<W>; STATES],
    u: &[f64; INPUTS],
) -> Step<W> {
    let mut st = Step {
        accel: [0.0; W],
        accel2: [0.0; W],
        tire2: [0.0; W],
        angle2: [0.0; W],
        travel2: [0.0; W],
        travel_abs: [0.0; W],
        roll: x[ROLL],
        pitch: x[PITCH],
    };
    for (wheel, &(s, lv)) in geo.arms.iter().enumerate() {
        let mut delta: Lanes<W> = [0.0; W];
        for l in 0..W {
            delta[l] = deflection(geo, x, wheel, l);
            let rate = x[DOF + WHEEL + wheel][l] - x[DOF][l]
                + s * x[DOF + ROLL][l]
                + lv * x[DOF + PITCH][l];
            st.accel[l] +=
                springs.stiffness[wheel][l] * delta[l] + springs.damping[wheel][l] * rate;
            let tire = x[WHEEL + wheel][l] - u[wheel];
            st.tire2[l] += tire * tire;
            st.travel2[l] += delta[l] * delta[l];
        }
        lanes_abs_max(&mut st.travel_abs, &delta);
    }
    for l in 0..W {
        st.accel[l] *= geo.inv_sprung_mass;
        st.accel2[l] = st.accel[l] * st.accel[l];
        st.angle2[l] = x[ROLL][l] * x[ROLL][l] + x[PITCH][l] * x[PITCH][l];
    }
    st
}

impl<const W: usize> SplitBatch<W> {
    /// One step of the heave–pitch half from split input rows, input terms
    /// first (what the split path's passes gain from, 3 %).
    #[inline(always)]
    pub(super) fn heave_pitch(
        &self,
        s: &[Lanes<W>; SYM],
        u0: &[f64; INPUTS],
        u1: &[f64; INPUTS],
    ) -> [Lanes<W>; SYM] {
        let ((s0, _), (s1, _)) = (halves(u0), halves(u1));
        recurrence::<W, true, SYM, 2>(&self.sphi, &self.sg0, &self.sg1, s, &s0, &s1)
    }

    /// One step of the roll half from split input rows, input terms first.
    #[inline(always)]
    pub(super) fn roll(
        &self,
        q: &[Lanes<W>; ANTI],
        u0: &[f64; INPUTS],
        u1: &[f64; INPUTS],
    ) -> [Lanes<W>; ANTI] {
        let ((_, a0), (_, a1)) = (halves(u0), halves(u1));
        recurrence::<W, true, ANTI, 2>(&self.aphi, &self.ag0, &self.ag1, q, &a0, &a1)
    }
}
