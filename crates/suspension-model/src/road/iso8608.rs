//! ISO 8608 random road profiles as a sum of sinusoids with random phases.

use std::path::Path;

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Reference spatial frequency `n0` in cycles/m.
pub const N0: f64 = 0.1;
/// Lowest spatial frequency of the sum, cycles/m.
pub const N_LOW: f64 = 0.011;
/// Highest spatial frequency of the sum, cycles/m.
pub const N_HIGH: f64 = 2.83;

/// How the left and right tracks relate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Tracks {
    /// Independent random phases on each track.
    #[default]
    Independent,
    /// The same profile under both tracks (no roll excitation).
    Identical,
}

/// An ISO 8608 segment of a road sequence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IsoSegment {
    /// Road class `A` (best) to `H` (worst).
    pub class: char,
    /// Length in m.
    pub length: f64,
    /// Seed of the random phases.
    pub seed: u64,
    /// How the two tracks relate.
    #[serde(default)]
    pub tracks: Tracks,
    /// Length in m of the raised-cosine fade at each end, so the segment joins its
    /// neighbours without a step.
    #[serde(default = "default_taper")]
    pub taper: f64,
    /// Number of sinusoids in the band.
    #[serde(default = "default_terms")]
    pub terms: usize,
    /// Spatial-frequency band `[low, high]` in cycles/m (ISO 8608's 0.011–2.83 by
    /// default); a narrower band makes, for example, a long-wave road.
    #[serde(default = "default_band")]
    pub band: [f64; 2],
    /// Which realisation of the seed's road this is: 0 is the road as written,
    /// r > 0 draws its phases from a stream of its own for (seed, r). Set by
    /// [`crate::road::RoadSpec::realisation`], never by a spec.
    #[serde(skip_deserializing, skip_serializing_if = "is_zero")]
    pub realisation: u64,
}

fn is_zero(r: &u64) -> bool {
    *r == 0
}

