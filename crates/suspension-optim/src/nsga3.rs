//! NSGA-III (Deb & Jain 2014): elitist survival by non-dominated rank, then, in
//! the last front that fits only in part, niching on Das–Dennis reference
//! directions in a normalised objective space (ideal point, extreme points by
//! the achievement scalarising function, hyperplane intercepts with the
//! degenerate-case fallback), as pymoo implements it.
//!
//! Constraints as in pymoo's survival: the feasible designs compete by rank
//! and niche; infeasible ones fill what is left, least violation first.

use nalgebra::{DMatrix, DVector};
use rand::RngExt;
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

use super::ga::{evolve, Budget, Survival};
use super::operators::Variation;
use super::params::{GaSettings, OwnKeys};
use super::pareto::sort_fronts;
use super::weighted_sum::simplex_lattice;
use super::{Control, Evaluation, Individual, Problem, RunResult, Stopped};

/// NSGA-III's parameters: the shared budget and operators (pymoo's NSGA-III
/// defaults: SBX η 30, crossover probability 1) and its reference directions.
pub type Nsga3Params = GaSettings<Nsga3Keys>;

/// NSGA-III's own keys.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Nsga3Keys {
    /// Das–Dennis divisions of the outer layer of reference directions;
    /// omitted: the most that give no more directions than the population.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub partitions: Option<usize>,
    /// Divisions of an inner layer, halfway to the simplex's centre (Deb & Jain's
    /// two-layer directions for many objectives); omitted: one layer.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_partitions: Option<usize>,
}

impl OwnKeys for Nsga3Keys {
    const KEYS: &'static [&'static str] = &["partitions", "inner_partitions"];

    fn default_variation() -> Variation {
        Variation {
            crossover_eta: 30.0,
            crossover_prob: 1.0,
            ..Variation::default()
        }
    }
}

impl Nsga3Params {
    /// The reference directions for `n_obj` objectives.
    pub fn directions(&self, n_obj: usize) -> Vec<Vec<f64>> {
        let outer = self.own.partitions.unwrap_or_else(|| {
            let mut h = 1;
            while simplex_lattice(n_obj, h + 1).len() <= self.population
                && simplex_lattice(n_obj, h + 1).len() > simplex_lattice(n_obj, h).len()
            {
                h += 1;
            }
            h
        });
        reference_directions(n_obj, outer, self.own.inner_partitions)
    }

    /// Checks the budget, the operators and the directions for `n_obj` objectives.
    pub fn validate(&self, n_obj: usize) -> Result<(), String> {
        self.validate_budget()?;
        if self.own.partitions == Some(0) || self.own.inner_partitions == Some(0) {
            return Err("partitions: expected at least 1 division".into());
        }
        let n = self.directions(n_obj).len();
        if n > self.population {
            return Err(format!(
                "partitions: {n} reference directions for a population of {}; expected no more directions than individuals",
                self.population
            ));
        }
        Ok(())
    }
}

/// Das–Dennis reference directions: every point of the unit simplex whose
/// coordinates are multiples of `1/outer`, and, with `inner`, a second lattice
/// shrunk halfway towards the simplex's centre.
pub fn reference_directions(m: usize, outer: usize, inner: Option<usize>) -> Vec<Vec<f64>> {
    let mut dirs = simplex_lattice(m, outer);
    if let Some(h) = inner {
        let centre = 1.0 / m as f64;
        dirs.extend(
            simplex_lattice(m, h)
                .into_iter()
                .map(|d| d.iter().map(|x| 0.5 * x + 0.5 * centre).collect()),
        );
    }
    dirs
}

/// What NSGA-III carries between generations to normalise the objectives.
struct Normaliser {
    ideal: Vec<f64>,
    worst: Vec<f64>,
    extremes: Option<Vec<Vec<f64>>>,
}

impl Normaliser {
    fn new(m: usize) -> Self {
        Normaliser {
            ideal: vec![f64::INFINITY; m],
            worst: vec![f64::NEG_INFINITY; m],
            extremes: None,
        }
    }

