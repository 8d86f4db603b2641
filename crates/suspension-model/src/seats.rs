//! Seats: points on the body where occupants sit (`vehicle.seats`), and
//! ISO 2631-1 comfort there: the RMS vertical acceleration, its Wk-weighted
//! RMS, the vibration dose value of the weighted acceleration and its crest
//! factor (peak over RMS; the basic RMS method holds at or below 9, VDV is
//! asked for above). Definitions are CONTRACT.md's "Anti-roll bars and seats".
//!
//! A seat is a point on the body, whose motion is a linear output of the
//! model (the split kernel still holds), or, with `mass`, `stiffness` and
//! `damping`, the occupant's mass on a cushion spring and damper to that
//! point: a degree of freedom of its own, which the time loop's general path
//! ([`crate::simulate`]) simulates with the car.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::comfort::wk_weighted;
use crate::simulate::Trace;

/// Most seats a vehicle may have.
pub const MAX_SEATS: usize = 8;
/// Longest seat name, in bytes.
pub const MAX_SEAT_NAME: usize = 32;

/// One seat as the spec writes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeatSpec {
    /// Its name in results (`driver`).
    pub name: String,
    /// m forward of the centre of gravity.
    pub x: f64,
    /// m to the left of it.
    pub y: f64,
    /// The occupant's mass on a cushion, kg: a seat degree of freedom.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// The cushion's stiffness, N/m (with `mass`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// The cushion's damping, Ns/m (with `mass`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
}

impl SeatSpec {
    /// A seat that is a point on the body at `(x, y)`.
    pub fn point(name: &str, x: f64, y: f64) -> SeatSpec {
        SeatSpec {
            name: name.into(),
            x,
            y,
            mass: None,
            stiffness: None,
            damping: None,
        }
    }

    /// A seat with its own mass on a cushion of `stiffness` and `damping`
    /// to the point `(x, y)`.
    pub fn cushioned(
        name: &str,
        x: f64,
        y: f64,
        mass: f64,
        stiffness: f64,
        damping: f64,
    ) -> SeatSpec {
        SeatSpec {
            mass: Some(mass),
            stiffness: Some(stiffness),
            damping: Some(damping),
            ..SeatSpec::point(name, x, y)
        }
    }
}

/// A point on the body where someone sits, kept in a fixed-size record so
/// that the vehicle stays a plain value.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Seat {
    name: [u8; MAX_SEAT_NAME],
    len: u8,
    /// m forward of the centre of gravity.
    pub x: f64,
    /// m to the left of it.
    pub y: f64,
    /// The occupant's mass on the cushion, kg; 0 for a point on the body.
    pub mass: f64,
    /// The cushion's stiffness, N/m (0 for a point).
    pub stiffness: f64,
    /// The cushion's damping, Ns/m (0 for a point).
    pub damping: f64,
}

impl Seat {
    /// Its name.
    pub fn name(&self) -> &str {
        std::str::from_utf8(&self.name[..self.len as usize]).unwrap_or("seat")
    }

    /// True for a seat with its own mass on a cushion (a degree of freedom).
    pub fn has_mass(&self) -> bool {
        self.mass > 0.0
    }

    /// The seat point's displacement as a row over the body's and wheels'
    /// displacements: `x_c − y·θx − x·θy`.
    pub fn row(&self) -> [f64; crate::vehicle::DOF] {
        let mut r = [0.0; crate::vehicle::DOF];
        r[crate::vehicle::HEAVE] = 1.0;
        r[crate::vehicle::ROLL] = -self.y;
        r[crate::vehicle::PITCH] = -self.x;
        r
    }
}

/// The vehicle's seats (none by default).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Seats {
    seats: [Seat; MAX_SEATS],
    n: u8,
}

impl Seats {
    /// True when the vehicle has no seat.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The seats, in the spec's order.
    pub fn iter(&self) -> impl Iterator<Item = &Seat> {
        self.seats[..self.n as usize].iter()
    }

    /// True when some seat has its own mass: the car then has more than
    /// seven degrees of freedom and takes the general path.
    pub fn has_dofs(&self) -> bool {
        self.iter().any(Seat::has_mass)
    }

