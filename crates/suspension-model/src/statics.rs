//! The design position and what the tyres and the travel do about it: the
//! static equilibrium of the model under gravity (its own stiffness matrix),
//! each tyre's static load and each suspension's static compression, and
//! from a simulated response (which is about that position) the dynamic load
//! coefficient, the share of the run a tyre would pull on the road, and the
//! bump and rebound travel. Definitions are CONTRACT.md's "Gravity, static
//! loads, tyres, travel".

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::simulate::Trace;
use crate::vehicle::{Suspension, Vehicle, DOF, HEAVE, WHEEL};

/// The wheels' names in the model's order (FL, FR, RR, RL).
pub const WHEELS: [&str; 4] = ["front-left", "front-right", "rear-right", "rear-left"];

/// Gravity, m/s².
pub const G: f64 = 9.81;

/// The design position of a vehicle with a suspension: the static
/// equilibrium under gravity, per wheel (FL, FR, RR, RL).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DesignPosition {
    /// Each tyre's force on the road there, N (positive: pressing).
    pub tyre_load: [f64; 4],
    /// Each tyre's deflection there (its load over its stiffness), m.
    pub tyre_deflection: [f64; 4],
    /// Each suspension's compression there (the wheel towards the body), m.
    pub compression: [f64; 4],
}

impl DesignPosition {
    /// The static equilibrium `K q = f` with gravity on the body's heave and
    /// on each wheel, `K` the model's stiffness matrix (springs, bars and
    /// tyres); a seat with its own mass adds its weight at its point (the
    /// force its cushion carries at rest).
    pub fn of(vehicle: &Vehicle, design: &Suspension) -> DesignPosition {
        let (_, k) = vehicle.damping_stiffness(design);
        let mut f = SVector::<f64, DOF>::zeros();
        f[HEAVE] = -vehicle.sprung_mass * G;
        for w in 0..4 {
            f[WHEEL + w] = -vehicle.unsprung_mass * G;
        }
        for seat in vehicle.seats.iter().filter(|s| s.has_mass()) {
            for (j, r) in seat.row().into_iter().enumerate() {
                f[j] -= seat.mass * G * r;
            }
        }
        let q = k
            .lu()
            .solve(&f)
            .unwrap_or_else(|| SVector::<f64, DOF>::from_element(f64::NAN));
        let tyre_load = std::array::from_fn(|w| -vehicle.tire_stiffness * q[WHEEL + w]);
        DesignPosition {
            tyre_load,
            tyre_deflection: std::array::from_fn(|w| -q[WHEEL + w]),
            compression: std::array::from_fn(|w| vehicle.deflection_row(w).dot(&q)),
        }
    }
}

/// What the tyres and the travel do over a response about the design
/// position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TyresAndTravel {
    /// The largest over the wheels of RMS(dynamic tyre force) / static tyre load.
    pub dlc: f64,
    /// The share (0–1) of the time samples at which at least one tyre's
    /// deflection `x_w − x_r` exceeds its static deflection.
    pub lift_off: f64,
    /// The largest compression over time and wheels, from the design
    /// position (a load's extra static compression counted), m.
    pub max_bump_travel: f64,
    /// The largest extension over time and wheels, from the design position
    /// (a load's extra static compression taken off), m.
    pub max_rebound_travel: f64,
    /// Each wheel's RMS dynamic tyre force over its static load.
    pub dlc_per_wheel: [f64; 4],
    /// Each wheel's share of the samples above its static deflection.
    pub lift_off_per_wheel: [f64; 4],
    /// The longest time some wheel is off the road: the wheel that left
    /// first (FL, FR, RR, RL), when it started and how long it lasted, s
    /// (for messages; not an `evaluate --json` key).
    #[serde(skip)]
    pub longest_lift_off: Option<(usize, f64, f64)>,
}

