//! The time loop: several designs advanced together, one per SIMD lane, over
//! the same precomputed wheel inputs, accumulating the paper's metrics.
//!
//! Every lane does exactly the same sequence of correctly rounded IEEE
//! operations (explicit fused multiply-adds, which hardware and the software
//! fallback round identically; no reassociation), so a design's result does
//! not depend on which lane or batch it ran in, on the instruction set the
//! dispatcher picks, or on the number of threads.

// Lane loops (`for l in 0..LANES`) index several arrays at once on purpose:
// that is the shape LLVM turns into one vector instruction per line.
#![allow(clippy::needless_range_loop)]

use super::comfort::{WkFilter, WK_ORDER};
use super::discrete::{is_symmetric, Discrete, Split, ANTI, SYM};
use super::metrics::Metrics;
use super::vehicle::{Suspension, Vehicle, DOF, INPUTS, PITCH, ROLL, STATES, WHEEL};

/// Number of designs advanced together by one call of the kernel.
pub const LANES: usize = 8;

type Lanes = [f64; LANES];

/// Spring and damper values of each lane, which the outputs need.
#[repr(C, align(64))]
struct Springs {
    stiffness: [Lanes; 4],
    damping: [Lanes; 4],
}

impl Springs {
    fn new(designs: &[Suspension]) -> Self {
        let mut s = Springs {
            stiffness: [[0.0; LANES]; 4],
            damping: [[0.0; LANES]; 4],
        };
        for lane in 0..LANES {
            let d = &designs[lane_design(lane, designs.len())];
            for w in 0..4 {
                s.stiffness[w][lane] = d.stiffness[w];
                s.damping[w][lane] = d.damping[w];
            }
        }
        s
    }
}

/// The design a lane runs: unused lanes repeat the first, so that they stay finite.
fn lane_design(lane: usize, n: usize) -> usize {
    if lane < n {
        lane
    } else {
        0
    }
}