    /// Updates the ideal, worst and extreme points with the candidates `f`
    /// (every feasible member of the pool; `nd` their first front) and returns
    /// the nadir estimate, as pymoo 0.6.1.5's `HyperplaneNormalization`.
    fn update(&mut self, f: &[&[f64]], nd: &[usize]) -> Vec<f64> {
        let m = self.ideal.len();
        for p in f {
            for k in 0..m {
                self.ideal[k] = self.ideal[k].min(p[k]);
                self.worst[k] = self.worst[k].max(p[k]);
            }
        }
        // Extreme points: per axis, the front member (or previous extreme) that
        // minimises the achievement scalarising function with weights e_k
        // (1e-6 elsewhere); differences below 1e-3 count as 0, as in pymoo.
        let mut pool: Vec<Vec<f64>> = self.extremes.clone().unwrap_or_default();
        pool.extend(nd.iter().map(|&i| f[i].to_vec()));
        let extremes: Vec<Vec<f64>> = (0..m)
            .map(|axis| {
                let asf = |p: &Vec<f64>| {
                    (0..m)
                        .map(|k| {
                            let d = p[k] - self.ideal[k];
                            let d = if d < 1e-3 { 0.0 } else { d };
                            if k == axis {
                                d
                            } else {
                                d * 1e6
                            }
                        })
                        .fold(f64::NEG_INFINITY, f64::max)
                };
                let mut best = 0;
                for (i, p) in pool.iter().enumerate() {
                    if asf(p) < asf(&pool[best]) {
                        best = i;
                    }
                }
                pool[best].clone()
            })
            .collect();
        self.extremes = Some(extremes.clone());
        let worst_of = |members: &mut dyn Iterator<Item = &[f64]>| {
            let mut w = vec![f64::NEG_INFINITY; m];
            for p in members {
                for k in 0..m {
                    w[k] = w[k].max(p[k]);
                }
            }
            w
        };
        let worst_of_population = worst_of(&mut f.iter().copied());
        let worst_of_front = worst_of(&mut nd.iter().map(|&i| f[i]));
        nadir_point(
            &extremes,
            &self.ideal,
            &self.worst,
            &worst_of_front,
            &worst_of_population,
        )
    }
}

/// pymoo 0.6.1.5's `get_nadir_point`: the ideal point plus the intercepts of
/// the hyperplane through the extreme points, each capped at the worst point
/// seen so far (an infinite intercept, a plane parallel to an axis, is capped
/// too); where the plane cannot be solved, does not reproduce, or has an
/// intercept at or below 10⁻⁶ (negative ones included), the worst of the first
/// front; on any axis whose range is then at most 10⁻⁶, the worst of the
/// population.
fn nadir_point(
    extremes: &[Vec<f64>],
    ideal: &[f64],
    worst: &[f64],
    worst_of_front: &[f64],
    worst_of_population: &[f64],
) -> Vec<f64> {
    let m = ideal.len();
    let intercepts = || -> Option<Vec<f64>> {
        let a = DMatrix::from_fn(m, m, |i, k| extremes[i][k] - ideal[k]);
        let b = DVector::from_element(m, 1.0);
        let plane = a.clone().lu().solve(&b)?;
        let back = &a * &plane;
        // numpy's allclose: |a − b| ≤ atol + rtol·|b|, NaN never close.
        if !back.iter().all(|v| (v - 1.0).abs() <= 1e-8 + 1e-5) {
            return None;
        }
        let icpt: Vec<f64> = plane.iter().map(|p| 1.0 / p).collect();
        if icpt.iter().any(|v| *v <= 1e-6) {
            return None;
        }
        Some(icpt)
    };
    let mut nadir = match intercepts() {
        Some(icpt) => (0..m)
            .map(|k| {
                let n = ideal[k] + icpt[k];
                if n > worst[k] {
                    worst[k]
                } else {
                    n
                }
            })
            .collect(),
        None => worst_of_front.to_vec(),
    };
    for k in 0..m {
        if nadir[k] - ideal[k] <= 1e-6 {
            nadir[k] = worst_of_population[k];
        }
    }
    nadir
}

