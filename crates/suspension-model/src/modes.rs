//! The car's vibration modes: the undamped natural frequencies and mode
//! shapes of `M q̈ + K q = 0` (the eigenvalues of `M⁻¹K`), each mode named by
//! what holds most of its kinetic energy (body heave, pitch or roll, or the
//! front or rear wheels), with its damping ratio from the dampers projected
//! on the mode.

use nalgebra::{DMatrix, SymmetricEigen};

use super::vehicle::{Suspension, Vehicle, DOF, HEAVE, PITCH, ROLL, WHEEL};

/// What moves most in a mode, by its share of the modal kinetic energy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum ModeKind {
    /// Body heave: the ride mode an engineer tunes first.
    Heave,
    /// Body pitch.
    Pitch,
    /// Body roll.
    Roll,
    /// The front wheels hopping (in phase or against each other).
    FrontHop,
    /// The rear wheels hopping.
    RearHop,
}

impl ModeKind {
    /// Its name in tables.
    pub fn label(self) -> &'static str {
        match self {
            ModeKind::Heave => "heave",
            ModeKind::Pitch => "pitch",
            ModeKind::Roll => "roll",
            ModeKind::FrontHop => "front wheel hop",
            ModeKind::RearHop => "rear wheel hop",
        }
    }
}

/// One mode of the undamped car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// What moves most.
    pub kind: ModeKind,
    /// Undamped natural frequency, Hz.
    pub frequency: f64,
    /// Damping ratio `φᵀCφ / (2ω φᵀMφ)`: exact where the damping is
    /// proportional (the mode decoupled), the modal approximation otherwise.
    pub damping_ratio: f64,
    /// The share of the modal kinetic energy in the body (heave, roll, pitch).
    pub body_share: f64,
}

/// The seven modes of a design on a vehicle, lowest frequency first. The
/// three body kinds go to the modes that hold the most of each body
/// coordinate's energy (each kind once); the other four are wheel hop, front
/// or rear by where their wheel energy lies.
pub fn modes(vehicle: &Vehicle, design: &Suspension) -> Vec<Mode> {
    let m = vehicle.mass_matrix();
    let (c, k) = vehicle.damping_stiffness(design);
    // M is diagonal and positive: K̃ = M^(−½) K M^(−½) is symmetric, its unit
    // eigenvectors ψ give the mass-normalised shapes φ = M^(−½) ψ, and ψᵢ² is
    // coordinate i's share of the mode's kinetic energy.
    let r: Vec<f64> = (0..DOF).map(|i| 1.0 / m[(i, i)].sqrt()).collect();
    let kt = DMatrix::from_fn(DOF, DOF, |i, j| r[i] * k[(i, j)] * r[j]);
    let eig = SymmetricEigen::new(kt);
    let shares: Vec<Vec<f64>> = (0..DOF)
        .map(|j| (0..DOF).map(|i| eig.eigenvectors[(i, j)].powi(2)).collect())
        .collect();
    // Body kinds: repeatedly the largest remaining (mode, coordinate) share.
    let mut kinds: Vec<Option<ModeKind>> = vec![None; DOF];
    let mut body = vec![
        (HEAVE, ModeKind::Heave),
        (PITCH, ModeKind::Pitch),
        (ROLL, ModeKind::Roll),
    ];
    while !body.is_empty() {
        let mut best = (0, 0, f64::NEG_INFINITY);
        for (j, share) in shares.iter().enumerate() {
            if kinds[j].is_some() {
                continue;
            }
            for (b, (coord, _)) in body.iter().enumerate() {
                if share[*coord] > best.2 {
                    best = (j, b, share[*coord]);
                }
            }
        }
        kinds[best.0] = Some(body.remove(best.1).1);
    }
    let mut out: Vec<Mode> = (0..DOF)
        .map(|j| {
            let s = &shares[j];
            let kind =
                kinds[j].unwrap_or(if s[WHEEL] + s[WHEEL + 1] >= s[WHEEL + 2] + s[WHEEL + 3] {
                    ModeKind::FrontHop
                } else {
                    ModeKind::RearHop
                });
            let w = eig.eigenvalues[j].max(0.0).sqrt();
            let phi: Vec<f64> = (0..DOF).map(|i| r[i] * eig.eigenvectors[(i, j)]).collect();
            let modal_c: f64 = (0..DOF)
                .flat_map(|a| (0..DOF).map(move |b| (a, b)))
                .map(|(a, b)| phi[a] * c[(a, b)] * phi[b])
                .sum();
            Mode {
                kind,
                frequency: w / (2.0 * std::f64::consts::PI),
                damping_ratio: modal_c / (2.0 * w),
                body_share: s[HEAVE] + s[ROLL] + s[PITCH],
            }
        })
        .collect();
    out.sort_by(|x, y| x.frequency.total_cmp(&y.frequency));
    out
}

