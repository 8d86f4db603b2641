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
    }
}
