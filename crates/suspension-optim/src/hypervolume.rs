//! Exact hypervolume of a point set against a reference point, by a sweep in two
//! dimensions and slicing (one dimension at a time) above that.

use super::pareto::non_dominated;

/// Volume of the region dominated by `points` and bounded by `reference`
/// (minimisation); points not strictly better than the reference in every
/// objective contribute nothing.
pub fn hypervolume(points: &[Vec<f64>], reference: &[f64]) -> f64 {
    let inside: Vec<Vec<f64>> = points
        .iter()
        .filter(|p| p.iter().zip(reference).all(|(a, r)| a.is_finite() && a < r))
        .cloned()
        .collect();
    if inside.is_empty() {
        return 0.0;
    }
    let keep = non_dominated(&inside);
    let mut pts: Vec<Vec<f64>> = keep.into_iter().map(|i| inside[i].clone()).collect();
    pts.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
    pts.dedup();
    slice(&mut pts, reference)
}

fn slice(pts: &mut [Vec<f64>], reference: &[f64]) -> f64 {
    let m = reference.len();
    match m {
        0 => 1.0,
        1 => pts.iter().map(|p| reference[0] - p[0]).fold(0.0, f64::max),
        2 => {
            pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
            let mut area = 0.0;
            let mut y = reference[1];
            for p in pts.iter() {
                if p[1] < y {
                    area += (reference[0] - p[0]) * (y - p[1]);
                    y = p[1];
                }
            }
            area
        }
        3 => {
            // Sweep f3 upwards, keeping the 2-D non-dominated staircase of the
            // points below (sorted by f1, so f2 falls): each level inserts one
            // point and re-measures the staircase, O(n²) in all.
            pts.sort_by(|a, b| a[2].total_cmp(&b[2]));
            let mut stair: Vec<(f64, f64)> = Vec::new();
            let mut vol = 0.0;
            for i in 0..pts.len() {
                let (x, y) = (pts[i][0], pts[i][1]);
                if !stair.iter().any(|&(qx, qy)| qx <= x && qy <= y) {
                    stair.retain(|&(qx, qy)| !(qx >= x && qy >= y));
                    let at = stair.partition_point(|&(qx, _)| qx < x);
                    stair.insert(at, (x, y));
                }
                let top = if i + 1 < pts.len() {
                    pts[i + 1][2]
                } else {
                    reference[2]
                };
                let h = top - pts[i][2];
                if h > 0.0 {
                    let mut area = 0.0;
                    let mut ceiling = reference[1];
                    for &(qx, qy) in &stair {
                        area += (reference[0] - qx) * (ceiling - qy);
                        ceiling = qy;
                    }
                    vol += h * area;
                }
            }
            vol
        }
        _ => {
            // Sweep the last objective upwards: between consecutive levels the
            // dominated cross-section is the (m−1)-volume of the points below.
            pts.sort_by(|a, b| a[m - 1].total_cmp(&b[m - 1]));
            let mut vol = 0.0;
            let mut below: Vec<Vec<f64>> = Vec::new();
            for i in 0..pts.len() {
                below.push(pts[i][..m - 1].to_vec());
                let top = if i + 1 < pts.len() {
                    pts[i + 1][m - 1]
                } else {
                    reference[m - 1]
                };
                let h = top - pts[i][m - 1];
                if h > 0.0 {
                    let keep = non_dominated(&below);
                    let mut front: Vec<Vec<f64>> =
                        keep.into_iter().map(|k| below[k].clone()).collect();
                    below = front.clone();
                    vol += h * slice(&mut front, &reference[..m - 1]);
                }
            }
            vol
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn hand_computed_values() {
        // Two boxes of 2×1 and 1×2 overlapping in a 1×1 square: 3.
        let pts = vec![vec![0.0, 1.0], vec![1.0, 0.0]];
        assert!((hypervolume(&pts, &[2.0, 2.0]) - 3.0).abs() < 1e-12);
        // A single 3-D point: the box volume.
        assert!((hypervolume(&[vec![0.5, 0.5, 0.5]], &[1.0, 1.0, 1.0]) - 0.125).abs() < 1e-15);
        // Points outside the reference contribute nothing; dominated points add nothing.
        let pts = vec![vec![0.0, 0.0], vec![0.5, 0.5], vec![3.0, 0.0]];
        assert!((hypervolume(&pts, &[1.0, 1.0]) - 1.0).abs() < 1e-15);
        assert_eq!(hypervolume(&[], &[1.0, 1.0]), 0.0);
    }

    fn inclusion_exclusion(pts: &[Vec<f64>], r: &[f64]) -> f64 {
        let n = pts.len();
        let mut total = 0.0;
        for mask in 1u32..(1 << n) {
            let mut corner = vec![f64::NEG_INFINITY; r.len()];
            for (i, p) in pts.iter().enumerate() {
                if mask & (1 << i) != 0 {
                    for k in 0..r.len() {
                        corner[k] = corner[k].max(p[k]);
                    }
                }
            }
            let vol: f64 = corner
                .iter()
                .zip(r)
                .map(|(c, r)| (r - c).max(0.0))
                .product();
            total += if mask.count_ones() % 2 == 1 {
                vol
            } else {
                -vol
            };
        }
        total
    }

    #[test]
    fn slicing_agrees_with_inclusion_exclusion() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
        for m in [2usize, 3, 4] {
            for _ in 0..40 {
                let n = 1 + (rng.random::<u32>() % 9) as usize;
                let pts: Vec<Vec<f64>> = (0..n)
                    .map(|_| (0..m).map(|_| rng.random::<f64>()).collect())
                    .collect();
                let r = vec![1.0; m];
                let (a, b) = (hypervolume(&pts, &r), inclusion_exclusion(&pts, &r));
                assert!((a - b).abs() < 1e-12, "m={m} n={n}: {a} vs {b}");
            }
        }
    }
}