impl TyresAndTravel {
    /// From a simulated response (`trace`, about the design position
    /// `at`), the vehicle (its tyres' stiffness and contact: a one-sided
    /// tyre's dynamic force is clipped at −load) and each wheel's extra static
    /// compression under a load (zeros for the vehicle as written). RMS values use the
    /// trapezoidal rule over the run, as J1–J3 do.
    // Wheel loops index the trace's, the position's and the counts' arrays at once.
    #[allow(clippy::needless_range_loop)]
    pub fn of(trace: &Trace, at: &DesignPosition, vehicle: &Vehicle, sag: [f64; 4]) -> Self {
        let n = trace.time.len();
        let kt = vehicle.tire_stiffness;
        let one_sided = vehicle.tyres.contact == crate::vehicle::Contact::OneSided;
        let dlc_per_wheel: [f64; 4] = std::array::from_fn(|w| {
            let d = &trace.tire_deflection[w];
            if one_sided {
                // The force the tyre gives never falls below −load: clipped.
                let force: Vec<f64> = d.iter().map(|x| (-kt * x).max(-at.tyre_load[w])).collect();
                crate::seats::trapezoid_rms(&force) / at.tyre_load[w]
            } else {
                kt * crate::seats::trapezoid_rms(d) / at.tyre_load[w]
            }
        });
        let mut lifted = [0usize; 4];
        let mut any = 0usize;
        // Episodes: runs of samples at which some wheel is lifted; the
        // longest is kept (the wheel that left first in it, start, length).
        let mut longest: Option<(usize, f64, f64)> = None;
        let mut open: Option<(usize, usize)> = None;
        let close = |w: usize, k0: usize, k: usize, longest: &mut Option<(usize, f64, f64)>| {
            let lasts = trace.time[k] - trace.time[k0];
            if longest.is_none_or(|l| lasts > l.2) {
                *longest = Some((w, trace.time[k0], lasts));
            }
        };
        for k in 0..n {
            let mut this = None;
            for w in 0..4 {
                if trace.tire_deflection[w][k] > at.tyre_deflection[w] {
                    lifted[w] += 1;
                    this.get_or_insert(w);
                }
            }
            if this.is_some() {
                any += 1;
            }
            match (this, open) {
                (Some(w), None) => open = Some((w, k)),
                (None, Some((w, k0))) => {
                    close(w, k0, k, &mut longest);
                    open = None;
                }
                _ => {}
            }
        }
        if let Some((w, k0)) = open {
            close(w, k0, n - 1, &mut longest);
        }
        let (mut bump, mut rebound) = (0.0f64, 0.0f64);
        for w in 0..4 {
            for &d in &trace.suspension_deflection[w] {
                bump = bump.max(d + sag[w]);
                rebound = rebound.max(-d - sag[w]);
            }
        }
        let share = |c: usize| {
            if n == 0 {
                f64::NAN
            } else {
                c as f64 / n as f64
            }
        };
        TyresAndTravel {
            dlc: dlc_per_wheel.iter().copied().fold(0.0, f64::max),
            lift_off: share(any),
            max_bump_travel: bump,
            max_rebound_travel: rebound,
            dlc_per_wheel,
            lift_off_per_wheel: lifted.map(share),
            longest_lift_off: longest,
        }
    }
}