/// Each point's nearest reference direction (perpendicular distance in the
/// normalised space) and that distance.
fn associate(
    f: &[&[f64]],
    dirs: &[Vec<f64>],
    ideal: &[f64],
    nadir: &[f64],
) -> (Vec<usize>, Vec<f64>) {
    let m = ideal.len();
    let units: Vec<Vec<f64>> = dirs
        .iter()
        .map(|d| {
            let n = d.iter().map(|x| x * x).sum::<f64>().sqrt();
            d.iter().map(|x| x / n).collect()
        })
        .collect();
    let mut niche = Vec::with_capacity(f.len());
    let mut dist = Vec::with_capacity(f.len());
    for p in f {
        let q: Vec<f64> = (0..m)
            .map(|k| {
                let den = nadir[k] - ideal[k];
                (p[k] - ideal[k]) / if den == 0.0 { 1e-12 } else { den }
            })
            .collect();
        let mut best = (0, f64::INFINITY);
        for (j, u) in units.iter().enumerate() {
            let proj: f64 = q.iter().zip(u).map(|(a, b)| a * b).sum();
            let d2: f64 = q.iter().zip(u).map(|(a, b)| (a - proj * b).powi(2)).sum();
            let d = d2.sqrt();
            if d < best.1 {
                best = (j, d);
            }
        }
        niche.push(best.0);
        dist.push(best.1);
    }
    (niche, dist)
}

/// Shuffles in place (Fisher–Yates).
fn shuffle<T>(rng: &mut Pcg64, v: &mut [T]) {
    for i in (1..v.len()).rev() {
        let j = rng.random_range(0..=i);
        v.swap(i, j);
    }
}

/// Chooses `n` members of the last front: repeatedly the least crowded
/// reference directions (ties at random); an empty niche takes its closest
/// member, a crowded one a random member.
fn niching(
    rng: &mut Pcg64,
    n: usize,
    niche_count: &mut [usize],
    niche: &[usize],
    dist: &[f64],
) -> Vec<usize> {
    let mut open = vec![true; niche.len()];
    let mut chosen = Vec::with_capacity(n);
    while chosen.len() < n {
        let wanted = n - chosen.len();
        let mut niches: Vec<usize> = (0..niche.len())
            .filter(|&i| open[i])
            .map(|i| niche[i])
            .collect();
        niches.sort_unstable();
        niches.dedup();
        let least = niches
            .iter()
            .map(|&j| niche_count[j])
            .min()
            .expect("members left");
        let mut next: Vec<usize> = niches
            .into_iter()
            .filter(|&j| niche_count[j] == least)
            .collect();
        shuffle(rng, &mut next);
        next.truncate(wanted);
        for j in next {
            let mut members: Vec<usize> = (0..niche.len())
                .filter(|&i| open[i] && niche[i] == j)
                .collect();
            shuffle(rng, &mut members);
            let pick = if niche_count[j] == 0 {
                let mut best = members[0];
                for &i in &members {
                    if dist[i] < dist[best] {
                        best = i;
                    }
                }
                best
            } else {
                members[0]
            };
            open[pick] = false;
            chosen.push(pick);
            niche_count[j] += 1;
        }
    }
    chosen
}

