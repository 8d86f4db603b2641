//! Roads: ISO 8608 random profiles, bumps and potholes, files, sequences of
//! segments, and the wheel inputs they give a car at a speed (the rear wheels
//! run `a + b` behind the front ones).

pub mod file;
pub mod iso8608;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{reserve, Error, Result};

/// Which of the two wheel tracks an event or profile applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Track {
    /// Under the left wheels only.
    Left,
    /// Under the right wheels only.
    Right,
    /// Under both tracks.
    #[default]
    Both,
}

impl Track {
    fn applies(self) -> (bool, bool) {
        match self {
            Track::Left => (true, false),
            Track::Right => (false, true),
            Track::Both => (true, true),
        }
    }
}

/// The shape of a discrete road event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// `h/2·(1 − cos(2π s/L))`: smooth at both ends.
    #[default]
    Cosine,
    /// `h·sin(π s/L)`: a kink at both ends.
    HalfSine,
}

/// A discrete event: a bump (or, with `pothole`, a hole) laid over the road.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Event {
    /// `bump` raises the road, `pothole` lowers it.
    #[serde(default)]
    pub kind: EventKind,
    /// Its profile.
    #[serde(default)]
    pub shape: Shape,
    /// Height of a bump or depth of a pothole, in m (positive).
    pub height: f64,
    /// Length along the road in m.
    pub length: f64,
    /// Distance from the road's start to the event's start, in m.
    pub position: f64,
    /// Which track it lies on.
    #[serde(default)]
    pub track: Track,
}

/// Whether an event raises or lowers the road.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// Raises the road.
    #[default]
    Bump,
    /// Lowers the road.
    Pothole,
}

impl Event {
    /// The event's height at distance `x` (m) along the road, 0 outside it.
    pub fn height_at(&self, x: f64) -> f64 {
        let s = x - self.position;
        if s < 0.0 || s > self.length {
            return 0.0;
        }
        let sign = match self.kind {
            EventKind::Bump => 1.0,
            EventKind::Pothole => -1.0,
        };
        let r = s / self.length;
        let shape = match self.shape {
            Shape::Cosine => 0.5 * (1.0 - (2.0 * std::f64::consts::PI * r).cos()),
            Shape::HalfSine => (std::f64::consts::PI * r).sin(),
        };
        sign * self.height * shape
    }
}

/// One piece of a road sequence, laid end to end with the others.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Segment {
    /// An ISO 8608 random road of a class, with its own seed.
    Iso8608(iso8608::IsoSegment),
    /// A level stretch.
    Flat {
        /// Length in m.
        length: f64,
    },
    /// A bump or pothole occupying the whole segment.
    Bump {
        /// `bump` or `pothole`.
        #[serde(default)]
        kind: EventKind,
        /// Profile shape.
        #[serde(default)]
        shape: Shape,
        /// Height or depth in m.
        height: f64,
        /// Length in m.
        length: f64,
        /// Track it lies on.
        #[serde(default)]
        track: Track,
    },
}

impl Segment {
    /// Its length along the road in m.
    pub fn length(&self) -> f64 {
        match self {
            Segment::Iso8608(s) => s.length,
            Segment::Flat { length } | Segment::Bump { length, .. } => *length,
        }
    }
}

/// A named road set as the spec declares it: a file, or a sequence of segments,
/// with optional events laid over it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadSpec {
    /// Name used in results and reports.
    pub name: String,
    /// A CSV file `x,left,right`, relative to the spec's folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<PathBuf>,
    /// Segments laid end to end from x = 0.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub segments: Vec<Segment>,
    /// Events laid over the road at given positions.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<Event>,
    /// The ISO 8608 class as a stationary random process, instead of a profile:
    /// metrics are expected values, computed without simulating.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stationary: Option<Stationary>,
    /// Sampling step of generated profiles in m.
    #[serde(default = "default_step")]
    pub step: f64,
}

fn default_step() -> f64 {
    0.01
}

/// A road set's `stationary:` block (docs/spec.md, "Road sets"): an ISO class's PSD on a
/// band, independent tracks unless a coherence is given, and the factor k of
/// the peak estimate k·σ that the limits are checked against.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stationary {
    /// ISO 8608 class, `A` … `H`.
    pub class: char,
    /// Spatial-frequency band in cycles/m.
    #[serde(default = "stationary_band")]
    pub band: [f64; 2],
    /// The PSD's exponent.
    #[serde(default = "stationary_waviness")]
    pub waviness: f64,
    /// Peaks are estimated as this many standard deviations.
    #[serde(default = "stationary_peak_factor")]
    pub peak_factor: f64,
    /// How the tracks cohere (`{exponential: ρ}`); independent without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coherence: Option<crate::stationary::Coherence>,
}

