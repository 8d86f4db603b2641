//! The paper's vehicle: parameters, the suspension design, and the 7-DOF
//! mass, damping and stiffness matrices with their 14-state state space.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Number of mechanical degrees of freedom: body heave, roll, pitch, four wheels.
pub const DOF: usize = 7;
/// Number of states: the seven displacements followed by their velocities.
pub const STATES: usize = 2 * DOF;
/// Number of road inputs: one height under each wheel.
pub const INPUTS: usize = 4;

/// Index of the body heave `x_c` in the displacement vector.
pub const HEAVE: usize = 0;
/// Index of the roll angle `θx` in the displacement vector.
pub const ROLL: usize = 1;
/// Index of the pitch angle `θy` in the displacement vector.
pub const PITCH: usize = 2;
/// Index of wheel 1's displacement; wheel i (1-based) is at `WHEEL + i - 1`.
pub const WHEEL: usize = 3;

/// Vehicle parameters of the full-car model; the defaults are the paper's values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Vehicle {
    /// Sprung (body) mass `M_c` in kg.
    pub sprung_mass: f64,
    /// Unsprung mass of each wheel `M_wi` in kg.
    pub unsprung_mass: f64,
    /// Body moment of inertia about the longitudinal x axis (roll) `J_x` in kg·m².
    pub roll_inertia: f64,
    /// Body moment of inertia about the lateral y axis (pitch) `J_y` in kg·m².
    pub pitch_inertia: f64,
    /// Distance from the centre of gravity to the front axle `a` in m.
    pub a: f64,
    /// Distance from the centre of gravity to the rear axle `b` in m.
    pub b: f64,
    /// Distance from the centre of gravity to the left wheels `c` in m.
    pub c: f64,
    /// Distance from the centre of gravity to the right wheels `d` in m.
    pub d: f64,
    /// Tire stiffness `K_Ti` in N/m, the same at every wheel.
    pub tire_stiffness: f64,
    /// Forward speed `v` in m/s.
    pub speed: f64,
    /// Anti-roll bars, one per axle: a spring between the axle's left and
    /// right suspension compressions (none by default).
    #[serde(skip_serializing_if = "AntiRollBar::is_none")]
    pub anti_roll_bar: AntiRollBar,
    /// Each axle's motion ratio, wheel travel to spring travel (1 by
    /// default): the design's springs and dampers act at the wheel with
    /// their rates times its square.
    #[serde(skip_serializing_if = "MotionRatio::is_one")]
    pub motion_ratio: MotionRatio,
    /// Where occupants sit: points on the body whose comfort is reported
    /// (none by default).
    #[serde(skip_serializing_if = "crate::seats::Seats::is_empty")]
    pub seats: crate::seats::Seats,
    /// The dampers' bump/rebound split (symmetric, linear, by default).
    #[serde(skip_serializing_if = "Dampers::is_linear")]
    pub dampers: Dampers,
    /// Bump stops at every wheel (none by default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bump_stops: Option<BumpStops>,
    /// Rebound stops at every wheel, the same form resisting extension
    /// (none by default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rebound_stops: Option<BumpStops>,
    /// How the tyres touch the road (two-sided, linear, by default).
    #[serde(skip_serializing_if = "Tyres::is_linear")]
    pub tyres: Tyres,
}

/// The dampers' asymmetry and curve: a design's damping `c` is the mean of
/// the bump and the rebound coefficients, `c_bump = 2c/(1+r)`,
/// `c_rebound = 2rc/(1+r)` (rebound is extension, the wheel moving away
/// from the body); a digressive curve keeps that coefficient up to its
/// direction's `knee` velocity and `high_speed_ratio` times it above.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Dampers {
    /// Rebound over bump coefficient, `r`; 1 is the paper's linear damper.
    pub rebound_ratio: f64,
    /// The knee velocity of a digressive curve, m/s (one number for both
    /// directions, or `{bump, rebound}`); none: linear in velocity.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub knee: Option<PerDirection>,
    /// The slope above the knee over the slope below it (1 is linear, below
    /// 1 digressive), per direction as `knee`; given with `knee` only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub high_speed_ratio: Option<PerDirection>,
}