/// Keeps `size` of `pool`: the feasible ones by rank and niche, then the
/// infeasible by violation.
fn survive(
    rng: &mut Pcg64,
    pool: Vec<Individual>,
    size: usize,
    dirs: &[Vec<f64>],
    norm: &mut Normaliser,
) -> Vec<Individual> {
    let (feasible, mut infeasible): (Vec<usize>, Vec<usize>) =
        (0..pool.len()).partition(|&i| pool[i].eval.feasible());
    let mut keep: Vec<usize> = Vec::with_capacity(size);
    if !feasible.is_empty() {
        let target = size.min(feasible.len());
        let evals: Vec<&Evaluation> = feasible.iter().map(|&i| &pool[i].eval).collect();
        let mut fronts = sort_fronts(&evals);
        // Only the fronts needed to fill the population take part.
        let mut count = 0;
        let mut used = 0;
        while count < target {
            count += fronts[used].len();
            used += 1;
        }
        fronts.truncate(used);
        // The normalisation sees every feasible candidate (pymoo updates it
        // before cutting the fronts), its extremes the first front.
        let candidates: Vec<&[f64]> = evals.iter().map(|e| e.objectives.as_slice()).collect();
        let nadir = norm.update(&candidates, &fronts[0]);
        let members: Vec<usize> = fronts.iter().flatten().copied().collect();
        let f: Vec<&[f64]> = members
            .iter()
            .map(|&k| pool[feasible[k]].eval.objectives.as_slice())
            .collect();
        let (niche, dist) = associate(&f, dirs, &norm.ideal, &nadir);
        let last_start = members.len() - fronts[used - 1].len();
        if count == target {
            keep.extend(members.iter().map(|&k| feasible[k]));
        } else {
            let mut niche_count = vec![0usize; dirs.len()];
            for &j in &niche[..last_start] {
                niche_count[j] += 1;
            }
            keep.extend(members[..last_start].iter().map(|&k| feasible[k]));
            let picked = niching(
                rng,
                target - last_start,
                &mut niche_count,
                &niche[last_start..],
                &dist[last_start..],
            );
            keep.extend(
                picked
                    .into_iter()
                    .map(|p| feasible[members[last_start + p]]),
            );
        }
    }
    infeasible.sort_by(|&a, &b| {
        pool[a]
            .eval
            .total_violation()
            .total_cmp(&pool[b].eval.total_violation())
            .then(a.cmp(&b))
    });
    keep.extend(infeasible.into_iter().take(size - keep.len()));
    let mut slots: Vec<Option<Individual>> = pool.into_iter().map(Some).collect();
    keep.into_iter()
        .map(|i| slots[i].take().expect("each index kept once"))
        .collect()
}

/// NSGA-III's survival (rank, then niching on the reference directions, with
/// the normalisation it carries between generations) and pymoo's tournament
/// (the smaller violation wins; between feasible designs the first contestant,
/// itself drawn at random).
struct Niching {
    dirs: Vec<Vec<f64>>,
    norm: Normaliser,
    violation: Vec<f64>,
}

impl Survival for Niching {
    fn survive(&mut self, rng: &mut Pcg64, pool: Vec<Individual>, size: usize) -> Vec<Individual> {
        let pop = survive(rng, pool, size, &self.dirs, &mut self.norm);
        self.violation = pop.iter().map(|i| i.eval.total_violation()).collect();
        pop
    }

    fn better(&self, a: usize, b: usize) -> bool {
        self.violation[a] < self.violation[b]
    }

    fn eliminates_duplicates(&self) -> bool {
        true
    }
}