/// Advances a batch of designs one step and shows their physical state.
///
/// The matrices live in the stepper and the state is a value the kernel keeps
/// in registers: nothing in the time loop goes through memory but the inputs
/// and the matrices' loads.
trait Stepper {
    /// The batch's state in the stepper's own coordinates.
    type State: Copy;
    /// The state at rest (every design starts in static equilibrium).
    fn rest(&self) -> Self::State;
    /// `x ← Φ x + G0 u_k + G1 u_{k+1}` in the stepper's own coordinates (and
    /// inputs: the split path reads [`split_input`] rows).
    fn advance(&self, x: &Self::State, u0: &[f64; INPUTS], u1: &[f64; INPUTS]) -> Self::State;
    /// The state in the paper's coordinates `[q; q̇]`.
    fn physical(x: &Self::State) -> [Lanes; STATES];
    /// The outputs at the current sample, whose road heights are `u`.
    #[inline(always)]
    fn observe(x: &Self::State, springs: &Springs, geo: &Geometry, u: &[f64; INPUTS]) -> Step {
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
struct Dense {
    phi: [[Lanes; STATES]; STATES],
    g0: [[Lanes; INPUTS]; STATES],
    g1: [[Lanes; INPUTS]; STATES],
}

impl Dense {
    fn new(vehicle: &Vehicle, designs: &[Suspension], dt: f64) -> Box<Self> {
        let mut b = Box::new(Dense {
            phi: [[[0.0; LANES]; STATES]; STATES],
            g0: [[[0.0; LANES]; INPUTS]; STATES],
            g1: [[[0.0; LANES]; INPUTS]; STATES],
        });
        for lane in 0..LANES {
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
fn products<const N: usize>(phi: &[[Lanes; N]; N], x: &[Lanes; N], next: &mut [Lanes; N]) {
    for j in 0..N {
        let xj = x[j];
        for i in 0..N {
            for l in 0..LANES {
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
fn recurrence<const INPUTS_FIRST: bool, const N: usize, const M: usize>(
    phi: &[[Lanes; N]; N],
    g0: &[[Lanes; M]; N],
    g1: &[[Lanes; M]; N],
    x: &[Lanes; N],
    u0: &[f64; M],
    u1: &[f64; M],
) -> [Lanes; N] {
    let mut next: [Lanes; N] = [[0.0; LANES]; N];
    if !INPUTS_FIRST {
        products(phi, x, &mut next);
    }
    for j in 0..M {
        for i in 0..N {
            for l in 0..LANES {
                next[i][l] = g0[i][j][l].mul_add(u0[j], next[i][l]);
            }
        }
    }
    for j in 0..M {
        for i in 0..N {
            for l in 0..LANES {
                next[i][l] = g1[i][j][l].mul_add(u1[j], next[i][l]);
            }
        }
    }
    if INPUTS_FIRST {
        products(phi, x, &mut next);
    }
    next
}

impl Stepper for Dense {
    type State = [Lanes; STATES];
    fn rest(&self) -> Self::State {
        [[0.0; LANES]; STATES]
    }
    #[inline(always)]
    fn advance(&self, x: &Self::State, u0: &[f64; INPUTS], u1: &[f64; INPUTS]) -> Self::State {
        recurrence::<false, STATES, INPUTS>(&self.phi, &self.g0, &self.g1, x, u0, u1)
    }
    #[inline(always)]
    fn physical(x: &Self::State) -> [Lanes; STATES] {
        *x
    }
}

/// Left–right symmetric designs: two decoupled subsystems (see [`Split`]),
/// aligned to a cache line like [`Dense`].
#[repr(C, align(64))]
struct SplitBatch {
    sphi: [[Lanes; SYM]; SYM],
    sg0: [[Lanes; 2]; SYM],
    sg1: [[Lanes; 2]; SYM],
    aphi: [[Lanes; ANTI]; ANTI],
    ag0: [[Lanes; 2]; ANTI],
    ag1: [[Lanes; 2]; ANTI],
}

impl SplitBatch {
    fn new(vehicle: &Vehicle, designs: &[Suspension], dt: f64) -> Box<Self> {
        let mut b = Box::new(SplitBatch {
            sphi: [[[0.0; LANES]; SYM]; SYM],
            sg0: [[[0.0; LANES]; 2]; SYM],
            sg1: [[[0.0; LANES]; 2]; SYM],
            aphi: [[[0.0; LANES]; ANTI]; ANTI],
            ag0: [[[0.0; LANES]; 2]; ANTI],
            ag1: [[[0.0; LANES]; 2]; ANTI],
        });
        for lane in 0..LANES {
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
fn split_input(u: &[f64; INPUTS]) -> [f64; INPUTS] {
    [
        0.5 * (u[0] + u[1]),
        0.5 * (u[2] + u[3]),
        0.5 * (u[0] - u[1]),
        0.5 * (u[3] - u[2]),
    ]
}

/// The symmetric and antisymmetric halves of a split input row.
#[inline(always)]
fn halves(u: &[f64; INPUTS]) -> ([f64; 2], [f64; 2]) {
    ([u[0], u[1]], [u[2], u[3]])
}

/// The axles' symmetric and antisymmetric deflections `(S_f, S_r, A_f, A_r)` of
/// one lane, from the split coordinates.
#[inline(always)]
fn split_deflections(geo: &Geometry, s: &[Lanes; SYM], q: &[Lanes; ANTI], l: usize) -> [f64; 4] {
    let (c, a, b) = (geo.arms[0].0, geo.arms[0].1, -geo.arms[2].1);
    [
        s[2][l] - s[0][l] + a * s[1][l],
        s[3][l] - s[0][l] - b * s[1][l],
        q[1][l] + c * q[0][l],
        q[2][l] + c * q[0][l],
    ]
}

impl Stepper for SplitBatch {
    type State = ([Lanes; SYM], [Lanes; ANTI]);

    fn rest(&self) -> Self::State {
        ([[0.0; LANES]; SYM], [[0.0; LANES]; ANTI])
    }

    /// The outputs straight from the split coordinates: with `S` the symmetric and
    /// `A` the antisymmetric part of an axle's deflection, `δ = S ± A`, so the sums
    /// of squares are `2(S² + A²)`, the peak is `|S| + |A|`, and the antisymmetric
    /// parts cancel in the heave force.
    #[inline(always)]
    fn observe(x: &Self::State, springs: &Springs, geo: &Geometry, u: &[f64; INPUTS]) -> Step {
        let (vs, va) = halves(u);
        let (a, b) = (geo.arms[0].1, -geo.arms[2].1);
        let (s, q) = x;
        let mut st = Step {
            accel: [0.0; LANES],
            accel2: [0.0; LANES],
            tire2: [0.0; LANES],
            angle2: [0.0; LANES],
            travel2: [0.0; LANES],
            travel_abs: [0.0; LANES],
            roll: q[0],
            pitch: s[1],
        };
        for l in 0..LANES {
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
            st.travel_abs[l] = (sf.abs() + af.abs()).max(sr.abs() + ar.abs());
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
            recurrence::<false, SYM, 2>(&self.sphi, &self.sg0, &self.sg1, &x.0, &s0, &s1),
            recurrence::<false, ANTI, 2>(&self.aphi, &self.ag0, &self.ag1, &x.1, &a0, &a1),
        )
    }

    #[inline(always)]
    fn physical(x: &Self::State) -> [Lanes; STATES] {
        let mut out = [[0.0; LANES]; STATES];
        for (off, (s, a)) in [(0, (0, 0)), (DOF, (4, 3))] {
            let (s, a) = (&x.0[s..s + 4], &x.1[a..a + 3]);
            for l in 0..LANES {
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

/// Sums and peaks the kernel accumulates per lane; [`Metrics`] is made from them.
#[derive(Debug, Clone, Copy, Default)]
struct Sums {
    accel2: Lanes,
    tire2: Lanes,
    angle2: Lanes,
    travel2: Lanes,
    wk2: Lanes,
    max_travel: Lanes,
    max_roll: Lanes,
    max_pitch: Lanes,
}

/// One time step's outputs of lane 0, as the trace records them.
#[derive(Debug, Clone, Copy)]
struct StepOut {
    x: [f64; STATES],
    accel: f64,
    travel: [f64; 4],
}

/// Time histories of one design: what the report's figures 3–5 plot.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    /// Time of each sample in s.
    pub time: Vec<f64>,
    /// Road height under each wheel (1 FL, 2 FR, 3 RR, 4 RL) in m.
    pub road: [Vec<f64>; 4],
    /// Body heave displacement `x_c` in m.
    pub heave: Vec<f64>,
    /// Roll angle `θx` in rad.
    pub roll: Vec<f64>,
    /// Pitch angle `θy` in rad.
    pub pitch: Vec<f64>,
    /// Body vertical acceleration `ẍ_c` in m/s².
    pub accel: Vec<f64>,
    /// Tire deflection `x_wi − x_ri` of each wheel in m.
    pub tire_deflection: [Vec<f64>; 4],
    /// Suspension deflection of each wheel (the paper's spring argument) in m.
    pub suspension_deflection: [Vec<f64>; 4],
}

/// Lever arms of the four wheels, shared by every lane.
struct Geometry {
    arms: [(f64, f64); 4],
    inv_sprung_mass: f64,
}

#[inline(always)]
fn lanes_abs_max(acc: &mut Lanes, v: &Lanes) {
    for l in 0..LANES {
        acc[l] = acc[l].max(v[l].abs());
    }
}

/// The larger of two values, as `f64::max` gives them for the non-negative
/// sums of absolute values the peak travel compares.
#[inline(always)]
fn peak(a: f64, b: f64) -> f64 {
    a.max(b)
}

/// Integrands of one time step, per lane.
#[derive(Clone, Copy)]
struct Step {
    accel: Lanes,
    accel2: Lanes,
    tire2: Lanes,
    angle2: Lanes,
    travel2: Lanes,
    travel_abs: Lanes,
    roll: Lanes,
    pitch: Lanes,
}

/// The suspension deflection of `wheel` in lane `l` (the paper's spring argument).
#[inline(always)]
fn deflection(geo: &Geometry, x: &[Lanes; STATES], wheel: usize, l: usize) -> f64 {
    let (s, lv) = geo.arms[wheel];
    x[WHEEL + wheel][l] - x[0][l] + s * x[ROLL][l] + lv * x[PITCH][l]
}

/// The outputs at one sample: accelerations, deflections and their squares.
#[inline(always)]
fn observe(springs: &Springs, geo: &Geometry, x: &[Lanes; STATES], u: &[f64; INPUTS]) -> Step {
    let mut st = Step {
        accel: [0.0; LANES],
        accel2: [0.0; LANES],
        tire2: [0.0; LANES],
        angle2: [0.0; LANES],
        travel2: [0.0; LANES],
        travel_abs: [0.0; LANES],
        roll: x[ROLL],
        pitch: x[PITCH],
    };
    for (wheel, &(s, lv)) in geo.arms.iter().enumerate() {
        let mut delta: Lanes = [0.0; LANES];
        for l in 0..LANES {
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
    for l in 0..LANES {
        st.accel[l] *= geo.inv_sprung_mass;
        st.accel2[l] = st.accel[l] * st.accel[l];
        st.angle2[l] = x[ROLL][l] * x[ROLL][l] + x[PITCH][l] * x[PITCH][l];
    }
    st
}

/// The Wk filter's (shifted, modal) state after one more sample, and the
/// squared weighted acceleration. The first sample sets the state at rest,
/// `z_0 = −g1 a_0`; each later one advances the four 2×2 blocks, whose input
/// term comes first as it does not depend on the state.
#[inline(always)]
fn weigh(f: &WkFilter, z: &mut [Lanes; WK_ORDER], prev: Option<&Lanes>, accel: &Lanes) -> Lanes {
    if let Some(prev) = prev {
        let mut next: [Lanes; WK_ORDER] = [[0.0; LANES]; WK_ORDER];
        for (b, &[p00, p01, p10, p11]) in f.blocks.iter().enumerate() {
            let (r, s) = (2 * b, 2 * b + 1);
            for l in 0..LANES {
                next[r][l] = p01.mul_add(z[s][l], p00.mul_add(z[r][l], f.h[r] * prev[l]));
                next[s][l] = p11.mul_add(z[s][l], p10.mul_add(z[r][l], f.h[s] * prev[l]));
            }
        }
        *z = next;
    } else {
        for i in 0..WK_ORDER {
            for l in 0..LANES {
                z[i][l] = -f.g1[i] * accel[l];
            }
        }
    }
    let mut y = [0.0; LANES];
    for l in 0..LANES {
        y[l] = ((z[0][l] + z[2][l]) + (z[4][l] + z[6][l])) + f.e * accel[l];
        y[l] *= y[l];
    }
    y
}

/// What the time loop carries from one sample to the next besides the state.
struct Accumulator {
    sums: Sums,
    w: [Lanes; WK_ORDER],
    accel_prev: Lanes,
}

impl Accumulator {
    /// One sample's outputs (advancing to it first when `k > 0`), added to the
    /// sums; returns the sample's integrands.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn sample<const WK: bool, const TRACE: bool, S: Stepper>(
        &mut self,
        k: usize,
        x: &mut S::State,
        stepper: &S,
        springs: &Springs,
        geo: &Geometry,
        inputs: &[[f64; INPUTS]],
        wk: Option<&WkFilter>,
        trace: &mut Vec<StepOut>,
    ) -> Sums {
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
            [0.0; LANES]
        };
        let sums = &mut self.sums;
        for l in 0..LANES {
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
            ..Sums::default()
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
fn kernel<const WK: bool, const TRACE: bool, S: Stepper>(
    stepper: &S,
    springs: &Springs,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    trace: &mut Vec<StepOut>,
) -> (Sums, Sums) {
    let n = inputs.len();
    let mut acc = Accumulator {
        sums: Sums::default(),
        w: [[0.0; LANES]; WK_ORDER],
        accel_prev: [0.0; LANES],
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
    for l in 0..LANES {
        sums.accel2[l] -= 0.5 * (first.accel2[l] + last.accel2[l]);
        sums.tire2[l] -= 0.5 * (first.tire2[l] + last.tire2[l]);
        sums.angle2[l] -= 0.5 * (first.angle2[l] + last.angle2[l]);
        sums.travel2[l] -= 0.5 * (first.travel2[l] + last.travel2[l]);
        sums.wk2[l] -= 0.5 * (first.wk2[l] + last.wk2[l]);
    }
    (sums, last)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,fma")]
unsafe fn kernel_avx512<const WK: bool, const TRACE: bool, S: Stepper>(
    stepper: &S,
    springs: &Springs,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    trace: &mut Vec<StepOut>,
) -> (Sums, Sums) {
    kernel::<WK, TRACE, S>(stepper, springs, geo, inputs, wk, trace)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn kernel_avx2<const WK: bool, const TRACE: bool, S: Stepper>(
    stepper: &S,
    springs: &Springs,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    trace: &mut Vec<StepOut>,
) -> (Sums, Sums) {
    kernel::<WK, TRACE, S>(stepper, springs, geo, inputs, wk, trace)
}

/// The instruction sets the kernel can run with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// AVX-512F with FMA: eight lanes per instruction.
    Avx512,
    /// AVX2 with FMA: four lanes per instruction.
    Avx2,
    /// Portable code; `mul_add` may be a library call.
    Portable,
}

/// The instruction set the kernel uses: the widest this processor has, unless
/// `SUSPENSION_LAB_ISA` names a narrower one (`avx2`, `portable`), which tests
/// and benchmarks use to show every path gives the same bits.
pub fn isa() -> Isa {
    static CHOICE: std::sync::OnceLock<Isa> = std::sync::OnceLock::new();
    *CHOICE.get_or_init(|| {
        let wanted = std::env::var("SUSPENSION_LAB_ISA").unwrap_or_default();
        #[cfg(target_arch = "x86_64")]
        {
            let fma = std::is_x86_feature_detected!("fma");
            let avx512 = fma && std::is_x86_feature_detected!("avx512f");
            let avx2 = fma && std::is_x86_feature_detected!("avx2");
            match wanted.as_str() {
                "portable" => Isa::Portable,
                "avx2" if avx2 => Isa::Avx2,
                _ if avx512 && wanted != "avx2" => Isa::Avx512,
                _ if avx2 => Isa::Avx2,
                _ => Isa::Portable,
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let _ = wanted;
            Isa::Portable
        }
    })
}

/// Runs the kernel with the instruction set [`isa`] chose. The variants differ
/// only in vector width and in whether `mul_add` is one instruction or an
/// equally rounded library call, never in the result.
fn dispatch<const WK: bool, const TRACE: bool, S: Stepper>(
    stepper: &S,
    springs: &Springs,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    trace: &mut Vec<StepOut>,
) -> (Sums, Sums) {
    match isa() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `isa` picks AVX-512 only when the processor has AVX-512F and FMA.
        Isa::Avx512 => unsafe {
            kernel_avx512::<WK, TRACE, S>(stepper, springs, geo, inputs, wk, trace)
        },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `isa` picks AVX2 only when the processor has AVX2 and FMA.
        Isa::Avx2 => unsafe {
            kernel_avx2::<WK, TRACE, S>(stepper, springs, geo, inputs, wk, trace)
        },
        _ => kernel::<WK, TRACE, S>(stepper, springs, geo, inputs, wk, trace),
    }
}

/// Runs one batch with its stepper, with or without the Wk filter and the trace.
fn run_batch<S: Stepper>(
    stepper: &S,
    springs: &Springs,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    trace: Option<&mut Vec<StepOut>>,
) -> (Sums, Sums) {
    let (s, g, i) = (stepper, springs, geo);
    match (wk.is_some(), trace) {
        (true, Some(t)) => dispatch::<true, true, S>(s, g, i, inputs, wk, t),
        (false, Some(t)) => dispatch::<false, true, S>(s, g, i, inputs, wk, t),
        (true, None) => dispatch::<true, false, S>(s, g, i, inputs, wk, &mut Vec::new()),
        (false, None) => dispatch::<false, false, S>(s, g, i, inputs, wk, &mut Vec::new()),
    }
}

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
fn split_passes<const WK: bool>(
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
            let ((s0, _), (s1, _)) = (halves(&inputs[k - 1]), halves(&inputs[k]));
            s = recurrence::<true, SYM, 2>(&batch.sphi, &batch.sg0, &batch.sg1, &s, &s0, &s1);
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
            let ((_, a0), (_, a1)) = (halves(&inputs[k - 1]), halves(&inputs[k]));
            q = recurrence::<true, ANTI, 2>(&batch.aphi, &batch.ag0, &batch.ag1, &q, &a0, &a1);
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

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,fma")]
unsafe fn split_passes_avx512<const WK: bool>(
    batch: &SplitBatch,
    springs: &Springs,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    peaks: &mut Vec<[Lanes; 2]>,
    accels: &mut Vec<Lanes>,
) -> (Sums, Sums) {
    split_passes::<WK>(batch, springs, geo, inputs, wk, peaks, accels)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn split_passes_avx2<const WK: bool>(
    batch: &SplitBatch,
    springs: &Springs,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    peaks: &mut Vec<[Lanes; 2]>,
    accels: &mut Vec<Lanes>,
) -> (Sums, Sums) {
    split_passes::<WK>(batch, springs, geo, inputs, wk, peaks, accels)
}

/// Runs [`split_passes`] with the instruction set [`isa`] chose, with or
/// without the Wk filter, and a buffer for the peaks kept per thread.
fn run_split(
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

/// Simulates designs of one vehicle over one set of precomputed wheel inputs.
///
/// Holds everything that does not depend on the design, so that evaluating a
/// design costs one discretisation and one pass of the time loop.
#[derive(Debug, Clone)]
pub struct Simulator<'a> {
    vehicle: Vehicle,
    dt: f64,
    inputs: &'a [[f64; INPUTS]],
    /// The inputs as the split path reads them, one [`split_input`] row per sample.
    split: Vec<[f64; INPUTS]>,
    wk: Option<WkFilter>,
}

impl<'a> Simulator<'a> {
    /// A simulator for `vehicle` stepping at `dt` over `inputs` (one row per
    /// sample, `inputs[k]` at time `k·dt`); `with_wk` also computes the ISO 2631
    /// weighted acceleration, at some extra cost per step.
    pub fn new(vehicle: Vehicle, dt: f64, inputs: &'a [[f64; INPUTS]], with_wk: bool) -> Self {
        assert!(inputs.len() >= 2, "a simulation needs at least two samples");
        Simulator {
            vehicle,
            dt,
            inputs,
            split: inputs.iter().map(split_input).collect(),
            wk: with_wk.then(|| WkFilter::new(dt)),
        }
    }

    /// The simulated duration `T` in s.
    pub fn duration(&self) -> f64 {
        (self.inputs.len() - 1) as f64 * self.dt
    }

    fn geometry(&self) -> Geometry {
        Geometry {
            arms: std::array::from_fn(|w| self.vehicle.lever_arms(w)),
            inv_sprung_mass: 1.0 / self.vehicle.sprung_mass,
        }
    }

    /// Simulates up to [`LANES`] designs that are all symmetric (`split`) or not.
    fn run(
        &self,
        designs: &[Suspension],
        split: bool,
        trace: Option<&mut Vec<StepOut>>,
    ) -> Vec<Metrics> {
        let springs = Springs::new(designs);
        let geo = self.geometry();
        let wk = self.wk.as_ref();
        let (sums, last) = if split && trace.is_none() {
            run_split(
                &SplitBatch::new(&self.vehicle, designs, self.dt),
                &springs,
                &geo,
                &self.split,
                wk,
            )
        } else if split {
            run_batch(
                &*SplitBatch::new(&self.vehicle, designs, self.dt),
                &springs,
                &geo,
                &self.split,
                wk,
                trace,
            )
        } else {
            run_batch(
                &*Dense::new(&self.vehicle, designs, self.dt),
                &springs,
                &geo,
                self.inputs,
                wk,
                trace,
            )
        };
        let scale = self.dt / self.duration();
        (0..designs.len())
            .map(|l| {
                let rms = |s: f64| (s * scale).max(0.0).sqrt();
                let finite = [
                    sums.accel2[l],
                    sums.tire2[l],
                    sums.angle2[l],
                    sums.travel2[l],
                    sums.wk2[l],
                    last.accel2[l],
                ]
                .iter()
                .all(|v| v.is_finite());
                Metrics {
                    j1: rms(sums.accel2[l]),
                    j2: rms(sums.tire2[l]),
                    j3: rms(sums.angle2[l]),
                    rms_suspension_travel: rms(sums.travel2[l]),
                    wk_accel: if self.wk.is_some() {
                        rms(sums.wk2[l])
                    } else {
                        f64::NAN
                    },
                    max_suspension_travel: sums.max_travel[l],
                    max_roll: sums.max_roll[l],
                    max_pitch: sums.max_pitch[l],
                    finite,
                }
                .or_nan_if_diverged()
            })
            .collect()
    }

    /// Metrics of each design, simulated [`LANES`] at a time on this thread.
    ///
    /// Left–right symmetric designs take the split path and the others the dense
    /// one; which path a design takes depends on the design alone, never on the
    /// others in its batch, so its result is the same in any batch.
    pub fn evaluate(&self, designs: &[Suspension]) -> Vec<Metrics> {
        let mut out: Vec<Option<Metrics>> = vec![None; designs.len()];
        for split in [true, false] {
            let idx: Vec<usize> = (0..designs.len())
                .filter(|&i| is_symmetric(&self.vehicle, &designs[i]) == split)
                .collect();
            for chunk in idx.chunks(LANES) {
                let batch: Vec<Suspension> = chunk.iter().map(|&i| designs[i]).collect();
                for (&i, m) in chunk.iter().zip(self.run(&batch, split, None)) {
                    out[i] = Some(m);
                }
            }
        }
        out.into_iter()
            .map(|m| m.expect("every design simulated"))
            .collect()
    }

    /// Metrics of each design through the dense 14-state path only: the reference
    /// the split path is tested against.
    pub fn evaluate_dense(&self, designs: &[Suspension]) -> Vec<Metrics> {
        designs
            .chunks(LANES)
            .flat_map(|c| self.run(c, false, None))
            .collect()
    }

    /// Metrics (those [`Simulator::evaluate`] gives) and full time histories of one design.
    pub fn trace(&self, design: &Suspension) -> (Metrics, Trace) {
        let mut steps = Vec::with_capacity(self.inputs.len());
        let split = is_symmetric(&self.vehicle, design);
        self.run(std::slice::from_ref(design), split, Some(&mut steps));
        // The traced loop sums a split design's outputs in another order than
        // the two passes do; the metrics returned are `evaluate`'s, to the bit.
        let metrics = self.evaluate(std::slice::from_ref(design)).remove(0);
        let mut t = Trace::default();
        for (k, (s, u)) in steps.iter().zip(self.inputs).enumerate() {
            t.time.push(k as f64 * self.dt);
            t.heave.push(s.x[0]);
            t.roll.push(s.x[ROLL]);
            t.pitch.push(s.x[PITCH]);
            t.accel.push(s.accel);
            for w in 0..4 {
                t.road[w].push(u[w]);
                t.tire_deflection[w].push(s.x[WHEEL + w] - u[w]);
                t.suspension_deflection[w].push(s.travel[w]);
            }
        }
        (metrics, t)
    }
}