impl TyresAndTravel {
    /// The same on a stationary road from a Gaussian response: each wheel's
    /// DLC from its tyre deflection's standard deviation, its lift-off the
    /// probability that the deflection exceeds the static one (`lift_off`
    /// that of at least one, the wheels taken as independent), and the travel `peak_factor` standard
    /// deviations either way (a load's sag counted as in [`TyresAndTravel::of`]).
    pub fn expected(
        e: &crate::stationary::Expected,
        at: &DesignPosition,
        tire_stiffness: f64,
        peak_factor: f64,
        sag: [f64; 4],
    ) -> Self {
        let dlc_per_wheel: [f64; 4] =
            std::array::from_fn(|w| tire_stiffness * e.sigma_tire[w] / at.tyre_load[w]);
        let lift_off_per_wheel: [f64; 4] = std::array::from_fn(|w| {
            0.5 * erfc(at.tyre_deflection[w] / (e.sigma_tire[w] * std::f64::consts::SQRT_2))
        });
        let peak = |sign: f64| {
            (0..4)
                .map(|w| peak_factor * e.sigma_travel[w] + sign * sag[w])
                .fold(0.0, f64::max)
        };
        TyresAndTravel {
            dlc: dlc_per_wheel.iter().copied().fold(0.0, f64::max),
            // The wheels taken as independent: their lift-offs rarely
            // coincide (a rear wheel meets its track a wheelbase later).
            lift_off: 1.0 - lift_off_per_wheel.iter().map(|p| 1.0 - p).product::<f64>(),
            max_bump_travel: peak(1.0),
            max_rebound_travel: peak(-1.0),
            dlc_per_wheel,
            lift_off_per_wheel,
            longest_lift_off: None,
        }
    }
}