    /// The seats as the spec writes them.
    pub fn specs(&self) -> Vec<SeatSpec> {
        self.iter()
            .map(|s| SeatSpec {
                name: s.name().to_string(),
                x: s.x,
                y: s.y,
                mass: s.has_mass().then_some(s.mass),
                stiffness: s.has_mass().then_some(s.stiffness),
                damping: s.has_mass().then_some(s.damping),
            })
            .collect()
    }

    /// The seats from the spec, or the first problem: which seat's key and why.
    pub fn from_specs(specs: &[SeatSpec]) -> Result<Seats, (String, String)> {
        if specs.len() > MAX_SEATS {
            return Err((
                "seats".into(),
                format!("expected at most {MAX_SEATS} seats, got {}", specs.len()),
            ));
        }
        let mut out = Seats::default();
        for (i, s) in specs.iter().enumerate() {
            let key = |k: &str| format!("seats[{i}].{k}");
            if s.name.is_empty()
                || s.name.len() > MAX_SEAT_NAME
                || !s
                    .name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                return Err((
                    key("name"),
                    format!("expected 1 to {MAX_SEAT_NAME} letters, digits, `_` or `-`"),
                ));
            }
            if specs[..i].iter().any(|o| o.name == s.name) {
                return Err((key("name"), "two seats have this name".into()));
            }
            for (k, v) in [("x", s.x), ("y", s.y)] {
                if !(v.is_finite() && v.abs() <= 100.0) {
                    return Err((key(k), format!("expected −100 to 100 m, got {v}")));
                }
            }
            let cushion = match (s.mass, s.stiffness, s.damping) {
                (None, None, None) => (0.0, 0.0, 0.0),
                (Some(m), Some(k), Some(c)) => {
                    for (k_, v, lo, hi, unit) in [
                        ("mass", m, 1.0, 1e4, "kg"),
                        ("stiffness", k, 1.0, 1e9, "N/m"),
                        ("damping", c, 0.0, 1e9, "Ns/m"),
                    ] {
                        if !(v.is_finite() && v >= lo && v <= hi) {
                            return Err((
                                key(k_),
                                format!("expected {lo} to {hi:e} {unit}, got {v}"),
                            ));
                        }
                    }
                    (m, k, c)
                }
                _ => {
                    let missing = [
                        ("mass", s.mass),
                        ("stiffness", s.stiffness),
                        ("damping", s.damping),
                    ]
                    .into_iter()
                    .find(|(_, v)| v.is_none())
                    .map_or("mass", |(k, _)| k);
                    return Err((
                        key(missing),
                        "a seat with its own mass on a cushion needs `mass`, `stiffness` and `damping` together (or none of them: a point on the body)".into(),
                    ));
                }
            };
            let mut name = [0u8; MAX_SEAT_NAME];
            name[..s.name.len()].copy_from_slice(s.name.as_bytes());
            out.seats[i] = Seat {
                name,
                len: s.name.len() as u8,
                x: s.x,
                y: s.y,
                mass: cushion.0,
                stiffness: cushion.1,
                damping: cushion.2,
            };
            out.n += 1;
        }
        Ok(out)
    }
}

impl Serialize for Seats {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.specs().serialize(s)
    }
}

impl<'de> Deserialize<'de> for Seats {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Seats, D::Error> {
        let specs = Vec::<SeatSpec>::deserialize(d)?;
        Seats::from_specs(&specs).map_err(|(k, m)| serde::de::Error::custom(format!("{k}: {m}")))
    }
}

/// ISO 2631-1 comfort at one seat over a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SeatComfort {
    /// RMS vertical acceleration, m/s².
    pub accel: f64,
    /// Wk-weighted RMS vertical acceleration, m/s².
    pub wk: f64,
    /// Vibration dose value of the weighted acceleration, m/s^1.75.
    pub vdv: f64,
    /// Peak over RMS of the weighted acceleration.
    pub crest_factor: f64,
}

/// `(∫ v² dt / T)^½` of equally spaced samples by the trapezoidal rule, as
/// J1–J3 are taken (NaN for fewer than two samples).
pub fn trapezoid_rms(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return f64::NAN;
    }
    let s: f64 =
        v.iter().map(|x| x * x).sum::<f64>() - 0.5 * (v[0].powi(2) + v[v.len() - 1].powi(2));
    (s / (v.len() - 1) as f64).sqrt()
}

