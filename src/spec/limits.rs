//! Bounded work: before anything is allocated, the sizes a spec asks for
//! (samples per road, sinusoid terms, steps, reference directions and weight
//! vectors, population × generations, realisations) are computed with
//! checked arithmetic and refused, naming the key, where they cannot fit in
//! this machine's memory or would run for hours on a value nobody means.
//! `docs/spec.md` lists the limits.

use crate::algorithms::AlgorithmSpec;
use crate::road::{RoadSpec, Segment};

use super::schema::Spec;

/// Longest name of an experiment, variant, road set or design (it names folders and files).
pub const MAX_NAME: usize = 100;
/// Largest spec file read, in bytes.
pub const MAX_SPEC_BYTES: u64 = 4 << 20;
/// Most samples one generated road profile may have.
pub const MAX_ROAD_SAMPLES: f64 = 2e7;
/// Most sinusoids one ISO 8608 segment may sum.
pub const MAX_TERMS: usize = 100_000;
/// Most sinusoid evaluations (terms × samples) one segment may cost.
pub const MAX_TERM_SAMPLES: f64 = 1e8;
/// Most time steps of one simulation.
pub const MAX_STEPS: f64 = 1e7;
/// Largest population of a GA.
pub const MAX_POPULATION: usize = 1_000_000;
/// Most evaluations one run may make (population × (generations + 1)).
pub const MAX_EVALUATIONS: f64 = 1e9;
/// Most fresh realisations of the validation.
pub const MAX_REALISATIONS: u64 = 100_000;
/// Most reference directions or weight vectors an algorithm may ask for.
pub const MAX_DIRECTIONS: u128 = 1_000_000;
/// Most grid points a reference front may evaluate per road set.
pub const MAX_REFERENCE_POINTS: u64 = 10_000_000;
/// Spatial frequencies a band may span, cycles/m: from this …
pub const MIN_BAND: f64 = 1e-6;
/// … to this.
pub const MAX_BAND: f64 = 1e3;
/// Longest road, segment or event position in m.
pub const MAX_LENGTH: f64 = 1e7;
/// Largest seed: seeds are stored as 64-bit signed integers.
pub const MAX_SEED: u64 = i64::MAX as u64;

/// A size that does not fit: the key that asks for it and why.
pub type Refusal = (String, String);

/// Number of points of the simplex lattice with `m` coordinates in steps of
/// `1/h`, C(h + m − 1, m − 1), or `None` above [`MAX_DIRECTIONS`].
pub fn lattice_size(m: usize, h: usize) -> Option<u128> {
    if m == 0 {
        return Some(0);
    }
    let (n, k) = ((h as u128).checked_add(m as u128 - 1)?, m as u128 - 1);
    let k = k.min(n - k);
    let mut c: u128 = 1;
    for i in 0..k {
        c = c.checked_mul(n - i)? / (i + 1);
        if c > MAX_DIRECTIONS {
            return None;
        }
    }
    Some(c)
}

/// The memory this process may still use, in bytes: the smallest of the
/// machine's `MemAvailable`, what is left of the address-space limit
/// (`RLIMIT_AS`, `ulimit -v`, beyond the process's current size) and what is
/// left of its cgroup's `memory.max` (what a Slurm job or a container is
/// given); 8 GiB where none can be read.
pub fn available_memory() -> f64 {
    let kib_field = |text: &str, key: &str| -> Option<f64> {
        text.lines()
            .find(|l| l.starts_with(key))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|k| k.parse::<f64>().ok())
            .map(|kib| kib * 1024.0)
    };
    let read = |p: &str| std::fs::read_to_string(p).ok();
    let mut limits = Vec::new();
    if let Some(m) = read("/proc/meminfo").and_then(|t| kib_field(&t, "MemAvailable:")) {
        limits.push(m);
    }
    // `Max address space  <soft> <hard> bytes`, soft `unlimited` or a number.
    if let Some(soft) = read("/proc/self/limits").and_then(|t| {
        t.lines()
            .find(|l| l.starts_with("Max address space"))
            .and_then(|l| l.split_whitespace().nth(3))
            .and_then(|v| v.parse::<f64>().ok())
    }) {
        let used = read("/proc/self/status")
            .and_then(|t| kib_field(&t, "VmSize:"))
            .unwrap_or(0.0);
        limits.push((soft - used).max(0.0));
    }
    // The process's cgroup (from /proc/self/cgroup: `0::/path` for v2,
    // `N:memory:/path` for v1), looked up under its own path and, where a
    // container shows its group as the mount's root, at the root.
    let cgroup = read("/proc/self/cgroup").unwrap_or_default();
    let number = |p: &str| read(p).and_then(|v| v.trim().parse::<f64>().ok());
    let mut left_in = |dirs: &[String], max: &str, current: &str| {
        if let Some((limit, dir)) = dirs
            .iter()
            .find_map(|d| number(&format!("{d}/{max}")).map(|v| (v, d)))
        {
            let used = number(&format!("{dir}/{current}")).unwrap_or(0.0);
            limits.push((limit - used).max(0.0));
        }
    };
    for line in cgroup.lines() {
        if let Some(g) = line.strip_prefix("0::") {
            let dirs = [
                format!("/sys/fs/cgroup{}", g.trim()),
                "/sys/fs/cgroup".into(),
            ];
            left_in(&dirs, "memory.max", "memory.current");
        } else if let Some((_, g)) = line.split_once(":memory:") {
            let dirs = [
                format!("/sys/fs/cgroup/memory{}", g.trim()),
                "/sys/fs/cgroup/memory".into(),
            ];
            left_in(&dirs, "memory.limit_in_bytes", "memory.usage_in_bytes");
        }
    }
    limits
        .into_iter()
        .reduce(f64::min)
        .unwrap_or(8.0 * (1u64 << 30) as f64)
}