/// The complementary error function, to 1.2·10⁻⁷ relative (Numerical
/// Recipes' Chebyshev fit), for Gaussian tail probabilities.
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_loads_balance_the_weight_and_split_by_the_lever_arms() {
        let v = Vehicle::default();
        for design in [
            Suspension::baseline(),
            Suspension::paper_optimized(),
            Suspension::front_rear(20_000.0, 50_000.0, 1000.0, 1000.0),
        ] {
            let p = DesignPosition::of(&v, &design);
            let total: f64 = p.tyre_load.iter().sum();
            let weight = (v.sprung_mass + 4.0 * v.unsprung_mass) * G;
            assert!((total - weight).abs() < 1e-9 * weight, "{total} {weight}");
            // A symmetric car on a symmetric suspension: the body's weight
            // splits between the axles by its lever arms (b front, a rear),
            // whatever the springs.
            let front = v.sprung_mass * G * v.b / (v.a + v.b) / 2.0 + v.unsprung_mass * G;
            let rear = v.sprung_mass * G * v.a / (v.a + v.b) / 2.0 + v.unsprung_mass * G;
            for (w, want) in [(0, front), (1, front), (2, rear), (3, rear)] {
                assert!((p.tyre_load[w] - want).abs() < 1e-9 * want, "{w}: {p:?}");
                assert!(
                    (p.tyre_deflection[w] - want / v.tire_stiffness).abs() < 1e-12,
                    "{w}"
                );
                // Each spring carries its corner's share of the body.
                let spring = want - v.unsprung_mass * G;
                let k = design.stiffness[w];
                assert!(
                    (p.compression[w] - spring / k).abs() < 1e-9 * spring / k,
                    "{w}"
                );
            }
        }
    }

    #[test]
    fn the_paper_cars_tyres_deflect_as_its_weight_says() {
        // 23.3 mm front and 17.5 mm rear: the figures the physics issue quotes.
        let p = DesignPosition::of(&Vehicle::default(), &Suspension::baseline());
        assert!((p.tyre_deflection[0] * 1e3 - 23.3).abs() < 0.05, "{p:?}");
        assert!((p.tyre_deflection[2] * 1e3 - 17.5).abs() < 0.05, "{p:?}");
    }

    /// A trace whose wheels follow `tire(t)` and whose suspensions `travel(t)`.
    fn trace(n: usize, dt: f64, tire: impl Fn(f64) -> f64, travel: impl Fn(f64) -> f64) -> Trace {
        let time: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
        let col = |f: &dyn Fn(f64) -> f64| time.iter().map(|&t| f(t)).collect::<Vec<_>>();
        Trace {
            road: std::array::from_fn(|_| vec![0.0; n]),
            heave: vec![0.0; n],
            roll: vec![0.0; n],
            pitch: vec![0.0; n],
            accel: vec![0.0; n],
            tire_deflection: std::array::from_fn(|_| col(&tire)),
            suspension_deflection: std::array::from_fn(|_| col(&travel)),
            roll_accel: vec![0.0; n],
            pitch_accel: vec![0.0; n],
            seat_masses: Vec::new(),
            time,
        }
    }

    #[test]
    fn dlc_and_lift_off_on_a_sine_are_its_rms_and_its_arcsine_share() {
        // Tyre deflection A·sin(2π t) over whole periods: RMS A/√2, so the
        // DLC is kt·A/√2 over the static load; the share of the time above
        // a static deflection s < A is 1/2 − asin(s/A)/π.
        let v = Vehicle::default();
        let at = DesignPosition::of(&v, &Suspension::baseline());
        let s = at.tyre_deflection[0];
        let amplitude = 1.5 * s;
        let tr = trace(
            200_001,
            1e-4,
            |t| amplitude * (std::f64::consts::TAU * t).sin(),
            |t| 0.03 * (std::f64::consts::TAU * t).cos(),
        );
        let got = TyresAndTravel::of(&tr, &at, &v, [0.0; 4]);
        let dlc_front = v.tire_stiffness * amplitude / 2f64.sqrt() / at.tyre_load[0];
        assert!((got.dlc_per_wheel[0] - dlc_front).abs() < 1e-6 * dlc_front);
        // The rear carries less, so its DLC is the largest.
        let dlc_rear = v.tire_stiffness * amplitude / 2f64.sqrt() / at.tyre_load[2];
        assert!((got.dlc - dlc_rear).abs() < 1e-6 * dlc_rear, "{got:?}");
        // The rear's static deflection is smaller: it lifts for longer, and
        // decides "at least one tyre".
        let share = |s: f64| 0.5 - (s / amplitude).asin() / std::f64::consts::PI;
        assert!(
            (got.lift_off_per_wheel[0] - share(s)).abs() < 1e-4,
            "{got:?}"
        );
        let rear = share(at.tyre_deflection[2]);
        assert!((got.lift_off - rear).abs() < 1e-4, "{got:?}");
        // Every episode lasts the rear's share of a period and starts where
        // the rear's sine passes its static deflection, once a period.
        let (w, start, lasts) = got.longest_lift_off.unwrap();
        assert_eq!(w, 2);
        let t0 = (at.tyre_deflection[2] / amplitude).asin() / std::f64::consts::TAU;
        let phase = (start - t0).rem_euclid(1.0);
        assert!(!(2e-4..=1.0 - 2e-4).contains(&phase), "{start} {t0}");
        assert!((lasts - rear).abs() < 2e-4, "{lasts} {rear}");
        assert!((got.max_bump_travel - 0.03).abs() < 1e-12);
        assert!((got.max_rebound_travel - 0.03).abs() < 1e-12);
        // A load's extra sag moves travel from rebound to bump.
        let sagged = TyresAndTravel::of(&tr, &at, &v, [0.01; 4]);
        assert!((sagged.max_bump_travel - 0.04).abs() < 1e-12);
        assert!((sagged.max_rebound_travel - 0.02).abs() < 1e-12);
    }

    #[test]
    fn erfc_matches_known_values() {
        for (x, want) in [
            (0.0, 1.0),
            (0.5, 0.479_500_122_186_953_5),
            (1.0, 0.157_299_207_050_285_13),
            (2.0, 0.004_677_734_981_047_266),
            (-1.0, 1.842_700_792_949_715),
        ] {
            assert!((erfc(x) - want).abs() < 1.2e-7 * want, "{x}: {}", erfc(x));
        }
    }

    #[test]
    fn a_tyre_that_never_passes_its_static_deflection_never_lifts() {
        let v = Vehicle::default();
        let at = DesignPosition::of(&v, &Suspension::baseline());
        let s = at.tyre_deflection[2];
        let tr = trace(1001, 1e-3, |t| 0.9 * s * t.sin(), |_| 0.0);
        let got = TyresAndTravel::of(&tr, &at, &v, [0.0; 4]);
        assert_eq!(got.lift_off, 0.0);
        assert_eq!(got.longest_lift_off, None);
    }
}
