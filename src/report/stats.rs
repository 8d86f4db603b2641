//! Summary statistics the report and `check` share, and how numbers are
//! written in the report.

/// Mean and sample standard deviation of the finite values among `n`, with `k`
/// saying how many were finite: a seed without a feasible design is counted in
/// `n` and left out of the mean, and the report says "k of n".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stat {
    /// How many values were given (seeds, runs).
    pub n: usize,
    /// How many of them were finite and entered the mean.
    pub k: usize,
    /// Mean of the finite values (NaN when there are none).
    pub mean: f64,
    /// Sample standard deviation of the finite values (0 for one, NaN for none).
    pub sd: f64,
}

impl Stat {
    /// The statistics of `values`.
    pub fn of(values: &[f64]) -> Stat {
        let f: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        let (mean, sd) = if f.is_empty() {
            (f64::NAN, f64::NAN)
        } else {
            let m = f.iter().sum::<f64>() / f.len() as f64;
            let sd = if f.len() > 1 {
                (f.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (f.len() - 1) as f64).sqrt()
            } else {
                0.0
            };
            (m, sd)
        };
        Stat {
            n: values.len(),
            k: f.len(),
            mean,
            sd,
        }
    }

    /// "k of n seeds".
    pub fn seeds(&self) -> String {
        format!("{} of {} seeds", self.k, self.n)
    }
}

/// A number with four significant digits.
pub fn sig(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
    format!("{v:.digits$}")
}

/// A percentage with one decimal and its sign.
pub fn pct(v: f64) -> String {
    if v.is_finite() {
        format!("{v:+.1} %")
    } else {
        "–".into()
    }
}

/// A whole number with thin groups of three digits (27 800), as the report writes
/// spring and damper values.
pub fn grouped(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    let digits = format!("{:.0}", v.abs());
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(' ');
        }
        out.push(c);
    }
    if v < 0.0 {
        format!("-{out}")
    } else {
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn infeasible_seeds_count_in_n_not_in_the_mean() {
        let s = Stat::of(&[1.0, f64::NAN, 3.0]);
        assert_eq!((s.n, s.k), (3, 2));
        assert_eq!(s.mean, 2.0);
        assert!((s.sd - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(s.seeds(), "2 of 3 seeds");
        let none = Stat::of(&[f64::NAN]);
        assert!(none.mean.is_nan() && none.k == 0);
        assert_eq!(Stat::of(&[5.0]).sd, 0.0);
    }

    #[test]
    fn numbers_are_written_as_the_report_writes_them() {
        assert_eq!(grouped(27800.0), "27 800");
        assert_eq!(grouped(3650.0), "3 650");
        assert_eq!(grouped(1500.0), "1 500");
        assert_eq!(grouped(150.0), "150");
        assert_eq!(grouped(1234567.0), "1 234 567");
        assert_eq!(sig(0.25), "0.2500");
        assert_eq!(sig(27800.0), "27800");
        assert_eq!(pct(-29.98), "-30.0 %");
        assert_eq!(pct(f64::NAN), "–");
    }
}
