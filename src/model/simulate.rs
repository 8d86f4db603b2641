//! The time loop: several designs advanced together, one per SIMD lane, over
//! the same precomputed wheel inputs, accumulating the paper's metrics.
//!
//! Every lane does exactly the same sequence of correctly rounded IEEE
//! operations (explicit fused multiply-adds, which hardware and the software
//! fallback round identically; no reassociation), so a design's result does
//! not depend on which lane or batch it ran in, on the instruction set the
//! dispatcher picks, or on the number of threads.

use super::comfort::{WkFilter, WK_ORDER};
use super::discrete::Discrete;
use super::metrics::Metrics;
use super::vehicle::{Suspension, Vehicle, DOF, INPUTS, PITCH, ROLL, STATES, WHEEL};

/// Number of designs advanced together by one call of the kernel.
pub const LANES: usize = 8;

type Lanes = [f64; LANES];

/// Up to [`LANES`] discretised designs laid out state-major: `phi[i][j][lane]`.
struct Batch {
    phi: [[Lanes; STATES]; STATES],
    g0: [[Lanes; INPUTS]; STATES],
    g1: [[Lanes; INPUTS]; STATES],
    stiffness: [Lanes; 4],
    damping: [Lanes; 4],
}

impl Batch {
    fn new(vehicle: &Vehicle, designs: &[Suspension], dt: f64) -> Self {
        assert!(!designs.is_empty() && designs.len() <= LANES);
        let mut batch = Batch {
            phi: [[[0.0; LANES]; STATES]; STATES],
            g0: [[[0.0; LANES]; INPUTS]; STATES],
            g1: [[[0.0; LANES]; INPUTS]; STATES],
            stiffness: [[0.0; LANES]; 4],
            damping: [[0.0; LANES]; 4],
        };
        // Unused lanes repeat the first design so that they stay finite.
        for lane in 0..LANES {
            let design = &designs[if lane < designs.len() { lane } else { 0 }];
            let d = Discrete::new(vehicle, design, dt);
            for i in 0..STATES {
                for j in 0..STATES {
                    batch.phi[i][j][lane] = d.phi[(i, j)];
                }
                for j in 0..INPUTS {
                    batch.g0[i][j][lane] = d.g0[(i, j)];
                    batch.g1[i][j][lane] = d.g1[(i, j)];
                }
            }
            for w in 0..4 {
                batch.stiffness[w][lane] = design.stiffness[w];
                batch.damping[w][lane] = design.damping[w];
            }
        }
        batch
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

/// Integrands of one time step, per lane.
#[derive(Clone, Copy)]
struct Step {
    accel: Lanes,
    accel2: Lanes,
    tire2: Lanes,
    angle2: Lanes,
    travel2: Lanes,
    travel_abs: Lanes,
    travel0: [f64; 4],
}

/// The outputs at one sample: accelerations, deflections and their squares.
#[inline(always)]
fn observe(batch: &Batch, geo: &Geometry, x: &[Lanes; STATES], u: &[f64; INPUTS]) -> Step {
    let mut st = Step {
        accel: [0.0; LANES],
        accel2: [0.0; LANES],
        tire2: [0.0; LANES],
        angle2: [0.0; LANES],
        travel2: [0.0; LANES],
        travel_abs: [0.0; LANES],
        travel0: [0.0; 4],
    };
    for (wheel, &(s, lv)) in geo.arms.iter().enumerate() {
        let mut delta: Lanes = [0.0; LANES];
        for l in 0..LANES {
            delta[l] = x[WHEEL + wheel][l] - x[0][l] + s * x[ROLL][l] + lv * x[PITCH][l];
            let rate = x[DOF + WHEEL + wheel][l] - x[DOF][l]
                + s * x[DOF + ROLL][l]
                + lv * x[DOF + PITCH][l];
            st.accel[l] += batch.stiffness[wheel][l] * delta[l] + batch.damping[wheel][l] * rate;
            let tire = x[WHEEL + wheel][l] - u[wheel];
            st.tire2[l] += tire * tire;
            st.travel2[l] += delta[l] * delta[l];
        }
        lanes_abs_max(&mut st.travel_abs, &delta);
        st.travel0[wheel] = delta[0];
    }
    for l in 0..LANES {
        st.accel[l] *= geo.inv_sprung_mass;
        st.accel2[l] = st.accel[l] * st.accel[l];
        st.angle2[l] = x[ROLL][l] * x[ROLL][l] + x[PITCH][l] * x[PITCH][l];
    }
    st
}

/// One step of `x ← Φ x + G0 u_k + G1 u_{k+1}`. The column loop is outside the
/// row loop so that the fourteen rows accumulate as independent chains; each
/// lane still sums every row in the same order.
#[inline(always)]
fn advance(
    batch: &Batch,
    x: &[Lanes; STATES],
    u0: &[f64; INPUTS],
    u1: &[f64; INPUTS],
) -> [Lanes; STATES] {
    let mut next: [Lanes; STATES] = [[0.0; LANES]; STATES];
    for j in 0..STATES {
        let xj = x[j];
        for i in 0..STATES {
            for l in 0..LANES {
                next[i][l] = batch.phi[i][j][l].mul_add(xj[l], next[i][l]);
            }
        }
    }
    for j in 0..INPUTS {
        for i in 0..STATES {
            for l in 0..LANES {
                next[i][l] = batch.g0[i][j][l].mul_add(u0[j], next[i][l]);
            }
        }
    }
    for j in 0..INPUTS {
        for i in 0..STATES {
            for l in 0..LANES {
                next[i][l] = batch.g1[i][j][l].mul_add(u1[j], next[i][l]);
            }
        }
    }
    next
}

/// The Wk filter state after one more sample, and the weighted acceleration.
#[inline(always)]
fn weigh(f: &WkFilter, w: &mut [Lanes; WK_ORDER], prev: Option<&Lanes>, accel: &Lanes) -> Lanes {
    if let Some(prev) = prev {
        let mut next: [Lanes; WK_ORDER] = [[0.0; LANES]; WK_ORDER];
        for i in 0..WK_ORDER {
            for j in 0..WK_ORDER {
                for l in 0..LANES {
                    next[i][l] = f.phi[i][j].mul_add(w[j][l], next[i][l]);
                }
            }
            for l in 0..LANES {
                next[i][l] = f.g0[i].mul_add(prev[l], next[i][l]);
                next[i][l] = f.g1[i].mul_add(accel[l], next[i][l]);
            }
        }
        *w = next;
    }
    let mut y = [0.0; LANES];
    for l in 0..LANES {
        y[l] = f.d * accel[l];
        for (i, wi) in w.iter().enumerate() {
            y[l] = f.c[i].mul_add(wi[l], y[l]);
        }
        y[l] *= y[l];
    }
    y
}

/// The kernel proper; `WK` adds the ISO 2631 filter, `trace` records lane 0.
/// Returns the trapezoidal sums and peaks, and the final step's integrands
/// (whose finiteness tells whether the simulation stayed finite).
#[inline(always)]
fn kernel<const WK: bool>(
    batch: &Batch,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    mut trace: Option<&mut Vec<StepOut>>,
) -> (Sums, Sums) {
    let n = inputs.len();
    let mut x: [Lanes; STATES] = [[0.0; LANES]; STATES];
    let mut sums = Sums::default();
    let mut w: [Lanes; WK_ORDER] = [[0.0; LANES]; WK_ORDER];
    let mut accel_prev: Lanes = [0.0; LANES];
    let mut ends = [Sums::default(); 2];
    for k in 0..n {
        if k > 0 {
            x = advance(batch, &x, &inputs[k - 1], &inputs[k]);
        }
        let st = observe(batch, geo, &x, &inputs[k]);
        let wk2 = if WK {
            let f = wk.expect("the kernel is asked for Wk only with a filter");
            let y = weigh(f, &mut w, (k > 0).then_some(&accel_prev), &st.accel);
            accel_prev = st.accel;
            y
        } else {
            [0.0; LANES]
        };
        for l in 0..LANES {
            sums.accel2[l] += st.accel2[l];
            sums.tire2[l] += st.tire2[l];
            sums.angle2[l] += st.angle2[l];
            sums.travel2[l] += st.travel2[l];
            sums.wk2[l] += wk2[l];
        }
        lanes_abs_max(&mut sums.max_travel, &st.travel_abs);
        lanes_abs_max(&mut sums.max_roll, &x[ROLL]);
        lanes_abs_max(&mut sums.max_pitch, &x[PITCH]);
        if k == 0 || k + 1 == n {
            ends[(k != 0) as usize] = Sums {
                accel2: st.accel2,
                tire2: st.tire2,
                angle2: st.angle2,
                travel2: st.travel2,
                wk2,
                ..Sums::default()
            };
        }
        if let Some(t) = trace.as_deref_mut() {
            t.push(StepOut {
                x: std::array::from_fn(|i| x[i][0]),
                accel: st.accel[0],
                travel: st.travel0,
            });
        }
    }
    // Trapezoidal rule: the end points count half.
    let [first, last] = ends;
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
unsafe fn kernel_avx512<const WK: bool>(
    batch: &Batch,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    trace: Option<&mut Vec<StepOut>>,
) -> (Sums, Sums) {
    kernel::<WK>(batch, geo, inputs, wk, trace)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn kernel_avx2<const WK: bool>(
    batch: &Batch,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    trace: Option<&mut Vec<StepOut>>,
) -> (Sums, Sums) {
    kernel::<WK>(batch, geo, inputs, wk, trace)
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
fn dispatch<const WK: bool>(
    batch: &Batch,
    geo: &Geometry,
    inputs: &[[f64; INPUTS]],
    wk: Option<&WkFilter>,
    trace: Option<&mut Vec<StepOut>>,
) -> (Sums, Sums) {
    match isa() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `isa` picks AVX-512 only when the processor has AVX-512F and FMA.
        Isa::Avx512 => unsafe { kernel_avx512::<WK>(batch, geo, inputs, wk, trace) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `isa` picks AVX2 only when the processor has AVX2 and FMA.
        Isa::Avx2 => unsafe { kernel_avx2::<WK>(batch, geo, inputs, wk, trace) },
        _ => kernel::<WK>(batch, geo, inputs, wk, trace),
    }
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

    fn run(&self, designs: &[Suspension], trace: Option<&mut Vec<StepOut>>) -> Vec<Metrics> {
        let batch = Batch::new(&self.vehicle, designs, self.dt);
        let geo = self.geometry();
        let (sums, last) = match &self.wk {
            Some(f) => dispatch::<true>(&batch, &geo, self.inputs, Some(f), trace),
            None => dispatch::<false>(&batch, &geo, self.inputs, None, trace),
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
            })
            .collect()
    }

    /// Metrics of each design, simulated [`LANES`] at a time on this thread.
    pub fn evaluate(&self, designs: &[Suspension]) -> Vec<Metrics> {
        designs
            .chunks(LANES)
            .flat_map(|chunk| self.run(chunk, None))
            .collect()
    }

    /// Metrics and full time histories of one design.
    pub fn trace(&self, design: &Suspension) -> (Metrics, Trace) {
        let mut steps = Vec::with_capacity(self.inputs.len());
        let metrics = self
            .run(std::slice::from_ref(design), Some(&mut steps))
            .remove(0);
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
