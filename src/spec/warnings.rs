//! Mistakes a spec can make that are not errors: what it describes runs, but
//! not as its author meant (CONTRACT.md, "The verdict, machine-readable":
//! the warning kinds). `run` and `evaluate` print each on stderr as
//! `warning: FILE: KEY: message`.

use crate::road::{EventKind, Segment};

use super::Experiment;

/// A bump's or a pothole's name in messages.
fn event_name(kind: EventKind) -> &'static str {
    match kind {
        EventKind::Bump => "bump",
        EventKind::Pothole => "pothole",
    }
}

/// One warning: its kind (a stable name), the key it is about, and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// The kind, as CONTRACT.md names it (`event_beyond_distance`).
    pub kind: &'static str,
    /// The spec key it is about (`roads[0].segments[1]`).
    pub key: String,
    /// What is wrong and what happens because of it.
    pub message: String,
}

impl Experiment {
    /// Every warning of the spec: for now a road segment or event that
    /// starts at or beyond the distance the front wheels cover
    /// (`vehicle.speed × simulation.duration`), so it is never driven. Each
    /// is named once, by the base spec's key where a variant repeats it.
    pub fn warnings(&self) -> Vec<Warning> {
        let mut out: Vec<Warning> = Vec::new();
        let declared = self.declares_variants();
        for (i, v) in std::iter::once(&self.base)
            .chain(&self.variants)
            .enumerate()
        {
            let Some(car) = v.car() else { continue };
            let distance = car.vehicle.speed * car.simulation.duration;
            for r in &car.roads {
                let d = &r.description;
                // What each segment and event is, and where it starts; a
                // flat segment past the end is padding, not a mistake.
                let mut starts: Vec<(String, &str, f64)> = Vec::new();
                let mut at = 0.0;
                for (j, s) in d.segments.iter().enumerate() {
                    let kind = match s {
                        Segment::Iso8608(_) => Some("random segment"),
                        Segment::Bump { kind, .. } => Some(event_name(*kind)),
                        Segment::Flat { .. } => None,
                    };
                    if let Some(kind) = kind {
                        starts.push((format!("segments[{j}]"), kind, at));
                    }
                    at += s.length();
                }
                for (j, e) in d.events.iter().enumerate() {
                    starts.push((format!("events[{j}]"), event_name(e.kind), e.position));
                }
                for (what, kind, start) in starts {
                    if start < distance {
                        continue;
                    }
                    let key = format!("roads[{}].{what}", r.index);
                    let key = if i == 0 { key } else { v.field(declared, &key) };
                    let message = format!(
                        "the {kind} of road set `{}` starts at {start} m, where the front wheels stop ({} m/s × {} s = {distance} m): it is never driven; lengthen `simulation.duration` or move it",
                        d.name, car.vehicle.speed, car.simulation.duration
                    );
                    if !out
                        .iter()
                        .any(|w| w.message == message && w.key.ends_with(&what))
                    {
                        out.push(Warning {
                            kind: "event_beyond_distance",
                            key,
                            message,
                        });
                    }
                }
            }
        }
        out
    }
}
