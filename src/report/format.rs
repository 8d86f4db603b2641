//! How the report writes numbers: significant digits, signed percentages,
//! grouped thousands.

/// The decimals that show `v` to `figures` significant figures (none where
/// the integer part has as many digits or more).
fn decimals(v: f64, figures: i32) -> usize {
    if v == 0.0 || !v.is_finite() {
        return 0;
    }
    (figures - 1 - v.abs().log10().floor() as i32).clamp(0, 9) as usize
}

/// A number with four significant digits.
pub fn sig(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let digits = decimals(v, 4).min(8);
    format!("{v:.digits$}")
}

/// A mean and its sd, each written by `show`; an sd below half of `unit`, the
/// last digit shown, as less than it, and one of exactly 0 (or none) left out.
fn with_sd(mean: f64, sd: f64, unit: f64, show: impl Fn(f64) -> String) -> String {
    if sd == 0.0 || !sd.is_finite() {
        show(mean)
    } else if sd < unit / 2.0 {
        format!("{} ± <{}", show(mean), show(unit))
    } else {
        format!("{} ± {}", show(mean), show(sd))
    }
}

/// A mean ± sd with the mean to `figures` significant figures and the sd in
/// the same digits; from 1 000 up rounded to the mean's third figure and
/// grouped (27 800 ± 1 200).
fn mean_sd_figures(mean: f64, sd: f64, figures: i32) -> String {
    if !mean.is_finite() {
        return "–".into();
    }
    if figures == 3 && mean.abs() >= 1000.0 {
        let step = 10f64.powi(mean.abs().log10().floor() as i32 - 2);
        return with_sd(mean, sd, step, |x| grouped((x / step).round() * step));
    }
    let d = decimals(mean, figures);
    with_sd(mean, sd, 10f64.powi(-(d as i32)), |x| format!("{x:.d$}"))
}

/// A number with three significant figures, the report's tables' precision;
/// from 1 000 up rounded to three figures and grouped (27 800).
pub fn sig3(v: f64) -> String {
    mean_sd_figures(v, 0.0, 3)
}

/// A mean with three significant figures and its standard deviation in the
/// same digits ("1.17 ± 0.01"); a deviation below the last digit is written
/// as less than it ("0.0125 ± <0.0001"), one of exactly 0 not at all.
pub fn mean_sd(mean: f64, sd: f64) -> String {
    mean_sd_figures(mean, sd, 3)
}

/// A mean ± sd written with four significant figures in the mean and the sd
/// in the same digits, for quantities whose differences lie in the fourth
/// digit (hypervolumes).
pub fn mean_sd4(mean: f64, sd: f64) -> String {
    mean_sd_figures(mean, sd, 4)
}

/// A signed percentage with one decimal and its standard deviation in the
/// same digit ("+2.1 ± 1.0 %", "+6.2 ± <0.1 %").
pub fn pct_sd(mean: f64, sd: f64) -> String {
    if !mean.is_finite() {
        return "–".into();
    }
    if sd == 0.0 || !sd.is_finite() {
        format!("{mean:+.1} %")
    } else if sd < 0.05 {
        format!("{mean:+.1} ± <0.1 %")
    } else {
        format!("{mean:+.1} ± {sd:.1} %")
    }
}

/// A percentage with one decimal and its sign.
pub fn pct(v: f64) -> String {
    if v.is_finite() {
        format!("{v:+.1} %")
    } else {
        "–".into()
    }
}

/// A difference of percentages in percentage points, one decimal and its sign
/// ("+0.4 pt").
pub fn points(v: f64) -> String {
    if v.is_finite() {
        format!("{v:+.1} pt")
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
        assert_eq!(sig3(1.1899), "1.19");
        assert_eq!(sig3(0.012513), "0.0125");
        assert_eq!(sig3(27_812.0), "27 800");
        assert_eq!(sig3(999.6), "1000");
        assert_eq!(sig3(150.4), "150");
        assert_eq!(mean_sd(1.165, 0.01132), "1.17 ± 0.01");
        assert_eq!(mean_sd(0.01246, 0.0000005), "0.0125 ± <0.0001");
        assert_eq!(mean_sd(20_000.0, 0.0), "20 000");
        assert_eq!(mean_sd(27_812.0, 1_234.0), "27 800 ± 1 200");
        assert_eq!(mean_sd(27_812.0, 3.0), "27 800 ± <100");
        assert_eq!(pct_sd(2.07, 1.04), "+2.1 ± 1.0 %");
        assert_eq!(mean_sd4(1.164, 0.006484), "1.164 ± 0.006");
        assert_eq!(mean_sd4(0.7438, 0.00001), "0.7438 ± <0.0001");
        assert_eq!(pct_sd(6.2, 0.001), "+6.2 ± <0.1 %");
    }
}