/// The first mode of a kind, if the design has one.
pub fn mode_of(modes: &[Mode], kind: ModeKind) -> Option<&Mode> {
    modes.iter().find(|m| m.kind == kind)
}

/// The static deflection of the front and of the rear springs under the
/// body's weight, m: each axle carries the sprung weight in proportion to the
/// other axle's distance from the centre of gravity, split over its two
/// springs (the unsprung masses rest on the tires, not the springs).
pub fn static_deflection(vehicle: &Vehicle, design: &Suspension) -> (f64, f64) {
    let design = &vehicle.at_wheel(design);
    let weight = vehicle.sprung_mass * 9.81;
    let l = vehicle.a + vehicle.b;
    let front = weight * vehicle.b / l / 2.0;
    let rear = weight * vehicle.a / l / 2.0;
    let kf = 0.5 * (design.stiffness[0] + design.stiffness[1]);
    let kr = 0.5 * (design.stiffness[2] + design.stiffness[3]);
    (front / kf, rear / kr)
}

/// What a chassis engineer reads per axle, front then rear, from
/// quarter-car models: each corner's share of the body on its spring and
/// the tyre in series. Textbook ranges for these are guides, not laws.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerAxle {
    /// The spring rate at the wheel, N/m: the design's spring rate times the
    /// axle's motion ratio squared (`vehicle.motion_ratio`, 1 by default).
    pub wheel_rate: [f64; 2],
    /// The ride rate: the wheel rate and the tyre in series, N/m.
    pub ride_rate: [f64; 2],
    /// The ride frequency `√(ride rate / corner mass) / 2π`, Hz, the corner
    /// mass the body's weight shared by the lever arms.
    pub ride_frequency: [f64; 2],
    /// The rear's ride frequency over the front's (flat-ride practice keeps
    /// the rear 10–20 % higher).
    pub frequency_ratio: f64,
    /// The damping ratio `c / (2√(k·m))` of the corner on its spring.
    pub damping_ratio: [f64; 2],
    /// The static deflection at the wheel under the corner's share of the body, m.
    pub static_deflection: [f64; 2],
    /// The axle's share of the roll stiffness (its springs at their lateral
    /// arms, `Σ k·y²`, and its anti-roll bar, `k_bar·(c + d)²`), 0–1.
    pub roll_share: [f64; 2],
}

