//! The time loop: several designs advanced together, one per SIMD lane, over
//! the same precomputed wheel inputs, accumulating the paper's metrics.
//!
//! Every lane does exactly the same sequence of correctly rounded IEEE
//! operations (explicit fused multiply-adds, which hardware and the software
//! fallback round identically; no reassociation), so a design's result does
//! not depend on which lane or batch it ran in, on the instruction set the
//! dispatcher picks, or on the number of threads.

// Lane loops (`for l in 0..W`) index several arrays at once on purpose:
// that is the shape LLVM turns into one vector instruction per line.
#![allow(clippy::needless_range_loop)]

use super::comfort::{WkFilter, WK_ORDER};
use super::discrete::{is_symmetric, Discrete, Split, ANTI, SYM};
use super::metrics::Metrics;
use super::vehicle::{Suspension, Vehicle, DOF, INPUTS, PITCH, ROLL, STATES, WHEEL};

/// Number of designs advanced together by one call of the kernel.
pub const LANES: usize = 8;

/// One value per lane of a sub-batch of `W` designs: a kernel's vector.
type Lanes<const W: usize> = [f64; W];

/// Spring and damper values of each lane, which the outputs need.
#[repr(C, align(64))]
struct Springs<const W: usize> {
    stiffness: [Lanes<W>; 4],
    damping: [Lanes<W>; 4],
}