fn stationary_band() -> [f64; 2] {
    [iso8608::N_LOW, iso8608::N_HIGH]
}

fn stationary_waviness() -> f64 {
    2.0
}

fn stationary_peak_factor() -> f64 {
    3.0
}

impl Stationary {
    /// The road for the frequency-domain evaluator; an impossible value is an
    /// error naming the key.
    pub fn road(
        &self,
        spec_file: &Path,
        index: usize,
    ) -> Result<crate::stationary::StationaryRoad> {
        let field = |f: &str| format!("roads[{index}].stationary.{f}");
        let gd0 = iso8608::class_gd0(self.class).ok_or_else(|| {
            Error::input(
                spec_file,
                Some(&field("class")),
                format!("expected an ISO 8608 class A to H, got `{}`", self.class),
            )
        })?;
        let [n1, n2] = self.band;
        if !(n1.is_finite() && n2.is_finite() && 0.0 < n1 && n1 < n2) {
            return Err(Error::input(
                spec_file,
                Some(&field("band")),
                format!("expected [low, high] cycles/m with 0 < low < high, got [{n1}, {n2}]"),
            ));
        }
        for (name, v) in [
            ("waviness", self.waviness),
            ("peak_factor", self.peak_factor),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::input(
                    spec_file,
                    Some(&field(name)),
                    format!("expected a finite positive number, got {v}"),
                ));
            }
        }
        if let Some(crate::stationary::Coherence::Exponential(rho)) = self.coherence {
            if !(rho.is_finite() && rho >= 0.0) {
                return Err(Error::input(
                    spec_file,
                    Some(&field("coherence.exponential")),
                    format!("expected a finite ρ ≥ 0 (γ(n) = exp(−ρ·n·track width)), got {rho}"),
                ));
            }
        }
        Ok(crate::stationary::StationaryRoad {
            gd0,
            band: self.band,
            waviness: self.waviness,
            coherence: self.coherence,
        })
    }
}

/// A road profile sampled at increasing distances, linearly interpolated between samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Distance along the road in m, strictly increasing.
    pub x: Vec<f64>,
    /// Height under the left wheels in m.
    pub left: Vec<f64>,
    /// Height under the right wheels in m.
    pub right: Vec<f64>,
}

impl Profile {
    /// Distance of the last sample in m: how far the road reaches.
    pub fn end(&self) -> f64 {
        *self.x.last().unwrap_or(&0.0)
    }

    /// Heights `(left, right)` at each of `positions` (non-decreasing), 0 before the
    /// road starts, found with one forward sweep.
    fn sample_sorted(&self, positions: impl Iterator<Item = f64>, out: &mut Vec<(f64, f64)>) {
        let mut i = 0;
        let n = self.x.len();
        out.extend(positions.map(|p| {
            if p < self.x[0] || n < 2 {
                return (0.0, 0.0);
            }
            while i + 2 < n && self.x[i + 1] < p {
                i += 1;
            }
            let (x0, x1) = (self.x[i], self.x[i + 1]);
            let r = ((p - x0) / (x1 - x0)).clamp(0.0, 1.0);
            (
                self.left[i] + r * (self.left[i + 1] - self.left[i]),
                self.right[i] + r * (self.right[i + 1] - self.right[i]),
            )
        }))
    }
}

/// Precomputed wheel inputs of one road set for one vehicle speed and time grid:
/// `u[k]` are the heights under wheels 1 FL, 2 FR, 3 RR, 4 RL at `t = k·dt`.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelInputs {
    /// The road set's name.
    pub name: String,
    /// One row per time sample, `steps + 1` rows.
    pub u: Vec<[f64; 4]>,
}

impl RoadSpec {
    /// Realisation `r` of this road set: every random segment draws its phases
    /// from the stream of (its seed, r), see [`iso8608::phase_rng`] (r = 0 is
    /// the road as written). Files and deterministic segments stay as they are.
    pub fn realisation(&self, r: u64) -> RoadSpec {
        let mut out = self.clone();
        for s in &mut out.segments {
            if let Segment::Iso8608(iso) = s {
                iso.realisation = r;
            }
        }
        out
    }

    /// True when some segment is random, so realisations differ.
    pub fn is_random(&self) -> bool {
        self.segments
            .iter()
            .any(|s| matches!(s, Segment::Iso8608(_)))
    }