impl Default for Dampers {
    fn default() -> Self {
        Dampers {
            rebound_ratio: 1.0,
            knee: None,
            high_speed_ratio: None,
        }
    }
}

impl Dampers {
    /// True for the symmetric damper linear in velocity.
    pub fn is_linear(&self) -> bool {
        self.rebound_ratio == 1.0 && self.knee.is_none() && self.high_speed_ratio.is_none()
    }

    /// The damper's force at compression rate `rate` (positive in bump) for
    /// a mean coefficient `c` split into `(c_bump, c_rebound)` factors.
    pub fn force(&self, split: (f64, f64), c: f64, rate: f64) -> f64 {
        let bump = rate > 0.0;
        let coefficient = c * if bump { split.0 } else { split.1 };
        match (self.knee, self.high_speed_ratio) {
            (Some(knee), Some(ratio)) => {
                let (v_k, h) = if bump {
                    (knee.bump(), ratio.bump())
                } else {
                    (knee.rebound(), ratio.rebound())
                };
                let a = rate.abs();
                let mag = if a <= v_k { a } else { v_k + h * (a - v_k) };
                coefficient * mag.copysign(rate)
            }
            _ => coefficient * rate,
        }
    }
}

/// A damper parameter given for both directions at once or for each.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PerDirection {
    /// The same in bump and in rebound.
    Both(f64),
    /// `{bump, rebound}`.
    Each {
        /// In bump (compression).
        bump: f64,
        /// In rebound (extension).
        rebound: f64,
    },
}

impl PerDirection {
    /// Its value in bump.
    pub fn bump(self) -> f64 {
        match self {
            PerDirection::Both(v) => v,
            PerDirection::Each { bump, .. } => bump,
        }
    }

    /// Its value in rebound.
    pub fn rebound(self) -> f64 {
        match self {
            PerDirection::Both(v) => v,
            PerDirection::Each { rebound, .. } => rebound,
        }
    }
}

/// A travel stop at every wheel: as a bump stop a force
/// `k·max(0, compression − clearance)` resisting compression, as a rebound
/// stop `k·max(0, extension − clearance)` resisting extension, both from the
/// design position (a load's extra sag counted).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BumpStops {
    /// Compression from the design position at which the stop is met, m.
    pub clearance: f64,
    /// Its stiffness, N/m.
    pub stiffness: f64,
}

/// How a tyre touches the road.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Contact {
    /// The paper's linear spring: it pulls on the road as it pushes.
    #[default]
    TwoSided,
    /// A tyre that never pulls: its force is never below zero, the wheel
    /// leaves the road instead.
    OneSided,
}

/// The tyres' contact with the road.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Tyres {
    /// Two-sided (linear) or one-sided.
    pub contact: Contact,
}

impl Tyres {
    /// True for the two-sided (linear) tyre.
    pub fn is_linear(&self) -> bool {
        self.contact == Contact::TwoSided
    }
}

/// The motion ratio of each axle: a design's spring and damper rates act at
/// the wheel as their rate times the ratio squared.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotionRatio {
    /// The front axle's ratio.
    pub front: f64,
    /// The rear axle's ratio.
    pub rear: f64,
}

impl Default for MotionRatio {
    fn default() -> Self {
        MotionRatio {
            front: 1.0,
            rear: 1.0,
        }
    }
}

impl MotionRatio {
    /// True for the default, springs at the wheels.
    pub fn is_one(&self) -> bool {
        self.front == 1.0 && self.rear == 1.0
    }
}

