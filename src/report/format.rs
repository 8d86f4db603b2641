//! How the report writes numbers: significant digits, signed percentages,
//! grouped thousands.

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

/// The decimals that show `v` to three significant figures (0 from 100 up).
fn decimals3(v: f64) -> usize {
    if v == 0.0 || !v.is_finite() {
        return 0;
    }
    (2 - v.abs().log10().floor() as i32).clamp(0, 9) as usize
}

/// A number with three significant figures, the report's tables' precision;
/// from 1 000 up rounded to three figures and grouped (27 800).
pub fn sig3(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    if v.abs() >= 1000.0 {
        let step = 10f64.powi(v.abs().log10().floor() as i32 - 2);
        return grouped((v / step).round() * step);
    }
    let d = decimals3(v);
    format!("{v:.d$}")
}

/// A mean with three significant figures and its standard deviation in the
/// same digits ("1.17 ± 0.01"); a deviation below the last digit is written
/// as less than it ("0.0125 ± <0.0001"), one of exactly 0 as ± 0.
pub fn mean_sd(mean: f64, sd: f64) -> String {
    if !mean.is_finite() {
        return "–".into();
    }
    if mean.abs() >= 1000.0 {
        let step = 10f64.powi(mean.abs().log10().floor() as i32 - 2);
        let s = (sd / step).round() * step;
        return if sd == 0.0 || !sd.is_finite() {
            sig3(mean)
        } else if s == 0.0 {
            format!("{} ± <{}", sig3(mean), grouped(step))
        } else {
            format!("{} ± {}", sig3(mean), grouped(s))
        };
    }
    mean_sd_decimals(mean, sd, decimals3(mean))
}

/// A mean ± sd written with four significant figures in the mean and the sd
/// in the same digits, for quantities whose differences lie in the fourth
/// digit (hypervolumes).
pub fn mean_sd4(mean: f64, sd: f64) -> String {
    if !mean.is_finite() {
        return "–".into();
    }
    let d = if mean == 0.0 {
        0
    } else {
        (3 - mean.abs().log10().floor() as i32).clamp(0, 9) as usize
    };
    mean_sd_decimals(mean, sd, d)
}

/// A mean and its sd with `d` decimals each; an sd below half the last digit
/// as less than it.
fn mean_sd_decimals(mean: f64, sd: f64, d: usize) -> String {
    let unit = 10f64.powi(-(d as i32));
    if sd == 0.0 || !sd.is_finite() {
        format!("{mean:.d$}")
    } else if sd < unit / 2.0 {
        format!("{mean:.d$} ± <{unit:.d$}")
    } else {
        format!("{mean:.d$} ± {sd:.d$}")
    }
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