    /// Builds the profile: reads the file (relative to `base`) or lays out the
    /// segments and events. `spec_file` names the spec in error messages.
    pub fn profile(&self, base: &Path, spec_file: &Path, index: usize) -> Result<Profile> {
        let field = |f: &str| format!("roads[{index}].{f}");
        if self.stationary.is_some() {
            return Err(Error::input(
                spec_file,
                Some(&field("stationary")),
                "a stationary road set has expected values, not a profile",
            ));
        }
        if !(self.step.is_finite() && self.step > 0.0) {
            return Err(Error::input(
                spec_file,
                Some(&field("step")),
                format!("expected a positive step in m, got {}", self.step),
            ));
        }
        let mut profile = match (&self.file, self.segments.is_empty()) {
            (Some(_), false) => {
                return Err(Error::input(
                    spec_file,
                    Some(&field("file")),
                    "give either `file` or `segments`, not both",
                ))
            }
            (None, true) if self.events.is_empty() => {
                return Err(Error::input(
                    spec_file,
                    Some(&format!("roads[{index}]")),
                    "expected `file` or `segments` (and/or `events`)",
                ))
            }
            (Some(f), true) => file::read(&base.join(f))?,
            (None, _) => self.generate(spec_file, index)?,
        };
        if self.file.is_some() && !self.events.is_empty() {
            for (e, ev) in self.events.iter().enumerate() {
                check_event(ev, spec_file, &field(&format!("events[{e}]")))?;
            }
            for i in 0..profile.x.len() {
                let x = profile.x[i];
                for ev in &self.events {
                    let (l, r) = ev.track.applies();
                    let h = ev.height_at(x);
                    if l {
                        profile.left[i] += h;
                    }
                    if r {
                        profile.right[i] += h;
                    }
                }
            }
        }
        Ok(profile)
    }

    fn generate(&self, spec_file: &Path, index: usize) -> Result<Profile> {
        let field = |f: String| format!("roads[{index}].{f}");
        let mut events = Vec::new();
        let mut iso = Vec::new();
        let mut start = 0.0;
        for (s, seg) in self.segments.iter().enumerate() {
            let len = seg.length();
            if !(len.is_finite() && len > 0.0) {
                return Err(Error::input(
                    spec_file,
                    Some(&field(format!("segments[{s}].length"))),
                    format!("expected a positive length in m, got {len}"),
                ));
            }
            match seg {
                Segment::Iso8608(i) => {
                    i.validate(spec_file, &field(format!("segments[{s}].iso8608")))?;
                    iso.push((start, i.clone()));
                }
                Segment::Flat { .. } => {}
                Segment::Bump {
                    kind,
                    shape,
                    height,
                    length,
                    track,
                } => {
                    let ev = Event {
                        kind: *kind,
                        shape: *shape,
                        height: *height,
                        length: *length,
                        position: start,
                        track: *track,
                    };
                    check_event(&ev, spec_file, &field(format!("segments[{s}].bump")))?;
                    events.push(ev);
                }
            }
            start += len;
        }
        for (e, ev) in self.events.iter().enumerate() {
            check_event(ev, spec_file, &field(format!("events[{e}]")))?;
            events.push(ev.clone());
            start = f64::max(start, ev.position + ev.length);
        }
        let n = (start / self.step).ceil() as usize + 1;
        let what = format!("roads[{index}]");
        let mut x: Vec<f64> = reserve(n, spec_file, &what)?;
        x.extend((0..n).map(|i| i as f64 * self.step));
        let (mut left, mut right) = (reserve(n, spec_file, &what)?, reserve(n, spec_file, &what)?);
        left.resize(n, 0.0);
        right.resize(n, 0.0);
        for (s0, seg) in &iso {
            seg.add_to(*s0, &x, &mut left, &mut right);
        }
        for (i, &xi) in x.iter().enumerate() {
            for ev in &events {
                let (l, r) = ev.track.applies();
                let h = ev.height_at(xi);
                if l {
                    left[i] += h;
                }
                if r {
                    right[i] += h;
                }
            }
        }
        Ok(Profile { x, left, right })
    }
}

fn check_event(ev: &Event, spec_file: &Path, field: &str) -> Result<()> {
    for (name, v, positive) in [
        ("height", ev.height, true),
        ("length", ev.length, true),
        ("position", ev.position, false),
    ] {
        if !v.is_finite() || (positive && v <= 0.0) || v < 0.0 {
            return Err(Error::input(
                spec_file,
                Some(&format!("{field}.{name}")),
                format!(
                    "expected a {} number in m, got {v}",
                    if positive { "positive" } else { "non-negative" }
                ),
            ));
        }
    }
    Ok(())
}