/// The per-axle quantities of a design on a vehicle (each axle's two
/// wheels averaged where a per-wheel design differs between them).
pub fn per_axle(vehicle: &Vehicle, design: &Suspension) -> PerAxle {
    let design = &vehicle.at_wheel(design);
    let l = vehicle.a + vehicle.b;
    let corner = [
        vehicle.sprung_mass * vehicle.b / l / 2.0,
        vehicle.sprung_mass * vehicle.a / l / 2.0,
    ];
    let k = [
        0.5 * (design.stiffness[0] + design.stiffness[1]),
        0.5 * (design.stiffness[2] + design.stiffness[3]),
    ];
    let c = [
        0.5 * (design.damping[0] + design.damping[1]),
        0.5 * (design.damping[2] + design.damping[3]),
    ];
    let kt = vehicle.tire_stiffness;
    let ride_rate = [0, 1].map(|a| k[a] * kt / (k[a] + kt));
    let ride_frequency =
        [0, 1].map(|a| (ride_rate[a] / corner[a]).sqrt() / (2.0 * std::f64::consts::PI));
    // Roll: each spring at its lateral arm (c to the left, d to the right),
    // and the axle's bar across the track (δ_left − δ_right = (c + d)·θx).
    let track2 = (vehicle.c + vehicle.d).powi(2);
    let bars = vehicle.bars(design);
    let roll = [
        design.stiffness[0] * vehicle.c.powi(2)
            + design.stiffness[1] * vehicle.d.powi(2)
            + bars.front * track2,
        design.stiffness[3] * vehicle.c.powi(2)
            + design.stiffness[2] * vehicle.d.powi(2)
            + bars.rear * track2,
    ];
    let total = roll[0] + roll[1];
    PerAxle {
        wheel_rate: k,
        ride_rate,
        frequency_ratio: ride_frequency[1] / ride_frequency[0],
        ride_frequency,
        damping_ratio: [0, 1].map(|a| c[a] / (2.0 * (k[a] * corner[a]).sqrt())),
        static_deflection: [0, 1].map(|a| corner[a] * 9.81 / k[a]),
        roll_share: [roll[0] / total, roll[1] / total],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn per_axle_quantities_are_the_quarter_car_hand_solutions() {
        // NSGA-II's selected front springs on the paper's car, as the physics
        // issue quotes them: 434.2 kg on 20 254 N/m with a 200 kN/m tyre in
        // series ride at 1.04 Hz and sag 210 mm.
        let v = Vehicle::default();
        let d = Suspension::front_rear(20_254.0, 41_000.0, 2_000.0, 3_000.0);
        let p = per_axle(&v, &d);
        let corner_front = 1500.0 * 2.2 / 3.8 / 2.0;
        let ride = 20_254.0 * 200_000.0 / 220_254.0;
        assert!((p.ride_rate[0] - ride).abs() < 1e-9 * ride);
        let f = (ride / corner_front).sqrt() / std::f64::consts::TAU;
        assert!((p.ride_frequency[0] - f).abs() < 1e-12);
        assert!((f - 1.04).abs() < 0.005, "{f}");
        assert!((p.static_deflection[0] - 0.210).abs() < 0.0005);
        let zeta = 2_000.0 / (2.0 * (20_254.0 * corner_front).sqrt());
        assert!((p.damping_ratio[0] - zeta).abs() < 1e-12);
        // c = d: the roll shares are the axles' spring rates' shares.
        assert!((p.roll_share[0] - 20_254.0 / 61_254.0).abs() < 1e-12);
        assert!((p.roll_share[0] + p.roll_share[1] - 1.0).abs() < 1e-15);
        assert!((p.frequency_ratio - p.ride_frequency[1] / p.ride_frequency[0]).abs() < 1e-15);
        // The baseline: equal springs, so equal roll shares, and the rear
        // corner lighter (a < b), so it rides higher.
        let b = per_axle(&v, &Suspension::baseline());
        assert!((b.roll_share[0] - 0.5).abs() < 1e-15);
        // A front bar of k adds k·(c + d)² = 4k to the front's 2·35 000.
        let barred = Vehicle {
            anti_roll_bar: crate::vehicle::AntiRollBar {
                front: 25_000.0,
                rear: 0.0,
            },
            ..v
        };
        let s = per_axle(&barred, &Suspension::baseline()).roll_share[0];
        let want = (70_000.0 + 100_000.0) / (70_000.0 + 100_000.0 + 70_000.0);
        assert!((s - want).abs() < 1e-12, "{s} {want}");
        assert!(b.frequency_ratio > 1.0);
        assert!((b.frequency_ratio - (2.2f64 / 1.6).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn a_car_on_rigid_tires_has_the_textbook_body_modes() {
        // a = b and c = d decouple heave, pitch and roll; tires 10⁵ times the
        // springs pin the wheels, so the body modes tend to the fixed-wheel
        // values ω² = Σk/m, Σk·a²/J_y, Σk·c²/J_x, ζ = Σb·l²/(2√(Σk·l²·J)).
        let v = Vehicle {
            a: 1.3,
            b: 1.3,
            c: 0.75,
            d: 0.75,
            tire_stiffness: 3.5e9,
            ..Vehicle::default()
        };
        let (k, b) = (35_000.0, 1_500.0);
        let s = Suspension::uniform(k, b);
        let modes = modes(&v, &s);
        assert_eq!(modes.len(), 7, "{modes:?}");
        let two_pi = 2.0 * std::f64::consts::PI;
        for (kind, l, inertia) in [
            (ModeKind::Heave, 1.0, v.sprung_mass),
            (ModeKind::Pitch, v.a, v.pitch_inertia),
            (ModeKind::Roll, v.c, v.roll_inertia),
        ] {
            let m = mode_of(&modes, kind).unwrap_or_else(|| panic!("{kind:?}: {modes:?}"));
            let kk = 4.0 * k * l * l;
            let f = (kk / inertia).sqrt() / two_pi;
            let zeta = 4.0 * b * l * l / (2.0 * (kk * inertia).sqrt());
            assert!(
                (m.frequency / f - 1.0).abs() < 1e-4,
                "{kind:?}: {} Hz against {f}",
                m.frequency
            );
            assert!(
                (m.damping_ratio / zeta - 1.0).abs() < 1e-3,
                "{kind:?}: ζ {} against {zeta}",
                m.damping_ratio
            );
            assert!(m.body_share > 0.99);
        }
    }

    #[test]
    fn the_papers_car_has_ride_modes_near_1_hz_and_wheel_hop_near_its_quarter_car_value() {
        let v = Vehicle::default();
        let s = Suspension::baseline();
        let modes = modes(&v, &s);
        assert_eq!(modes.len(), 7, "{modes:?}");
        // Three body modes below 3 Hz, four wheel modes above 5 Hz.
        let body: Vec<&Mode> = modes.iter().filter(|m| m.body_share > 0.9).collect();
        assert_eq!(body.len(), 3, "{modes:?}");
        assert!(
            body.iter().all(|m| m.frequency > 0.5 && m.frequency < 3.0),
            "{modes:?}"
        );
        // Wheel hop: the wheel between its spring and its tire, the body
        // almost still: √((k + k_t)/m_u)/2π, within 5 %.
        let hop = ((s.stiffness[0] + v.tire_stiffness) / v.unsprung_mass).sqrt()
            / (2.0 * std::f64::consts::PI);
        for kind in [ModeKind::FrontHop, ModeKind::RearHop] {
            let m = mode_of(&modes, kind).unwrap();
            assert!(
                (m.frequency / hop - 1.0).abs() < 0.05,
                "{kind:?}: {} against {hop}",
                m.frequency
            );
        }
        // The modal damping sums to the trace of M⁻¹C (Σ 2ζω = tr(ΦᵀCΦ) =
        // tr(M⁻¹C) with mass-normalised shapes).
        let (c, _) = v.damping_stiffness(&s);
        let mass = v.mass_matrix();
        let trace: f64 = (0..DOF).map(|i| c[(i, i)] / mass[(i, i)]).sum();
        let sum: f64 = modes
            .iter()
            .map(|m| 2.0 * m.damping_ratio * m.frequency * 2.0 * std::f64::consts::PI)
            .sum();
        assert!((sum / trace - 1.0).abs() < 1e-9, "{sum} against {trace}");
        // Every kind is there: one of each body kind, two of each hop.
        let count = |k: ModeKind| modes.iter().filter(|m| m.kind == k).count();
        assert_eq!(
            [
                ModeKind::Heave,
                ModeKind::Pitch,
                ModeKind::Roll,
                ModeKind::FrontHop,
                ModeKind::RearHop
            ]
            .map(count),
            [1, 1, 1, 2, 2]
        );
    }

    #[test]
    fn a_heavily_damped_design_keeps_its_body_modes() {
        // The published design's dampers put roll and pitch near critical
        // damping (by hand with the wheels held: roll 2.5 Hz, ζ ≈ 0.99; pitch
        // 2.4 Hz, ζ ≈ 0.96), where the damped system's eigenvalues turn real
        // (a first version that named complex eigenvalues lost both modes).
        // The undamped modes still name them; the tires' compliance lowers
        // frequency and ζ below the held-wheel values (2.25–2.29 Hz, 0.77–0.79).
        let modes = modes(&Vehicle::default(), &Suspension::paper_optimized());
        for kind in [ModeKind::Pitch, ModeKind::Roll] {
            let m = mode_of(&modes, kind).unwrap();
            assert!(m.frequency > 2.0 && m.frequency < 2.6, "{kind:?}: {m:?}");
            assert!(
                m.damping_ratio > 0.7 && m.damping_ratio < 1.0,
                "{kind:?}: {m:?}"
            );
        }
    }

    #[test]
    fn static_deflection_shares_the_weight_by_the_lever_arms() {
        let v = Vehicle::default();
        let s = Suspension::front_rear(20_000.0, 40_000.0, 1_500.0, 1_500.0);
        let (f, r) = static_deflection(&v, &s);
        // Moments about the centre of gravity balance: 2·k_f·δ_f·a = 2·k_r·δ_r·b,
        // and the forces carry the weight.
        assert!((2.0 * 20_000.0 * f * v.a - 2.0 * 40_000.0 * r * v.b).abs() < 1e-6);
        assert!((2.0 * 20_000.0 * f + 2.0 * 40_000.0 * r - v.sprung_mass * 9.81).abs() < 1e-6);
    }
}