/// GiB, for messages.
fn gib(bytes: f64) -> String {
    format!("{:.1} GiB", bytes / (1u64 << 30) as f64)
}

/// A number as a message shows it: plainly where that is short, else in
/// scientific notation.
fn num(v: f64) -> String {
    if v == 0.0 || (v.is_finite() && (1e-4..1e7).contains(&v.abs())) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A finite number in `[lo, hi]`.
fn within(v: f64, lo: f64, hi: f64) -> bool {
    v.is_finite() && v >= lo && v <= hi
}

/// The samples a sampled road set's profile will have, or the refusal of the
/// key that makes it too large.
fn road_samples(r: &RoadSpec, i: usize) -> Result<f64, Refusal> {
    let field = |f: &str| format!("roads[{i}].{f}");
    if !within(r.step, 1e-6, 1e3) {
        return Err((
            field("step"),
            format!(
                "expected a sampling step from 1e-6 to 1000 m, got {}",
                r.step
            ),
        ));
    }
    let mut total = 0.0;
    for (s, seg) in r.segments.iter().enumerate() {
        let (len, what) = match seg {
            Segment::Iso8608(iso) => (iso.length, format!("segments[{s}].iso8608")),
            Segment::Flat { length } => (*length, format!("segments[{s}].flat")),
            Segment::Bump { length, .. } => (*length, format!("segments[{s}].bump")),
        };
        if !(len.is_finite() && len > 0.0 && len <= MAX_LENGTH) {
            return Err((
                field(&format!("{what}.length")),
                format!(
                    "expected a positive length of at most {MAX_LENGTH:e} m, got {}",
                    num(len)
                ),
            ));
        }
        if let Segment::Iso8608(iso) = seg {
            let [lo, hi] = iso.band;
            if !(within(lo, MIN_BAND, MAX_BAND) && within(hi, MIN_BAND, MAX_BAND) && lo < hi) {
                return Err((
                    field(&format!("{what}.band")),
                    format!(
                        "expected [low, high] cycles/m with {MIN_BAND:e} ≤ low < high ≤ {MAX_BAND:e}, got [{}, {}]",
                        num(lo),
                        num(hi)
                    ),
                ));
            }
            if iso.terms > MAX_TERMS {
                return Err((
                    field(&format!("{what}.terms")),
                    format!("expected at most {MAX_TERMS} sinusoids, got {}", iso.terms),
                ));
            }
            let cost = iso.terms as f64 * (len / r.step);
            if cost > MAX_TERM_SAMPLES {
                return Err((
                    field(&format!("{what}.terms")),
                    format!(
                        "{} sinusoids over {:.0} samples is {cost:.1e} evaluations, more than {MAX_TERM_SAMPLES:e}: fewer terms or a coarser `step`",
                        iso.terms,
                        len / r.step
                    ),
                ));
            }
        }
        total += len;
    }
    for (e, ev) in r.events.iter().enumerate() {
        if !(within(ev.position, 0.0, MAX_LENGTH) && within(ev.length, 0.0, MAX_LENGTH)) {
            return Err((
                field(&format!("events[{e}]")),
                format!(
                    "expected a position and a length from 0 to {MAX_LENGTH:e} m, got {} and {}",
                    num(ev.position),
                    num(ev.length)
                ),
            ));
        }
        total = f64::max(total, ev.position + ev.length);
    }
    let samples = total / r.step;
    if samples > MAX_ROAD_SAMPLES {
        return Err((
            field(if r.segments.is_empty() {
                "events"
            } else {
                "segments"
            }),
            format!(
                "{total} m at a step of {} m is {samples:.1e} samples, more than {MAX_ROAD_SAMPLES:e}: a shorter road or a coarser `step`",
                r.step
            ),
        ));
    }
    Ok(samples)
}

/// Checks every size the spec asks for; `n_obj` is the number of objectives
/// the optimisers will see.
pub fn check(spec: &Spec, n_obj: usize) -> Result<(), Refusal> {
    for s in &spec.seeds {
        if *s > MAX_SEED {
            return Err((
                "seeds".into(),
                format!("expected seeds from 0 to {MAX_SEED} (2⁶³ − 1), got {s}"),
            ));
        }
    }
    let steps = spec.simulation.duration / spec.simulation.dt;
    if steps > MAX_STEPS {
        return Err((
            "simulation.dt".into(),
            format!("{steps:.1e} steps is more than this tool simulates ({MAX_STEPS:e})"),
        ));
    }
    let mut road_bytes = 0.0;
    let mut sampled = 0.0;
    for (i, r) in spec.roads.iter().enumerate() {
        if let Some(st) = &r.stationary {
            let [lo, hi] = st.band;
            if !(within(lo, MIN_BAND, MAX_BAND) && within(hi, MIN_BAND, MAX_BAND) && lo < hi) {
                return Err((
                    format!("roads[{i}].stationary.band"),
                    format!(
                        "expected [low, high] cycles/m with {MIN_BAND:e} ≤ low < high ≤ {MAX_BAND:e}, got [{}, {}]",
                        num(lo),
                        num(hi)
                    ),
                ));
            }
            continue;
        }
        if r.file.is_some() {
            sampled += 1.0;
            road_bytes += steps * 32.0;
            continue;
        }
        let samples = road_samples(r, i)?;
        sampled += 1.0;
        road_bytes += samples * 24.0 + steps * 32.0;
    }
    let runs = spec.seeds.len() as f64 * spec.roads.len().max(1) as f64;
    let mut history_bytes = 0.0;
    for (a, alg) in spec.algorithms.iter().enumerate() {
        let key = format!("algorithms[{a}].{}", alg.name());
        let (population, generations) = alg.shape();
        let random = matches!(alg, AlgorithmSpec::RandomSearch(_));
        if population > MAX_POPULATION {
            return Err((
                format!("{key}.{}", if random { "batch" } else { "population" }),
                format!("expected at most {MAX_POPULATION}, got {population}"),
            ));
        }
        let evaluations = population as f64 * (generations as f64 + 1.0);
        if let AlgorithmSpec::RandomSearch(p) = alg {
            if p.evaluations as f64 > MAX_EVALUATIONS {
                return Err((
                    format!("{key}.evaluations"),
                    format!(
                        "{} evaluations a run, more than {MAX_EVALUATIONS:e}",
                        p.evaluations
                    ),
                ));
            }
        } else if evaluations > MAX_EVALUATIONS {
            return Err((
                format!("{key}.generations"),
                format!(
                    "{population} × ({generations} + 1) is {evaluations:.1e} evaluations a run, more than {MAX_EVALUATIONS:e}"
                ),
            ));
        }
        // The exact hypervolume (slicing) of a front of up to `front` points
        // in m objectives costs about front^(m−1) operations, every
        // generation: bounded here rather than run for hours (the random
        // search's front is its archive, up to every design it drew).
        let front = if random {
            evaluations
        } else {
            population as f64
        };
        let work = front.powi(n_obj.saturating_sub(1) as i32);
        if n_obj > 2 && work > MAX_HYPERVOLUME_WORK {
            return Err((
                format!("{key}.{}", if random { "evaluations" } else { "population" }),
                format!(
                    "an exact hypervolume of up to {front:.0} points in {n_obj} objectives is about {work:.0e} operations a generation, more than {MAX_HYPERVOLUME_WORK:e}: use fewer objectives or a smaller population"
                ),
            ));
        }
        let lattice = |h: Option<usize>, what: &str| -> Result<(), Refusal> {
            match h {
                Some(h) if lattice_size(n_obj, h).is_none() => Err((
                    format!("{key}.{what}"),
                    format!(
                        "{h} divisions of {n_obj} objectives make more than {MAX_DIRECTIONS} vectors"
                    ),
                )),
                _ => Ok(()),
            }
        };
        match alg {
            AlgorithmSpec::Nsga3(p) => {
                lattice(p.own.partitions, "partitions")?;
                lattice(p.own.inner_partitions, "inner_partitions")?;
            }
            AlgorithmSpec::WeightedSumGa(p) => {
                lattice(p.own.divisions, "divisions")?;
                if let Some(w) = &p.own.weights {
                    if w.len() as u128 > MAX_DIRECTIONS {
                        return Err((
                            format!("{key}.weights"),
                            format!("expected at most {MAX_DIRECTIONS} weight vectors"),
                        ));
                    }
                }
            }
            AlgorithmSpec::Nsga2(_) | AlgorithmSpec::RandomSearch(_) => {}
        }
        // One statistics row a generation and run, and with `--history` no more.
        history_bytes += runs * (generations as f64 + 1.0) * 256.0;
    }
    if let Some(r) = &spec.reference {
        let n_var = match spec.benchmark() {
            Some(b) => b.n_var,
            None => crate::problems::Grouping {
                pairs: spec.grouping,
                anti_roll_bar: spec.bounds.anti_roll_bar.is_some(),
                rebound_ratio: spec.bounds.rebound_ratio.is_some(),
            }
            .variables()
            .len(),
        };
        if r.grid < 2 {
            return Err((
                "reference.grid".into(),
                format!(
                    "expected at least 2 values per variable (the bounds), got {}",
                    r.grid
                ),
            ));
        }
        match crate::optim::reference::grid_size(r.grid, n_var) {
            Some(n) if n <= MAX_REFERENCE_POINTS => {}
            _ => {
                return Err((
                    "reference.grid".into(),
                    format!(
                        "{}^{n_var} grid points ({n_var} design variables) is more than {MAX_REFERENCE_POINTS:.0e} a road set",
                        r.grid
                    ),
                ))
            }
        }
    }
    let mut validation_bytes = 0.0;
    if let Some(v) = &spec.validation {
        if v.realisations > MAX_REALISATIONS {
            return Err((
                "validation.realisations".into(),
                format!(
                    "expected at most {MAX_REALISATIONS}, got {}",
                    v.realisations
                ),
            ));
        }
        let designs = 1.0 + spec.designs.len() as f64 + runs * spec.algorithms.len() as f64;
        validation_bytes = (v.realisations as f64 + 1.0) * designs * sampled * 256.0;
    }
    // The time histories of the baseline, the named and the selected designs.
    let traced = 1.0 + spec.designs.len() as f64 + spec.algorithms.len() as f64;
    let mut trace_bytes = sampled * traced * steps * 18.0 * 8.0;
    // A car with a seat mass takes the seated path, which holds one design's
    // whole response (and its weighted signals) per thread at a time.
    if spec.vehicle.seats.has_dofs() {
        let seats = spec.vehicle.seats.iter().count() as f64;
        let threads = rayon::current_num_threads() as f64;
        trace_bytes += threads * (steps + 1.0) * (24.0 + 2.0 * seats) * 8.0;
    }
    // The wheel inputs of every scenario of every sampled road set, kept for
    // the whole run: (steps + 1) × 4 heights each.
    let scenario_bytes = match &spec.scenarios {
        Some(sc) => {
            let n = sc.realisations as f64
                * sc.loads.len().max(1) as f64
                * sc.speeds.len().max(1) as f64;
            n * sampled * (steps + 1.0) * 32.0
        }
        None => 0.0,
    };
    let need = road_bytes + history_bytes + validation_bytes + trace_bytes + scenario_bytes;
    let have = available_memory();
    if need > 0.5 * have {
        let (key, part) = [
            ("roads", road_bytes),
            ("algorithms", history_bytes),
            ("validation.realisations", validation_bytes),
            ("simulation.dt", trace_bytes),
            ("scenarios.realisations", scenario_bytes),
        ]
        .into_iter()
        .fold(("roads", 0.0), |a, b| if b.1 > a.1 { b } else { a });
        return Err((
            key.into(),
            format!(
                "this study needs about {} of memory ({} of it for `{key}`); this process may use {} (the least of the machine's available memory, its address-space limit and its cgroup's)",
                gib(need),
                gib(part),
                gib(have)
            ),
        ));
    }
    Ok(())
}

/// The largest exact-hypervolume work a generation may ask for: front
/// points to the power of the objectives less one (5 objectives at a
/// population of 300, 3 at 1e5 points).
pub const MAX_HYPERVOLUME_WORK: f64 = 1e10;

/// Nodes a YAML text may expand to, aliases counted each time they are used.
pub const MAX_YAML_NODES: u64 = 1_000_000;

/// Bytes of scalars a YAML text may expand to, aliases counted each time.
pub const MAX_YAML_BYTES: u64 = 64 << 20;

/// Counts a YAML document's nodes and scalar bytes as a deserializer expands
/// them (an alias as many times as it is used) without building any of
/// them, and stops at the first budget it exceeds.
struct Budget {
    nodes: std::cell::Cell<u64>,
    bytes: std::cell::Cell<u64>,
}

impl Budget {
    fn node<E: serde::de::Error>(&self, bytes: usize) -> Result<(), E> {
        self.nodes.set(self.nodes.get() + 1);
        self.bytes.set(self.bytes.get() + bytes as u64);
        if self.nodes.get() > MAX_YAML_NODES {
            return Err(E::custom("node budget"));
        }
        if self.bytes.get() > MAX_YAML_BYTES {
            return Err(E::custom("byte budget"));
        }
        Ok(())
    }
}

struct Count<'a>(&'a Budget);