/// An anti-roll bar's stiffness per axle, N/m: it adds the energy
/// `½·k·(δ_left − δ_right)²` at its axle (δ the suspension compression), so
/// it resists roll and leaves heave and pitch alone.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AntiRollBar {
    /// The front axle's bar, N/m.
    pub front: f64,
    /// The rear axle's bar, N/m.
    pub rear: f64,
}

impl AntiRollBar {
    /// True when there is no bar at either axle.
    pub fn is_none(&self) -> bool {
        self.front == 0.0 && self.rear == 0.0
    }
}

impl Default for Vehicle {
    fn default() -> Self {
        Vehicle {
            sprung_mass: 1500.0,
            unsprung_mass: 40.0,
            roll_inertia: 500.0,
            pitch_inertia: 2000.0,
            a: 1.6,
            b: 2.2,
            c: 1.0,
            d: 1.0,
            tire_stiffness: 200_000.0,
            speed: 15.0,
            anti_roll_bar: AntiRollBar::default(),
            motion_ratio: MotionRatio::default(),
            seats: crate::seats::Seats::default(),
            dampers: Dampers::default(),
            bump_stops: None,
            rebound_stops: None,
            tyres: Tyres::default(),
        }
    }
}

impl Vehicle {
    /// Wheelbase `a + b` in m: how far behind the front wheels the rear wheels run.
    pub fn wheelbase(&self) -> f64 {
        self.a + self.b
    }

    /// The range each parameter must lie in, with its unit: wide enough for
    /// any road vehicle from a go-kart to a truck, narrow enough that no value
    /// makes a time grid, a frequency grid or a matrix degenerate (a speed
    /// below 1 mm/s is no speed: a stationary road's frequency grid would
    /// need more points than memory holds).
    pub const RANGES: [(&'static str, f64, f64, &'static str); 10] = [
        ("sprung_mass", 1.0, 1e6, "kg"),
        ("unsprung_mass", 0.1, 1e5, "kg"),
        ("roll_inertia", 1e-2, 1e7, "kg·m²"),
        ("pitch_inertia", 1e-2, 1e7, "kg·m²"),
        ("a", 1e-2, 100.0, "m"),
        ("b", 1e-2, 100.0, "m"),
        ("c", 1e-2, 100.0, "m"),
        ("d", 1e-2, 100.0, "m"),
        ("tire_stiffness", 100.0, 1e9, "N/m"),
        ("speed", 1e-3, 1e3, "m/s"),
    ];