/// Runs NSGA-III on `problem` from `seed`; a pure function of its arguments.
pub fn run(
    problem: &dyn Problem,
    params: &Nsga3Params,
    seed: u64,
    control: &mut Control,
) -> Result<RunResult, Stopped> {
    let mut niching = Niching {
        dirs: params.directions(problem.n_obj()),
        norm: Normaliser::new(problem.n_obj()),
        violation: Vec::new(),
    };
    evolve(
        problem,
        Budget::from(params),
        &params.variation(),
        seed,
        control,
        &mut niching,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn das_dennis_directions_have_the_known_counts() {
        // C(H + M − 1, M − 1): 91 for 3 objectives and 12 divisions.
        assert_eq!(reference_directions(3, 12, None).len(), 91);
        assert_eq!(reference_directions(3, 15, None).len(), 136);
        // Two layers for 8 objectives (Deb & Jain): 120 + 36 = 156.
        let two = reference_directions(8, 3, Some(2));
        assert_eq!(two.len(), 156);
        for d in &two {
            assert!((d.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            assert!(d.iter().all(|x| *x >= 0.0));
        }
        // The inner layer never touches the simplex's boundary.
        assert!(two[120..].iter().all(|d| d.iter().all(|x| *x >= 0.5 / 8.0)));
        // Automatic: as many directions as fit in the population.
        assert_eq!(Nsga3Params::new(92, 1).directions(3).len(), 91);
        assert_eq!(Nsga3Params::new(150, 1).directions(3).len(), 136);
    }

    #[test]
    fn niching_fills_empty_niches_with_their_closest_members_first() {
        let mut rng = Pcg64::seed_from_u64(3);
        // Niche 0 holds one survivor already; niche 1 is empty with two
        // candidates; niche 2 is empty with one.
        let mut count = vec![1, 0, 0];
        let niche = [1, 1, 2, 0];
        let dist = [0.5, 0.1, 0.3, 0.0];
        let picked = niching(&mut rng, 2, &mut count, &niche, &dist);
        let mut p = picked.clone();
        p.sort();
        assert_eq!(
            p,
            vec![1, 2],
            "the closest of niche 1 and the one of niche 2"
        );
        assert_eq!(count, vec![1, 1, 1]);
    }

    #[test]
    fn the_nadir_of_a_linear_front_is_found_from_its_extremes() {
        // Points on the plane f1 + f2 + f3 = 2: the intercepts are 2 each.
        let pts: Vec<Vec<f64>> = vec![
            vec![2.0, 0.0, 0.0],
            vec![0.0, 2.0, 0.0],
            vec![0.0, 0.0, 2.0],
            vec![1.0, 1.0, 0.0],
            vec![0.5, 0.5, 1.0],
        ];
        let f: Vec<&[f64]> = pts.iter().map(|p| p.as_slice()).collect();
        let mut n = Normaliser::new(3);
        let nadir = n.update(&f, &[0, 1, 2, 3, 4]);
        for v in nadir {
            assert!((v - 2.0).abs() < 1e-9, "{v}");
        }
    }

    #[test]
    fn the_worst_point_is_taken_over_every_feasible_candidate() {
        // A front whose hyperplane has intercepts 3 while its own members reach
        // only 2; a dominated candidate reaches 2.5: the nadir is capped there,
        // at the worst of all candidates (pymoo 0.6.1.5), not of the front.
        let pts: Vec<Vec<f64>> = vec![
            vec![2.0, 1.0, 0.0],
            vec![0.0, 2.0, 1.0],
            vec![1.0, 0.0, 2.0],
            vec![2.5, 2.5, 2.5],
        ];
        let f: Vec<&[f64]> = pts.iter().map(|p| p.as_slice()).collect();
        let mut n = Normaliser::new(3);
        assert_eq!(n.update(&f, &[0, 1, 2]), vec![2.5; 3]);
        assert_eq!(n.worst, vec![2.5; 3]);
    }

    #[test]
    fn each_nadir_fallback_is_pymoos() {
        let ideal = [0.0; 3];
        let worst = [5.0, 6.0, 7.0];
        let front = [1.0, 2.0, 3.0];
        let population = [4.0, 4.5, 4.8];
        let nadir = |e: Vec<Vec<f64>>| nadir_point(&e, &ideal, &worst, &front, &population);
        // Intercepts 2: the ideal plus the intercepts.
        let plane = vec![
            vec![2.0, 0.0, 0.0],
            vec![0.0, 2.0, 0.0],
            vec![0.0, 0.0, 2.0],
        ];
        assert_eq!(nadir(plane), vec![2.0, 2.0, 2.0]);
        // Intercepts beyond the worst point are capped at it.
        let wide = vec![
            vec![9.0, 0.0, 0.0],
            vec![0.0, 9.0, 0.0],
            vec![0.0, 0.0, 9.0],
        ];
        assert_eq!(nadir(wide), worst.to_vec());
        // A singular plane (every extreme the same point): the worst of the front.
        assert_eq!(nadir(vec![vec![1.0, 1.0, 1.0]; 3]), front.to_vec());
        // A negative intercept (x1 + x2 − 2·x3 = 1): the worst of the front.
        let tilted = vec![
            vec![1.0, 0.0, 0.0],
            vec![0.0, 1.0, 0.0],
            vec![1.0, 1.0, 0.5],
        ];
        assert_eq!(nadir(tilted), front.to_vec());
        // A plane parallel to the third axis (x1 + x2 = 1): its infinite
        // intercept is capped at the worst point, not rejected.
        let parallel = vec![
            vec![1.0, 0.0, 0.0],
            vec![0.0, 1.0, 0.0],
            vec![1.0, 0.0, 1.0],
        ];
        assert_eq!(nadir(parallel), vec![1.0, 1.0, 7.0]);
        // A range of at most 1e-6 on an axis: the worst of the population there.
        let flat = nadir_point(
            &vec![vec![1.0, 1.0, 1.0]; 3],
            &ideal,
            &worst,
            &[1.0, 2.0, 0.0],
            &population,
        );
        assert_eq!(flat, vec![1.0, 2.0, 4.8]);
    }
}