impl<'de> serde::de::DeserializeSeed<'de> for Count<'_> {
    type Value = ();
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> serde::de::Visitor<'de> for Count<'_> {
    type Value = ();
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("any YAML node")
    }
    fn visit_bool<E: serde::de::Error>(self, _: bool) -> Result<(), E> {
        self.0.node(1)
    }
    fn visit_i64<E: serde::de::Error>(self, _: i64) -> Result<(), E> {
        self.0.node(8)
    }
    fn visit_u64<E: serde::de::Error>(self, _: u64) -> Result<(), E> {
        self.0.node(8)
    }
    fn visit_f64<E: serde::de::Error>(self, _: f64) -> Result<(), E> {
        self.0.node(8)
    }
    fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<(), E> {
        self.0.node(s.len())
    }
    fn visit_bytes<E: serde::de::Error>(self, b: &[u8]) -> Result<(), E> {
        self.0.node(b.len())
    }
    fn visit_unit<E: serde::de::Error>(self) -> Result<(), E> {
        self.0.node(0)
    }
    fn visit_none<E: serde::de::Error>(self) -> Result<(), E> {
        self.0.node(0)
    }
    fn visit_some<D: serde::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
    fn visit_newtype_struct<D: serde::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        self.0.node(0)?;
        while seq.next_element_seed(Count(self.0))?.is_some() {}
        Ok(())
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        self.0.node(0)?;
        while map.next_key_seed(Count(self.0))?.is_some() {
            map.next_value_seed(Count(self.0))?;
        }
        Ok(())
    }
    fn visit_enum<A: serde::de::EnumAccess<'de>>(self, data: A) -> Result<(), A::Error> {
        use serde::de::VariantAccess;
        let ((), v) = data.variant_seed(Count(self.0))?;
        v.newtype_variant_seed(Count(self.0))
    }
}