    /// Checks that every parameter is finite, positive and within
    /// [`Vehicle::RANGES`], naming the first that is not and what was expected.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        let values = [
            self.sprung_mass,
            self.unsprung_mass,
            self.roll_inertia,
            self.pitch_inertia,
            self.a,
            self.b,
            self.c,
            self.d,
            self.tire_stiffness,
            self.speed,
        ];
        for (name, value) in [
            ("motion_ratio.front", self.motion_ratio.front),
            ("motion_ratio.rear", self.motion_ratio.rear),
        ] {
            if !(value.is_finite() && (0.1..=10.0).contains(&value)) {
                return Err((
                    name,
                    format!("expected a motion ratio from 0.1 to 10, got {value}"),
                ));
            }
        }
        for (name, value) in [
            ("anti_roll_bar.front", self.anti_roll_bar.front),
            ("anti_roll_bar.rear", self.anti_roll_bar.rear),
        ] {
            if !(value.is_finite() && (0.0..=1e9).contains(&value)) {
                return Err((
                    name,
                    format!("expected a bar stiffness from 0 to 1e9 N/m, got {value}"),
                ));
            }
        }
        let r = self.dampers.rebound_ratio;
        if !(r.is_finite() && (0.1..=10.0).contains(&r)) {
            return Err((
                "dampers.rebound_ratio",
                format!("expected a rebound-to-bump ratio from 0.1 to 10, got {r}"),
            ));
        }
        match (self.dampers.knee, self.dampers.high_speed_ratio) {
            (None, None) => {}
            (Some(knee), Some(ratio)) => {
                for (name, v) in [
                    ("dampers.knee", knee.bump()),
                    ("dampers.knee", knee.rebound()),
                ] {
                    if !(v.is_finite() && v > 0.0 && v <= 10.0) {
                        return Err((
                            name,
                            format!("expected a knee velocity above 0 and at most 10 m/s, got {v}"),
                        ));
                    }
                }
                for (name, v) in [
                    ("dampers.high_speed_ratio", ratio.bump()),
                    ("dampers.high_speed_ratio", ratio.rebound()),
                ] {
                    if !(v.is_finite() && (0.0..=10.0).contains(&v)) {
                        return Err((
                            name,
                            format!("expected a slope ratio from 0 to 10 (below 1 digressive), got {v}"),
                        ));
                    }
                }
            }
            (Some(_), None) => {
                return Err((
                    "dampers.high_speed_ratio",
                    "expected with `dampers.knee`: the slope above the knee over the slope below it".into(),
                ))
            }
            (None, Some(_)) => {
                return Err((
                    "dampers.knee",
                    "expected with `dampers.high_speed_ratio`: the velocity where the slope changes, m/s".into(),
                ))
            }
        }
        for (stop, keys) in [
            (
                self.bump_stops,
                ("bump_stops.clearance", "bump_stops.stiffness"),
            ),
            (
                self.rebound_stops,
                ("rebound_stops.clearance", "rebound_stops.stiffness"),
            ),
        ] {
            let Some(b) = stop else { continue };
            if !(b.clearance.is_finite() && (0.0..=1.0).contains(&b.clearance)) {
                return Err((
                    keys.0,
                    format!("expected a clearance from 0 to 1 m, got {}", b.clearance),
                ));
            }
            if !(b.stiffness.is_finite() && b.stiffness > 0.0 && b.stiffness <= 1e9) {
                return Err((
                    keys.1,
                    format!(
                        "expected a stiffness above 0 and at most 1e9 N/m, got {}",
                        b.stiffness
                    ),
                ));
            }
        }
        for ((name, lo, hi, unit), value) in Self::RANGES.into_iter().zip(values) {
            if !(value.is_finite() && (lo..=hi).contains(&value)) {
                return Err((
                    name,
                    format!("expected a finite positive number from {lo:e} to {hi:e} {unit}, got {value}"),
                ));
            }
        }
        Ok(())
    }

    /// Lateral and longitudinal lever arms `(s_i, l_i)` of wheel i (0-based), so that
    /// its suspension deflection is `x_wi − x_c + s_i·θx + l_i·θy` as in the paper.
    pub fn lever_arms(&self, wheel: usize) -> (f64, f64) {
        match wheel {
            0 => (self.c, self.a),   // front left
            1 => (-self.d, self.a),  // front right
            2 => (-self.d, -self.b), // rear right
            _ => (self.c, -self.b),  // rear left
        }
    }

    /// Row vector `G_i` with `δ_i = G_i · q`: wheel i's suspension deflection as a
    /// function of the seven displacements.
    pub fn deflection_row(&self, wheel: usize) -> SVector<f64, DOF> {
        let (s, l) = self.lever_arms(wheel);
        let mut g = SVector::<f64, DOF>::zeros();
        g[HEAVE] = -1.0;
        g[ROLL] = s;
        g[PITCH] = l;
        g[WHEEL + wheel] = 1.0;
        g
    }

    /// Mass matrix `M`: diagonal in body heave, roll, pitch and the four wheels.
    pub fn mass_matrix(&self) -> SMatrix<f64, DOF, DOF> {
        let mut m = SMatrix::<f64, DOF, DOF>::zeros();
        m[(HEAVE, HEAVE)] = self.sprung_mass;
        m[(ROLL, ROLL)] = self.roll_inertia;
        m[(PITCH, PITCH)] = self.pitch_inertia;
        for w in 0..4 {
            m[(WHEEL + w, WHEEL + w)] = self.unsprung_mass;
        }
        m
    }

    /// The first nonlinear element the vehicle has, by its spec key
    /// (`dampers.rebound_ratio`, `dampers.knee`, `bump_stops`,
    /// `rebound_stops`, `tyres.contact`), if any: with one the time loop is
    /// the general path's nonlinear one.
    pub fn nonlinear(&self) -> Option<&'static str> {
        if self.dampers.rebound_ratio != 1.0 {
            Some("dampers.rebound_ratio")
        } else if !self.dampers.is_linear() {
            Some("dampers.knee")
        } else if self.bump_stops.is_some() {
            Some("bump_stops")
        } else if self.rebound_stops.is_some() {
            Some("rebound_stops")
        } else if !self.tyres.is_linear() {
            Some("tyres.contact")
        } else {
            None
        }
    }

    /// True when the kernels cannot hold the car: a seat with its own mass
    /// or a nonlinear element; it then takes the general path.
    pub fn needs_general_path(&self) -> bool {
        self.seats.has_dofs() || self.nonlinear().is_some()
    }

    /// Each axle's rebound ratio for a design: its own where the ratios are
    /// design variables, the vehicle's otherwise.
    pub fn rebound_ratios(&self, design: &Suspension) -> [f64; 2] {
        design
            .rebound_ratio
            .unwrap_or([self.dampers.rebound_ratio; 2])
    }

    /// True when a design on this car is nonlinear: the car has a
    /// nonlinear element, or the design's own rebound ratios split its dampers.
    pub fn nonlinear_for(&self, design: &Suspension) -> bool {
        self.nonlinear().is_some() || self.rebound_ratios(design) != [1.0, 1.0]
    }

    /// The car the linear tools describe: symmetric dampers linear in
    /// velocity at the design's mean damping, two-sided tyres and no stops
    /// (its seats, bars and everything else as they are).
    pub fn linearised(&self) -> Vehicle {
        Vehicle {
            dampers: Dampers::default(),
            bump_stops: None,
            rebound_stops: None,
            tyres: Tyres::default(),
            ..*self
        }
    }

    /// True when a design on this car needs the general path: the car does,
    /// or the design's own rebound ratios split its dampers.
    pub fn needs_general_path_for(&self, design: &Suspension) -> bool {
        self.needs_general_path() || self.rebound_ratios(design) != [1.0, 1.0]
    }

    /// The anti-roll bars a design runs with: its own where they are design
    /// variables, the vehicle's otherwise.
    pub fn bars(&self, design: &Suspension) -> AntiRollBar {
        design.anti_roll_bar.unwrap_or(self.anti_roll_bar)
    }

    /// A design's springs and dampers as they act at the wheels: each rate
    /// times its axle's motion ratio squared (the design itself where the
    /// ratios are 1).
    pub fn at_wheel(&self, design: &Suspension) -> Suspension {
        if self.motion_ratio.is_one() {
            return *design;
        }
        let (f, r) = (
            self.motion_ratio.front.powi(2),
            self.motion_ratio.rear.powi(2),
        );
        let m = [f, f, r, r];
        Suspension {
            stiffness: std::array::from_fn(|w| design.stiffness[w] * m[w]),
            damping: std::array::from_fn(|w| design.damping[w] * m[w]),
            anti_roll_bar: design.anti_roll_bar,
            rebound_ratio: design.rebound_ratio,
        }
    }

    /// Damping `C` and stiffness `K` matrices of `M q̈ + C q̇ + K q = K_T E u`.
    ///
    /// Each suspension contributes `B_i G_iᵀ G_i` and `K_i G_iᵀ G_i` (its rates
    /// at the wheel, [`Vehicle::at_wheel`]), which is the paper's equations
    /// collected term by term; the tires add `K_T` on each wheel.
    pub fn damping_stiffness(
        &self,
        design: &Suspension,
    ) -> (SMatrix<f64, DOF, DOF>, SMatrix<f64, DOF, DOF>) {
        let design = &self.at_wheel(design);
        let mut c = SMatrix::<f64, DOF, DOF>::zeros();
        let mut k = SMatrix::<f64, DOF, DOF>::zeros();
        for w in 0..4 {
            let g = self.deflection_row(w);
            let ggt = g * g.transpose();
            c += ggt * design.damping[w];
            k += ggt * design.stiffness[w];
            k[(WHEEL + w, WHEEL + w)] += self.tire_stiffness;
        }
        // Each axle's bar: ½·k·(δ_left − δ_right)², left wheels 1 (FL) and 4 (RL).
        let bars = self.bars(design);
        for (bar, left, right) in [(bars.front, 0, 1), (bars.rear, 3, 2)] {
            if bar != 0.0 {
                let g = self.deflection_row(left) - self.deflection_row(right);
                k += g * g.transpose() * bar;
            }
        }
        (c, k)
    }

    /// Continuous-time state space `ẋ = A x + B u` with `x = [q; q̇]` and `u` the four
    /// road heights (wheels 1 front-left, 2 front-right, 3 rear-right, 4 rear-left).
    pub fn state_space(
        &self,
        design: &Suspension,
    ) -> (SMatrix<f64, STATES, STATES>, SMatrix<f64, STATES, INPUTS>) {
        let (c, k) = self.damping_stiffness(design);
        let m = self.mass_matrix();
        // M is diagonal and positive (validated), so its inverse is exact elementwise.
        let minv = SMatrix::<f64, DOF, DOF>::from_diagonal(&m.diagonal().map(|v| 1.0 / v));
        let mut a = SMatrix::<f64, STATES, STATES>::zeros();
        a.fixed_view_mut::<DOF, DOF>(0, DOF)
            .copy_from(&SMatrix::<f64, DOF, DOF>::identity());
        a.fixed_view_mut::<DOF, DOF>(DOF, 0).copy_from(&(-minv * k));
        a.fixed_view_mut::<DOF, DOF>(DOF, DOF)
            .copy_from(&(-minv * c));
        let mut b = SMatrix::<f64, STATES, INPUTS>::zeros();
        for w in 0..4 {
            b[(DOF + WHEEL + w, w)] = self.tire_stiffness / self.unsprung_mass;
        }
        (a, b)
    }
}