/// The random-number generator of realisation `r` of a segment seeded `seed`.
///
/// Realisation 0 is the seed's own generator (the road as written). Realisation
/// r > 0 runs on a PCG stream (the generator's increment) chosen by the pair
/// (seed, r), from a state mixed from both, so two different pairs never share
/// a sequence: a seed's realisation r is not another seed's realisation r'.
pub fn phase_rng(seed: u64, r: u64) -> Pcg64 {
    if r == 0 {
        return Pcg64::seed_from_u64(seed);
    }
    let mix = |mut z: u64| {
        // SplitMix64's finaliser.
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let state = ((mix(seed) as u128) << 64) | mix(r ^ mix(seed)) as u128;
    // Pcg64 makes the increment `stream << 1 | 1`: r in the low bits, the seed
    // in the high ones (all but its top bit).
    let stream = ((seed as u128) << 63) | r as u128;
    Pcg64::new(state, stream)
}

fn default_band() -> [f64; 2] {
    [N_LOW, N_HIGH]
}

fn default_taper() -> f64 {
    5.0
}

fn default_terms() -> usize {
    1000
}

/// `Gd(n0)` in m³ for a class letter: `16·4^k·10⁻⁶` with `k = 0` for class A.
pub fn class_gd0(class: char) -> Option<f64> {
    let k = "ABCDEFGH".find(class.to_ascii_uppercase())?;
    Some(16.0 * 4f64.powi(k as i32) * 1e-6)
}

/// Displacement PSD `Gd(n) = Gd(n0)·(n/n0)^−2` in m³ (waviness 2).
pub fn psd(gd0: f64, n: f64) -> f64 {
    gd0 * (n / N0).powi(-2)
}

/// Variance of a profile limited to `band` cycles/m: `Gd(n0)·n0²·(1/n_low − 1/n_high)`, in m².
pub fn band_variance(gd0: f64, band: [f64; 2]) -> f64 {
    gd0 * N0 * N0 * (1.0 / band[0] - 1.0 / band[1])
}

impl IsoSegment {
    /// Checks the class, length, taper and number of terms.
    pub fn validate(&self, spec_file: &Path, field: &str) -> Result<()> {
        if class_gd0(self.class).is_none() {
            return Err(Error::input(
                spec_file,
                Some(&format!("{field}.class")),
                format!("expected a class letter A to H, got `{}`", self.class),
            ));
        }
        if !(self.taper.is_finite() && self.taper >= 0.0 && 2.0 * self.taper <= self.length) {
            return Err(Error::input(
                spec_file,
                Some(&format!("{field}.taper")),
                format!(
                    "expected a fade length from 0 to half the segment's length, got {}",
                    self.taper
                ),
            ));
        }
        if !(self.band[0].is_finite()
            && self.band[0] > 0.0
            && self.band[1] > self.band[0]
            && self.band[1].is_finite())
        {
            return Err(Error::input(
                spec_file,
                Some(&format!("{field}.band")),
                format!(
                    "expected [low, high] cycles/m with 0 < low < high, got {:?}",
                    self.band
                ),
            ));
        }
        if self.terms == 0 {
            return Err(Error::input(
                spec_file,
                Some(&format!("{field}.terms")),
                "expected at least one sinusoid",
            ));
        }
        Ok(())
    }

    /// Frequencies (cycles/m), amplitudes (m) and phases (rad) of each track's sinusoids.
    pub fn components(&self) -> (Vec<f64>, Vec<f64>, [Vec<f64>; 2]) {
        let gd0 = class_gd0(self.class).expect("validated class");
        let [lo, hi] = self.band;
        let dn = (hi - lo) / self.terms as f64;
        let freq: Vec<f64> = (0..self.terms)
            .map(|i| lo + (i as f64 + 0.5) * dn)
            .collect();
        let amp = freq
            .iter()
            .map(|&n| (2.0 * psd(gd0, n) * dn).sqrt())
            .collect();
        let mut rng = phase_rng(self.seed, self.realisation);
        let two_pi = 2.0 * std::f64::consts::PI;
        let left: Vec<f64> = (0..self.terms)
            .map(|_| two_pi * rng.random::<f64>())
            .collect();
        let right = match self.tracks {
            Tracks::Identical => left.clone(),
            Tracks::Independent => (0..self.terms)
                .map(|_| two_pi * rng.random::<f64>())
                .collect(),
        };
        (freq, amp, [left, right])
    }

    /// Adds this segment, starting at `start` m, onto the sampled tracks at `x`.
    ///
    /// Each sinusoid is advanced along the samples by a complex rotation,
    /// re-anchored exactly every 512 samples so rounding cannot accumulate.
    pub fn add_to(&self, start: f64, x: &[f64], left: &mut [f64], right: &mut [f64]) {
        let (freq, amp, phases) = self.components();
        let end = start + self.length;
        let lo = x.partition_point(|&v| v < start);
        let hi = x.partition_point(|&v| v <= end);
        if lo >= hi {
            return;
        }
        let two_pi = 2.0 * std::f64::consts::PI;
        let mut sums = [vec![0.0; hi - lo], vec![0.0; hi - lo]];
        for (track, ph) in phases.iter().enumerate() {
            let out = &mut sums[track];
            for t in 0..freq.len() {
                let w = two_pi * freq[t];
                let mut i = lo;
                while i < hi {
                    let block_end = (i + 512).min(hi);
                    let (mut s, mut c) = (w * (x[i] - start) + ph[t]).sin_cos();
                    let step = if block_end > i + 1 {
                        x[i + 1] - x[i]
                    } else {
                        0.0
                    };
                    let (rs, rc) = (w * step).sin_cos();
                    for v in &mut out[i - lo..block_end - lo] {
                        *v += amp[t] * c;
                        let nc = c * rc - s * rs;
                        s = s * rc + c * rs;
                        c = nc;
                    }
                    i = block_end;
                }
            }
        }
        for (i, xi) in x[lo..hi].iter().enumerate() {
            let s = xi - start;
            let fade = |d: f64| {
                if self.taper <= 0.0 || d >= self.taper {
                    1.0
                } else {
                    0.5 * (1.0 - (std::f64::consts::PI * d.max(0.0) / self.taper).cos())
                }
            };
            let f = fade(s) * fade(self.length - s);
            left[lo + i] += f * sums[0][i];
            right[lo + i] += f * sums[1][i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn segment(class: char, length: f64, tracks: Tracks) -> IsoSegment {
        IsoSegment {
            class,
            length,
            seed: 11,
            tracks,
            taper: 0.0,
            terms: 1000,
            band: default_band(),
            realisation: 0,
        }
    }

    #[test]
    fn realisations_draw_from_their_own_streams() {
        // Realisation 0 is the seed's own generator, as a spec has always meant.
        let base = segment('C', 100.0, Tracks::Independent);
        let mut rng = Pcg64::seed_from_u64(11);
        let first: f64 = 2.0 * std::f64::consts::PI * rng.random::<f64>();
        assert_eq!(base.components().2[0][0], first);
        // No (seed, r) pair shares its phases with another: under the old
        // seed + r rule seed 1's realisation 1 was seed 2's road.
        let mut seen: Vec<((u64, u64), Vec<f64>)> = Vec::new();
        for seed in 0..6u64 {
            for r in 0..6u64 {
                let seg = IsoSegment {
                    seed,
                    realisation: r,
                    terms: 8,
                    ..base.clone()
                };
                let phases = seg.components().2[0].clone();
                for (who, other) in &seen {
                    assert!(
                        phases.iter().zip(other).all(|(a, b)| a != b),
                        "(seed {seed}, r {r}) shares a phase with {who:?}"
                    );
                }
                seen.push(((seed, r), phases));
            }
        }
        // Equal pairs give equal phases (paired roads on purpose).
        let again = IsoSegment {
            seed: 3,
            realisation: 4,
            terms: 8,
            ..base.clone()
        };
        assert_eq!(again.components(), again.clone().components());
    }

    fn sampled(seg: &IsoSegment, step: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = (seg.length / step) as usize + 1;
        let x: Vec<f64> = (0..n).map(|i| i as f64 * step).collect();
        let (mut l, mut r) = (vec![0.0; n], vec![0.0; n]);
        seg.add_to(0.0, &x, &mut l, &mut r);
        (x, l, r)
    }

    #[test]
    fn classes_follow_the_standard() {
        assert_eq!(class_gd0('A'), Some(16e-6));
        assert_eq!(class_gd0('c'), Some(256e-6));
        assert_eq!(class_gd0('H'), Some(16.0 * 4f64.powi(7) * 1e-6));
        assert_eq!(class_gd0('I'), None);
    }

    #[test]
    fn rotation_matches_direct_evaluation() {
        let seg = IsoSegment {
            terms: 50,
            ..segment('C', 300.0, Tracks::Independent)
        };
        let (x, l, _) = sampled(&seg, 0.01);
        let (f, a, p) = seg.components();
        for &i in &[0usize, 1, 511, 512, 20_000, x.len() - 1] {
            let direct: f64 = (0..f.len())
                .map(|t| a[t] * (2.0 * std::f64::consts::PI * f[t] * x[i] + p[0][t]).cos())
                .sum();
            assert!(
                (direct - l[i]).abs() < 1e-12,
                "sample {i}: {} vs {direct}",
                l[i]
            );
        }
    }

    #[test]
    fn variance_matches_the_band_integral() {
        // A long road, so every sinusoid averages over many periods.
        let seg = segment('C', 6000.0, Tracks::Independent);
        let (_, l, r) = sampled(&seg, 0.05);
        let expected = band_variance(256e-6, [N_LOW, N_HIGH]);
        for track in [&l, &r] {
            let mean = track.iter().sum::<f64>() / track.len() as f64;
            let var = track.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / track.len() as f64;
            assert!(
                (var / expected - 1.0).abs() < 0.05,
                "variance {var} vs {expected}"
            );
        }
    }

    #[test]
    fn spectral_slope_is_minus_two() {
        // Band-averaged periodogram from a direct DFT at log-spaced frequencies,
        // then a least-squares line through log PSD against log n.
        let seg = segment('D', 1000.0, Tracks::Independent);
        let step = 0.1;
        let (x, l, _) = sampled(&seg, step);
        let len = x.len() as f64 * step;
        let mut pts = Vec::new();
        for b in 0..12 {
            let n_c = 0.05 * (1.8f64).powi(b);
            if n_c > 2.0 {
                break;
            }
            // Average the periodogram over DFT bins within ±10 % of n_c.
            let (k0, k1) = ((0.9 * n_c * len) as usize, (1.1 * n_c * len) as usize);
            let mut p = 0.0;
            for k in k0..=k1 {
                let w = 2.0 * std::f64::consts::PI * k as f64 / len;
                let (mut re, mut im) = (0.0, 0.0);
                for (xi, v) in x.iter().zip(&l) {
                    re += v * (w * xi).cos();
                    im += v * (w * xi).sin();
                }
                // One-sided PSD estimate in m³.
                p += 2.0 * (re * re + im * im) * step * step / len;
            }
            pts.push((n_c.ln(), (p / (k1 - k0 + 1) as f64).ln()));
        }
        let m = pts.len() as f64;
        let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
        let (sxx, sxy) = pts
            .iter()
            .fold((0.0, 0.0), |a, p| (a.0 + p.0 * p.0, a.1 + p.0 * p.1));
        let slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
        assert!((slope + 2.0).abs() < 0.2, "slope {slope}");
        // And the level: at n0 the PSD is Gd(n0) within the scatter of a periodogram.
        let intercept = (sy - slope * sx) / m;
        let at_n0 = (intercept + slope * N0.ln()).exp();
        assert!(
            (at_n0 / 1024e-6).ln().abs() < 0.3,
            "Gd(n0) estimate {at_n0}"
        );
    }

    #[test]
    fn a_narrower_band_has_the_variance_of_its_band() {
        // Long waves only (6.7 m and longer): the variance drops to the band's integral.
        let band = [0.011, 0.15];
        let seg = IsoSegment {
            band,
            ..segment('D', 6000.0, Tracks::Independent)
        };
        let (_, l, _) = sampled(&seg, 0.05);
        let var = l.iter().map(|v| v * v).sum::<f64>() / l.len() as f64;
        let expected = band_variance(1024e-6, band);
        assert!(
            (var / expected - 1.0).abs() < 0.05,
            "variance {var} vs {expected}"
        );
        assert!(expected < 0.95 * band_variance(1024e-6, [N_LOW, N_HIGH]));
    }

    #[test]
    fn identical_tracks_are_identical() {
        let (_, l, r) = sampled(&segment('B', 200.0, Tracks::Identical), 0.01);
        assert_eq!(l, r);
        let (_, l, r) = sampled(&segment('B', 200.0, Tracks::Independent), 0.01);
        assert_ne!(l, r);
    }
}