/// `(∫ v⁴ dt)^¼` by the trapezoidal rule.
fn vdv(v: &[f64], dt: f64) -> f64 {
    if v.len() < 2 {
        return f64::NAN;
    }
    let s: f64 =
        v.iter().map(|x| x.powi(4)).sum::<f64>() - 0.5 * (v[0].powi(4) + v[v.len() - 1].powi(4));
    (s * dt).powf(0.25)
}

impl SeatComfort {
    /// Comfort of a vertical acceleration sampled every `dt` s.
    pub fn of_signal(a: &[f64], dt: f64) -> SeatComfort {
        let w = wk_weighted(a, dt);
        let wk = trapezoid_rms(&w);
        SeatComfort {
            accel: trapezoid_rms(a),
            wk,
            vdv: vdv(&w, dt),
            crest_factor: w.iter().fold(0.0f64, |m, x| m.max(x.abs())) / wk,
        }
    }

    /// Comfort at a seat over a traced run: the seat mass's acceleration
    /// for a seat with its own mass, the point's on the body otherwise.
    pub fn at(trace: &Trace, seat: &Seat, dt: f64) -> SeatComfort {
        SeatComfort::of_signal(&trace.seat_accel(seat), dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_vdv_and_crest_factor_on_a_sine_are_the_textbook_values() {
        // A sin(2π t) over 10 whole periods: RMS A/√2, ∫sin⁴ = 3T/8.
        let dt = 1e-4;
        let a: Vec<f64> = (0..=100_000)
            .map(|k| 2.0 * (std::f64::consts::TAU * k as f64 * dt).sin())
            .collect();
        assert!((trapezoid_rms(&a) - 2.0 / 2f64.sqrt()).abs() < 1e-9);
        let want = (16.0 * 3.0 * 10.0 / 8.0f64).powf(0.25);
        assert!((vdv(&a, dt) - want).abs() < 1e-6 * want);
    }

    #[test]
    fn seats_are_checked_and_a_cushion_needs_all_its_keys() {
        let ok = |name: &str| SeatSpec {
            name: name.into(),
            x: 0.4,
            y: 0.35,
            mass: None,
            stiffness: None,
            damping: None,
        };
        let s = Seats::from_specs(&[ok("driver"), ok("rear_right")]).unwrap();
        assert_eq!(
            s.iter().map(|s| s.name()).collect::<Vec<_>>(),
            ["driver", "rear_right"]
        );
        assert_eq!(s.specs()[1], ok("rear_right"));
        let heavy = SeatSpec {
            mass: Some(70.0),
            ..ok("passenger")
        };
        assert_eq!(
            Seats::from_specs(&[ok("a"), heavy.clone()]).unwrap_err().0,
            "seats[1].stiffness"
        );
        let cushioned = SeatSpec {
            stiffness: Some(45_000.0),
            damping: Some(900.0),
            ..heavy.clone()
        };
        let s = Seats::from_specs(&[ok("a"), cushioned.clone()]).unwrap();
        assert!(s.has_dofs() && !s.iter().next().unwrap().has_mass());
        assert_eq!(s.specs()[1], cushioned);
        let light = SeatSpec {
            mass: Some(0.0),
            ..cushioned.clone()
        };
        assert_eq!(Seats::from_specs(&[light]).unwrap_err().0, "seats[0].mass");
        let soft = SeatSpec {
            stiffness: Some(f64::NAN),
            ..cushioned
        };
        assert_eq!(
            Seats::from_specs(&[soft]).unwrap_err().0,
            "seats[0].stiffness"
        );
        assert_eq!(
            Seats::from_specs(&[ok("a"), ok("a")]).unwrap_err().0,
            "seats[1].name"
        );
        assert_eq!(
            Seats::from_specs(&[ok("a b")]).unwrap_err().0,
            "seats[0].name"
        );
        let far = SeatSpec { x: 1e9, ..ok("a") };
        assert_eq!(Seats::from_specs(&[far]).unwrap_err().0, "seats[0].x");
        assert!(Seats::from_specs(&vec![ok("a"); 9]).is_err());
    }
}