/// One suspension design: spring stiffness (N/m) and damping (Ns/m) at each wheel,
/// in the wheel order 1 front-left, 2 front-right, 3 rear-right, 4 rear-left.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Suspension {
    /// Spring stiffness `K_Si` of each wheel in N/m.
    pub stiffness: [f64; 4],
    /// Damping coefficient `B_Si` of each wheel in Ns/m.
    pub damping: [f64; 4],
    /// The design's anti-roll bars, when they are design variables; `None`
    /// keeps the vehicle's ([`Vehicle::bars`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub anti_roll_bar: Option<AntiRollBar>,
    /// The design's rebound ratios, front and rear, when they are design
    /// variables; `None` keeps the vehicle's `dampers.rebound_ratio`
    /// ([`Vehicle::rebound_ratios`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rebound_ratio: Option<[f64; 2]>,
}

impl Suspension {
    /// The same spring and damper at every wheel.
    pub fn uniform(stiffness: f64, damping: f64) -> Self {
        Suspension {
            stiffness: [stiffness; 4],
            damping: [damping; 4],
            anti_roll_bar: None,
            rebound_ratio: None,
        }
    }

    /// Front pair and rear pair, as the paper optimises them.
    pub fn front_rear(kf: f64, kr: f64, bf: f64, br: f64) -> Self {
        Suspension {
            stiffness: [kf, kf, kr, kr],
            damping: [bf, bf, br, br],
            anti_roll_bar: None,
            rebound_ratio: None,
        }
    }