impl<const W: usize> Springs<W> {
    fn new(designs: &[Suspension]) -> Self {
        let mut s = Springs {
            stiffness: [[0.0; W]; 4],
            damping: [[0.0; W]; 4],
        };
        for lane in 0..W {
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

/// Defines `$avx512` and `$avx2`: `$inner` compiled for AVX-512F or AVX2 with
/// FMA, so that its lane loops become vector instructions and `mul_add` one
/// instruction each. Callers check [`isa`] first; the variants differ in vector
/// width only, never in the result.
macro_rules! isa_variants {
    ($avx512:ident, $avx2:ident => $inner:ident::<$($p:ident),*> [$($generics:tt)*]
     ($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f,fma")]
        unsafe fn $avx512<$($generics)*>($($arg: $ty),*) -> $ret {
            $inner::<$($p),*>($($arg),*)
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn $avx2<$($generics)*>($($arg: $ty),*) -> $ret {
            $inner::<$($p),*>($($arg),*)
        }
    };
}

mod extended;
pub mod general;
mod kernel;
mod nonlinear;
mod passes;
mod steppers;

use kernel::run_batch;
use passes::run_split;
use steppers::*;

/// Sums and peaks the kernel accumulates per lane; [`Metrics`] is made from them.
#[derive(Debug, Clone, Copy)]
struct Sums<const W: usize> {
    accel2: Lanes<W>,
    tire2: Lanes<W>,
    angle2: Lanes<W>,
    travel2: Lanes<W>,
    wk2: Lanes<W>,
    max_travel: Lanes<W>,
    max_roll: Lanes<W>,
    max_pitch: Lanes<W>,
}

impl<const W: usize> Sums<W> {
    /// Every sum and peak zero: where the kernel starts.
    fn zero() -> Self {
        let z = [0.0; W];
        Sums {
            accel2: z,
            tire2: z,
            angle2: z,
            travel2: z,
            wk2: z,
            max_travel: z,
            max_roll: z,
            max_pitch: z,
        }
    }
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
    /// Roll acceleration `θ̈x` in rad/s² (from the state: what a point off
    /// the centre of gravity feels besides the heave).
    pub roll_accel: Vec<f64>,
    /// Pitch acceleration `θ̈y` in rad/s².
    pub pitch_accel: Vec<f64>,
    /// The vertical acceleration of each seat with its own mass (its name
    /// and the mass's acceleration), m/s²; empty for a car without one.
    pub seat_masses: Vec<(String, Vec<f64>)>,
}

impl Trace {
    /// The vertical acceleration an occupant of `seat` feels: the seat
    /// mass's for a seat with its own mass, the point's on the body otherwise.
    pub fn seat_accel(&self, seat: &crate::seats::Seat) -> Vec<f64> {
        if seat.has_mass() {
            if let Some((_, a)) = self.seat_masses.iter().find(|(n, _)| n == seat.name()) {
                return a.clone();
            }
        }
        self.point_accel(seat.x, seat.y)
    }

    /// The vertical acceleration of the point `(x, y)` on the body (m from
    /// the centre of gravity, x forward, y to the left), which moves
    /// `x_c − y·θx − x·θy`.
    pub fn point_accel(&self, x: f64, y: f64) -> Vec<f64> {
        self.accel
            .iter()
            .zip(&self.roll_accel)
            .zip(&self.pitch_accel)
            .map(|((a, r), p)| a - y * r - x * p)
            .collect()
    }
}

/// Lever arms of the four wheels, shared by every lane.
struct Geometry {
    arms: [(f64, f64); 4],
    inv_sprung_mass: f64,
}

/// `acc ← max(acc, |v|)` lane by lane. Written as a comparison, which is one
/// instruction, rather than `f64::max`, whose NaN rule costs two more: the
/// results are the same, as `acc` starts at 0 and only ever takes a non-NaN
/// `|v|` (a NaN `|v|` leaves it, as `f64::max` does).
#[inline(always)]
fn lanes_abs_max<const W: usize>(acc: &mut Lanes<W>, v: &Lanes<W>) {
    for l in 0..W {
        let a = v[l].abs();
        acc[l] = if a > acc[l] { a } else { acc[l] };
    }
}

/// The larger of two non-negative sums of absolute values, as one comparison.
/// Where `f64::max` would differ (one of them NaN), a deflection is NaN, its
/// square makes the travel's sum NaN and the design counts as diverged either way.
#[inline(always)]
fn peak(a: f64, b: f64) -> f64 {
    if b > a {
        b
    } else {
        a
    }
}

/// Integrands of one time step, per lane.
#[derive(Clone, Copy)]
struct Step<const W: usize> {
    accel: Lanes<W>,
    accel2: Lanes<W>,
    tire2: Lanes<W>,
    angle2: Lanes<W>,
    travel2: Lanes<W>,
    travel_abs: Lanes<W>,
    roll: Lanes<W>,
    pitch: Lanes<W>,
}

/// The Wk filter's (shifted, modal) state after one more sample, and the
/// squared weighted acceleration. The first sample sets the state at rest,
/// `z_0 = −g1 a_0`; each later one advances the four 2×2 blocks, whose input
/// term comes first as it does not depend on the state.
#[inline(always)]
fn weigh<const W: usize>(
    f: &WkFilter,
    z: &mut [Lanes<W>; WK_ORDER],
    prev: Option<&Lanes<W>>,
    accel: &Lanes<W>,
) -> Lanes<W> {
    if let Some(prev) = prev {
        let mut next: [Lanes<W>; WK_ORDER] = [[0.0; W]; WK_ORDER];
        for (b, &[p00, p01, p10, p11]) in f.blocks.iter().enumerate() {
            let (r, s) = (2 * b, 2 * b + 1);
            for l in 0..W {
                next[r][l] = p01.mul_add(z[s][l], p00.mul_add(z[r][l], f.h[r] * prev[l]));
                next[s][l] = p11.mul_add(z[s][l], p10.mul_add(z[r][l], f.h[s] * prev[l]));
            }
        }
        *z = next;
    } else {
        for i in 0..WK_ORDER {
            for l in 0..W {
                z[i][l] = -f.g1[i] * accel[l];
            }
        }
    }
    let mut y = [0.0; W];
    for l in 0..W {
        y[l] = ((z[0][l] + z[2][l]) + (z[4][l] + z[6][l])) + f.e * accel[l];
        y[l] *= y[l];
    }
    y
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
    /// With the extended metrics: the vehicle as written, against whose
    /// design position a load's extra sag is measured, and the Wk filter
    /// for the seats.
    extended: Option<(Vehicle, WkFilter)>,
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
            extended: None,
        }
    }

    /// The same simulator measuring the [`crate::Extended`] metrics too (the
    /// tyres, the travel from the design position, the seats where the
    /// vehicle has any), in a pass of their own; `reference` is the vehicle
    /// as written, whose design position a load's extra sag counts from
    /// (the simulated vehicle itself when there is no load).
    pub fn with_extended(mut self, reference: Vehicle) -> Self {
        self.extended = Some((reference, WkFilter::new(self.dt)));
        self
    }

    /// The extended metrics of up to `W` designs.
    fn extended_lanes<const W: usize>(&self, designs: &[Suspension]) -> Vec<crate::Extended> {
        let (reference, wk) = self
            .extended
            .as_ref()
            .expect("asked with the extended metrics");
        let dense = Dense::<W>::new(&self.vehicle, designs, self.dt);
        let setup = extended::Setup::<W>::new(&self.vehicle, reference, designs);
        let e = extended::run::<W>(&dense, &setup, &self.geometry(), self.inputs, wk, self.dt);
        e[..designs.len()].to_vec()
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

    /// Simulates up to [`LANES`] designs that are all symmetric (`split`) or not,
    /// in sub-batches as wide as the instruction set's vectors: eight lanes with
    /// AVX-512, four with AVX2 (whose sixteen registers then hold a subsystem's
    /// state and its next step, where eight lanes spilled them every step).
    /// A lane's arithmetic does not depend on the width, so neither do the bits.
    fn run(
        &self,
        designs: &[Suspension],
        split: bool,
        trace: Option<&mut Vec<StepOut>>,
    ) -> Vec<Metrics> {
        match isa() {
            Isa::Avx512 => self.run_width::<8>(designs, split, trace),
            _ => self.run_width::<4>(designs, split, trace),
        }
    }

    /// [`Simulator::run`] in sub-batches of `W` designs.
    fn run_width<const W: usize>(
        &self,
        designs: &[Suspension],
        split: bool,
        mut trace: Option<&mut Vec<StepOut>>,
    ) -> Vec<Metrics> {
        designs
            .chunks(W)
            .flat_map(|c| self.run_lanes::<W>(c, split, trace.as_deref_mut()))
            .collect()
    }

    /// Simulates up to `W` designs in one call of a kernel.
    fn run_lanes<const W: usize>(
        &self,
        designs: &[Suspension],
        split: bool,
        trace: Option<&mut Vec<StepOut>>,
    ) -> Vec<Metrics> {
        // The rates the kernel's forces use are those at the wheel, as the
        // matrices' (`Vehicle::damping_stiffness`).
        let springs = if self.vehicle.motion_ratio.is_one() {
            Springs::<W>::new(designs)
        } else {
            let at: Vec<Suspension> = designs.iter().map(|d| self.vehicle.at_wheel(d)).collect();
            Springs::<W>::new(&at)
        };
        let geo = self.geometry();
        let wk = self.wk.as_ref();
        let (sums, last) = if split && trace.is_none() {
            run_split(
                &SplitBatch::<W>::new(&self.vehicle, designs, self.dt),
                &springs,
                &geo,
                &self.split,
                wk,
            )
        } else if split {
            run_batch(
                &*SplitBatch::<W>::new(&self.vehicle, designs, self.dt),
                &springs,
                &geo,
                &self.split,
                wk,
                trace,
            )
        } else {
            run_batch(
                &*Dense::<W>::new(&self.vehicle, designs, self.dt),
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
                    extended: crate::Extended::NONE,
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
        if self.vehicle.seats.has_dofs() {
            return designs.iter().map(|d| self.general(d).0).collect();
        }
        // A nonlinear design (the car's elements, or its own split dampers)
        // takes the nonlinear kernel, batched with the others like it; the
        // rest the linear kernels (a lane's result does not depend on its batch).
        if designs.iter().any(|d| self.vehicle.nonlinear_for(d)) {
            let (nonlinear, linear): (Vec<usize>, Vec<usize>) =
                (0..designs.len()).partition(|&i| self.vehicle.nonlinear_for(&designs[i]));
            let mut out = vec![Metrics::nan(); designs.len()];
            let batch: Vec<Suspension> = nonlinear.iter().map(|&i| designs[i]).collect();
            for (&i, m) in nonlinear.iter().zip(self.nonlinear(&batch)) {
                out[i] = m;
            }
            let batch: Vec<Suspension> = linear.iter().map(|&i| designs[i]).collect();
            for (&i, m) in linear.iter().zip(self.evaluate(&batch)) {
                out[i] = m;
            }
            return out;
        }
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
        let mut out: Vec<Metrics> = out
            .into_iter()
            .map(|m| m.expect("every design simulated"))
            .collect();
        if self.extended.is_some() {
            for (chunk, ms) in designs.chunks(LANES).zip(out.chunks_mut(LANES)) {
                let e = match isa() {
                    Isa::Avx512 => self.extended_lanes::<8>(chunk),
                    _ => chunk
                        .chunks(4)
                        .flat_map(|c| self.extended_lanes::<4>(c))
                        .collect(),
                };
                for (m, e) in ms.iter_mut().zip(e) {
                    if m.finite {
                        m.extended = e;
                    }
                }
            }
        }
        out
    }

    /// Metrics of nonlinear designs on a car without seat masses, by the
    /// nonlinear kernel in sub-batches as wide as the instruction set's vectors.
    fn nonlinear(&self, designs: &[Suspension]) -> Vec<Metrics> {
        let params = nonlinear::Params::new(&self.vehicle);
        match isa() {
            Isa::Avx512 => designs
                .chunks(8)
                .flat_map(|c| self.nonlinear_lanes::<8>(&params, c))
                .collect(),
            _ => designs
                .chunks(4)
                .flat_map(|c| self.nonlinear_lanes::<4>(&params, c))
                .collect(),
        }
    }

    /// Up to `W` nonlinear designs in one call of the nonlinear kernel.
    fn nonlinear_lanes<const W: usize>(
        &self,
        params: &nonlinear::Params,
        designs: &[Suspension],
    ) -> Vec<Metrics> {
        let reference = self.extended.as_ref().map_or(&self.vehicle, |e| &e.0);
        let seat_filter = self.extended.as_ref().map(|e| &e.1);
        let b = nonlinear::Batch::<W>::new(&self.vehicle, reference, designs, self.dt);
        let m = nonlinear::run::<W>(
            &b,
            params,
            self.inputs,
            self.wk.as_ref(),
            seat_filter,
            self.dt,
        );
        m[..designs.len()].to_vec()
    }

    /// Metrics of each design by the general path, whatever the car: what a
    /// car with a seat mass or a nonlinear element takes, and on one without,
    /// the reference the kernels are held against (tested within rounding).
    pub fn evaluate_general(&self, designs: &[Suspension]) -> Vec<Metrics> {
        designs.iter().map(|d| self.general(d).0).collect()
    }

    /// A design on a car the kernels cannot hold: its metrics and its
    /// response, by the general path ([`general`]), which holds the seats'
    /// own degrees of freedom and the nonlinear elements.
    fn general(&self, design: &Suspension) -> (Metrics, Trace) {
        let t = general::trace(&self.vehicle, design, self.inputs, self.dt);
        let m = general::metrics(
            &self.vehicle,
            design,
            &t,
            self.dt,
            self.wk.is_some(),
            self.extended.as_ref().map(|e| &e.0),
        );
        (m, t)
    }

    /// Metrics of each design through the dense 14-state path only: the reference
    /// the split path is tested against.
    pub fn evaluate_dense(&self, designs: &[Suspension]) -> Vec<Metrics> {
        if designs
            .iter()
            .any(|d| self.vehicle.needs_general_path_for(d))
        {
            return self.evaluate(designs);
        }
        designs
            .chunks(LANES)
            .flat_map(|c| self.run(c, false, None))
            .collect()
    }

    /// Metrics (those [`Simulator::evaluate`] gives) and full time histories of one design.
    pub fn trace(&self, design: &Suspension) -> (Metrics, Trace) {
        if self.vehicle.needs_general_path_for(design) {
            // The figures' response from the general path, the metrics
            // `evaluate`'s to the bit (the kernel's, within rounding of it).
            let (_, t) = self.general(design);
            return (self.evaluate(std::slice::from_ref(design)).remove(0), t);
        }
        let mut steps = Vec::with_capacity(self.inputs.len());
        let split = is_symmetric(&self.vehicle, design);
        self.run(std::slice::from_ref(design), split, Some(&mut steps));
        // The traced loop sums a split design's outputs in another order than
        // the two passes do; the metrics returned are `evaluate`'s, to the bit.
        let metrics = self.evaluate(std::slice::from_ref(design)).remove(0);
        let mut t = Trace::default();
        // The body's angular accelerations from the state, M q̈ = −K q − C q̇
        // on the roll and pitch rows (the road enters the wheel rows only).
        let (c, kk) = self.vehicle.damping_stiffness(design);
        let angular = |x: &[f64; STATES], row: usize, inertia: f64| -> f64 {
            let mut f = 0.0;
            for j in 0..DOF {
                f -= kk[(row, j)] * x[j] + c[(row, j)] * x[DOF + j];
            }
            f / inertia
        };
        for (k, (s, u)) in steps.iter().zip(self.inputs).enumerate() {
            t.roll_accel
                .push(angular(&s.x, ROLL, self.vehicle.roll_inertia));
            t.pitch_accel
                .push(angular(&s.x, PITCH, self.vehicle.pitch_inertia));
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Road heights with some roll in them, so that both subsystems move.
    fn inputs() -> Vec<[f64; INPUTS]> {
        (0..3000)
            .map(|k| {
                let t = k as f64 * 1e-3;
                let h = |f: f64, p: f64| 0.01 * (std::f64::consts::TAU * f * t + p).sin();
                [h(1.3, 0.0), h(1.1, 0.4), h(1.3, 1.2), h(0.9, 2.0)]
            })
            .collect()
    }

    /// Six designs: symmetric ones for the split path, then asymmetric ones
    /// for the dense path, with no two alike.
    fn designs(symmetric: bool) -> Vec<Suspension> {
        (0..6)
            .map(|i| {
                let f = i as f64 / 6.0;
                let mut s = Suspension::front_rear(
                    20_000.0 + 30_000.0 * f,
                    50_000.0 - 20_000.0 * f,
                    1_000.0 + 3_000.0 * f,
                    2_500.0,
                );
                if !symmetric {
                    s.stiffness[1] *= 1.1 + 0.01 * i as f64;
                    s.damping[3] *= 0.9;
                }
                s
            })
            .collect()
    }

    /// The bits of every metric.
    fn bits(m: &[Metrics]) -> Vec<[u64; crate::Metric::COUNT]> {
        m.iter().map(|m| m.values().map(f64::to_bits)).collect()
    }

    /// A sub-batch's width (eight lanes for AVX-512, four for AVX2) changes no
    /// bit of any design, on either path, with and without the Wk filter.
    #[test]
    fn every_sub_batch_width_gives_the_same_bits() {
        let u = inputs();
        for wk in [false, true] {
            let sim = Simulator::new(Vehicle::default(), 1e-3, &u, wk);
            for symmetric in [true, false] {
                let d = designs(symmetric);
                assert_eq!(is_symmetric(&sim.vehicle, &d[1]), symmetric);
                let four = sim.run_width::<4>(&d, symmetric, None);
                assert!(four.iter().all(|m| m.finite));
                let four = bits(&four);
                let eight = bits(&sim.run_width::<8>(&d, symmetric, None));
                let two = bits(&sim.run_width::<2>(&d, symmetric, None));
                assert_eq!(eight, four, "wk {wk}, symmetric {symmetric}");
                assert_eq!(eight, two, "wk {wk}, symmetric {symmetric}");
            }
        }
    }
}