impl WheelInputs {
    /// Samples a profile for a car at `speed` (m/s) with wheelbase `wheelbase` (m):
    /// `steps + 1` samples at `t = k·dt`. The front wheels see `height(v·t)`, the rear
    /// `height(v·t − wheelbase)`. Fails, naming `source`, when the road is shorter
    /// than the distance the car travels.
    pub fn new(
        name: &str,
        profile: &Profile,
        speed: f64,
        wheelbase: f64,
        dt: f64,
        steps: usize,
        source: &Path,
    ) -> Result<Self> {
        let travel = speed * dt * steps as f64;
        if profile.end() < travel * (1.0 - 1e-12) {
            return Err(Error::input(
                source,
                Some(&format!("road `{name}`")),
                format!(
                    "the road is {:.3} m long but the car travels {travel:.3} m ({speed} m/s × {} s); \
                     expected a road that reaches at least that far",
                    profile.end(),
                    dt * steps as f64
                ),
            ));
        }
        // The study's memory estimate counts these; reserved fallibly all the same.
        let n = steps.saturating_add(1);
        let what = format!("road `{name}`");
        let (mut front, mut rear) = (reserve(n, source, &what)?, reserve(n, source, &what)?);
        let mut u = reserve(n, source, &what)?;
        profile.sample_sorted((0..=steps).map(|k| speed * k as f64 * dt), &mut front);
        profile.sample_sorted(
            (0..=steps).map(|k| speed * k as f64 * dt - wheelbase),
            &mut rear,
        );
        u.extend(
            front
                .iter()
                .zip(&rear)
                .map(|(&(fl, fr), &(rl, rr))| [fl, fr, rr, rl]),
        );
        Ok(WheelInputs {
            name: name.to_owned(),
            u,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(len: f64) -> Profile {
        Profile {
            x: vec![0.0, len],
            left: vec![0.0, 0.0],
            right: vec![0.0, 0.0],
        }
    }

    #[test]
    fn rear_wheels_see_the_front_profile_a_wheelbase_later() {
        let p = Profile {
            x: vec![0.0, 1.0, 100.0],
            left: vec![0.0, 1.0, 1.0],
            right: vec![0.0, 2.0, 2.0],
        };
        let w = WheelInputs::new("r", &p, 10.0, 3.8, 0.01, 1000, Path::new("s.yaml")).unwrap();
        // At t = 0.05 s the front is at 0.5 m (half way up the ramp), the rear is before the road.
        assert_eq!(w.u[5], [0.5, 1.0, 0.0, 0.0]);
        // At t = 0.43 s the rear is at 0.5 m.
        let u = w.u[43];
        assert!(
            (u[3] - 0.5).abs() < 1e-12 && (u[2] - 1.0).abs() < 1e-12,
            "{u:?}"
        );
    }

    #[test]
    fn a_short_road_is_an_error_naming_the_distance() {
        let err = WheelInputs::new(
            "r",
            &flat(100.0),
            15.0,
            3.8,
            0.001,
            15000,
            Path::new("s.yaml"),
        )
        .unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("s.yaml") && msg.contains("100.000 m long") && msg.contains("225.000 m"),
            "{msg}"
        );
    }

    #[test]
    fn events_have_their_height_and_sign() {
        let bump = Event {
            kind: EventKind::Bump,
            shape: Shape::Cosine,
            height: 0.05,
            length: 1.0,
            position: 10.0,
            track: Track::Left,
        };
        assert!((bump.height_at(10.5) - 0.05).abs() < 1e-15);
        assert_eq!(bump.height_at(9.99), 0.0);
        let hole = Event {
            kind: EventKind::Pothole,
            shape: Shape::HalfSine,
            ..bump
        };
        assert!((hole.height_at(10.5) + 0.05).abs() < 1e-15);
    }

    #[test]
    fn sequence_lays_segments_end_to_end() {
        let spec = RoadSpec {
            name: "s".into(),
            file: None,
            segments: vec![
                Segment::Flat { length: 10.0 },
                Segment::Bump {
                    kind: EventKind::Bump,
                    shape: Shape::Cosine,
                    height: 0.1,
                    length: 2.0,
                    track: Track::Right,
                },
                Segment::Flat { length: 5.0 },
            ],
            events: vec![],
            stationary: None,
            step: 0.01,
        };
        let p = spec
            .profile(Path::new("."), Path::new("s.yaml"), 0)
            .unwrap();
        assert!((p.end() - 17.0).abs() < 1e-9);
        let i = p.x.iter().position(|&x| (x - 11.0).abs() < 1e-9).unwrap();
        assert!((p.right[i] - 0.1).abs() < 1e-12 && p.left[i] == 0.0);
    }
}