    /// The paper's baseline: 35 000 N/m and 1 500 Ns/m at every wheel.
    pub fn baseline() -> Self {
        Suspension::uniform(35_000.0, 1_500.0)
    }

    /// The paper's selected design: 27 800 / 32 150 N/m and 3 650 / 4 050 Ns/m.
    pub fn paper_optimized() -> Self {
        Suspension::front_rear(27_800.0, 32_150.0, 3_650.0, 4_050.0)
    }

    /// Checks that every spring and damper value is finite and positive, a
    /// design's own bars finite and from 0 to 1e9 N/m and its own rebound
    /// ratios from 0.1 to 10.
    pub fn validate(&self) -> Result<(), String> {
        for (i, v) in self.stiffness.iter().enumerate() {
            if !(v.is_finite() && *v > 0.0) {
                return Err(format!(
                    "stiffness of wheel {} must be a positive number, got {v}",
                    i + 1
                ));
            }
        }
        for (i, v) in self.damping.iter().enumerate() {
            if !(v.is_finite() && *v > 0.0) {
                return Err(format!(
                    "damping of wheel {} must be a positive number, got {v}",
                    i + 1
                ));
            }
        }
        if let Some(r) = self.rebound_ratio {
            for (axle, v) in [("front", r[0]), ("rear", r[1])] {
                if !(v.is_finite() && (0.1..=10.0).contains(&v)) {
                    return Err(format!(
                        "the {axle} rebound ratio must be from 0.1 to 10, got {v}"
                    ));
                }
            }
        }
        if let Some(bars) = self.anti_roll_bar {
            for (axle, v) in [("front", bars.front), ("rear", bars.rear)] {
                if !(v.is_finite() && (0.0..=1e9).contains(&v)) {
                    return Err(format!(
                        "the {axle} anti-roll bar must be from 0 to 1e9 N/m, got {v}"
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bar_adds_roll_stiffness_only() {
        // With the wheels held, the body's roll stiffness is Σ k·y² of the
        // springs plus each bar's k·(c + d)²; heave, pitch and their coupling
        // are the springs' alone, and so is every static load.
        let plain = Vehicle {
            c: 0.8,
            d: 0.7,
            ..Vehicle::default()
        };
        let barred = Vehicle {
            anti_roll_bar: AntiRollBar {
                front: 25_000.0,
                rear: 12_000.0,
            },
            ..plain
        };
        let design = Suspension::front_rear(30_000.0, 36_000.0, 2_000.0, 2_000.0);
        let (_, k0) = plain.damping_stiffness(&design);
        let (_, k1) = barred.damping_stiffness(&design);
        let track2 = (0.8f64 + 0.7).powi(2);
        let want =
            30_000.0 * (0.64 + 0.49) + 36_000.0 * (0.64 + 0.49) + (25_000.0 + 12_000.0) * track2;
        assert!(
            (k1[(ROLL, ROLL)] - want).abs() < 1e-9 * want,
            "{}",
            k1[(ROLL, ROLL)]
        );
        for (i, j) in [(HEAVE, HEAVE), (PITCH, PITCH), (HEAVE, PITCH)] {
            assert_eq!(k0[(i, j)], k1[(i, j)], "({i}, {j})");
        }
        // Every entry the bar touches is on a roll or wheel row: a bar is a
        // spring between the left and right wheels' compressions.
        let d = k1 - k0;
        for i in [HEAVE, PITCH] {
            for j in 0..DOF {
                assert!(d[(i, j)].abs() < 1e-9, "({i}, {j}): {}", d[(i, j)]);
            }
        }
        assert!(barred.validate().is_ok());
        let bad = Vehicle {
            anti_roll_bar: AntiRollBar {
                front: -1.0,
                rear: 0.0,
            },
            ..plain
        };
        assert_eq!(bad.validate().unwrap_err().0, "anti_roll_bar.front");
    }
}