/// Refuses a YAML text whose aliases expand beyond [`MAX_YAML_NODES`] nodes
/// or [`MAX_YAML_BYTES`] bytes of scalars (an alias bomb), naming the
/// anchors it defines; syntax errors are left to the parser that follows.
pub fn yaml_budget(text: &str) -> Result<(), String> {
    let budget = Budget {
        nodes: std::cell::Cell::new(0),
        bytes: std::cell::Cell::new(0),
    };
    let de = serde_yaml::Deserializer::from_str(text);
    match serde::de::DeserializeSeed::deserialize(Count(&budget), de) {
        Err(e) if e.to_string().contains(" budget") => {
            let mut anchors: Vec<String> = text
                .split('&')
                .skip(1)
                .filter_map(|s| {
                    let name: String = s
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == '-')
                        .take(40)
                        .collect();
                    (!name.is_empty()).then_some(name)
                })
                .collect();
            anchors.dedup();
            anchors.truncate(3);
            let named = if anchors.is_empty() {
                String::new()
            } else {
                format!(
                    " (anchors {})",
                    anchors
                        .iter()
                        .map(|a| format!("`{}`", crate::error::token(a)))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            };
            Err(format!(
                "its aliases{named} expand to more than {MAX_YAML_NODES} nodes or {} MiB: an alias bomb, not a spec",
                MAX_YAML_BYTES >> 20
            ))
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_sizes_are_binomials_and_refuse_what_cannot_be_listed() {
        use crate::optim::weighted_sum::simplex_lattice;
        for (m, h) in [(2, 9), (3, 4), (3, 12), (5, 3), (1, 7)] {
            assert_eq!(
                lattice_size(m, h),
                Some(simplex_lattice(m, h).len() as u128),
                "{m} {h}"
            );
        }
        assert_eq!(lattice_size(3, 1_000_000_000), None);
        assert_eq!(lattice_size(40, 40), None);
        assert_eq!(lattice_size(3, usize::MAX), None);
    }
}
