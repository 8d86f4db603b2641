//! How the report words things: designs' springs and dampers, articles,
//! p-values and what a comparison allows one to say.

use super::super::format::grouped;
use crate::analysis::Compared;
use crate::analysis::Subject;
use crate::model::Suspension;

/// A design's springs and dampers in words, in the simplest grouping that fits
/// it ("27 800 / 32 150 N/m and 3 650 / 4 050 Ns/m"), and its own anti-roll
/// bars where it has them.
pub fn describe(s: &Suspension) -> String {
    let join = |v: &[f64]| {
        v.iter()
            .map(|x| grouped(*x))
            .collect::<Vec<_>>()
            .join(" / ")
    };
    let (springs, dampers) = crate::analysis::summary::native_rates(s);
    let mut words = format!("{} N/m and {} Ns/m", join(&springs), join(&dampers));
    if let Some(b) = s.anti_roll_bar {
        words.push_str(&format!(
            ", anti-roll bars {} / {} N/m",
            grouped(b.front),
            grouped(b.rear)
        ));
    }
    if let Some([f, r]) = s.rebound_ratio {
        words.push_str(&format!(", rebound ratios {f:.2} / {r:.2}"));
    }
    words
}

/// The distinct damper values of a design ("3 650 / 4 050").
pub(super) fn dampers(s: &Suspension) -> String {
    crate::analysis::summary::distinct(s.damping.into_iter())
        .iter()
        .map(|x| grouped(*x))
        .collect::<Vec<_>>()
        .join(" / ")
}

/// "the weighted-sum GA" but "NSGA-II": a label that is a common noun takes an article.
pub(super) fn with_article(label: &str) -> String {
    if label.starts_with(|c: char| c.is_lowercase()) {
        format!("the {label}")
    } else {
        label.to_string()
    }
}

/// A p-value as the report writes it: four decimals, or two significant
/// digits in scientific notation below 0.0001.
pub fn p_value(p: f64) -> String {
    if !p.is_finite() {
        "–".into()
    } else if p < 1e-4 {
        format!("{p:.1e}")
    } else {
        format!("{p:.4}")
    }
}

/// The size of a comparison's difference, A's median minus B's, in the
/// metric's own units: percentage points for improvements, else the value with
/// its share of B's median ("+0.0023 (+1.3 %)").
pub fn median_gap(c: &Compared) -> String {
    let d = c.median_a - c.median_b;
    if !d.is_finite() {
        return "–".into();
    }
    if c.metric.contains("improvement") {
        super::super::format::points(d)
    } else {
        let rel = 100.0 * d / c.median_b.abs();
        let sign = if d >= 0.0 { "+" } else { "" };
        format!(
            "{sign}{} ({})",
            super::super::format::sig(d),
            super::super::format::pct(rel)
        )
    }
}

/// What a comparison allows one to say: which algorithm is better at the 0.05
/// level after Holm's adjustment and by the practical margin, that the test
/// decides a difference too small to matter, or that n seeds cannot tell.
pub fn verdict(c: &Compared) -> String {
    if let Some((w, _)) = c.winner {
        format!("{} better", w.label())
    } else if c.below_margin {
        "decided, but below the practical margin".to_string()
    } else if c.n_a == c.n_b {
        format!("cannot tell with {} seeds", c.n_a)
    } else {
        format!("cannot tell with {} and {} seeds", c.n_a, c.n_b)
    }
}

/// Whose out-of-sample figures, as the subject of a sentence.
pub(super) fn who_subject(who: &Subject) -> String {
    match who {
        Subject::Design {
            name: d,
            published: true,
        } => format!("the published design {d}"),
        Subject::Design {
            name: d,
            published: false,
        } => format!("the design {d}"),
        Subject::Algorithm(a) => format!("{}'s selected design", a.label()),
    }
}

/// Whose out-of-sample figures, as tables name them.
pub(super) fn who_label(who: &Subject) -> String {
    match who {
        Subject::Design {
            name: d,
            published: true,
        } => format!("{d} (published)"),
        Subject::Design {
            name: d,
            published: false,
        } => d.clone(),
        Subject::Algorithm(a) => format!("{} selected", a.label()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(metric: &str, a12: f64, p_holm: f64) -> Compared {
        Compared::of(&crate::analysis::compared::sample(metric, a12, p_holm))
    }

    #[test]
    fn the_verdict_knows_which_way_each_metric_is_better() {
        // A tends to the larger values in both rows.
        assert_eq!(verdict(&row("hypervolume", 1.0, 0.01)), "NSGA-II better");
        assert_eq!(verdict(&row("hv_fraction", 1.0, 0.01)), "NSGA-II better");
        assert_eq!(verdict(&row("igd_plus", 1.0, 0.01)), "NSGA-III better");
        assert_eq!(verdict(&row("igd_plus", 0.0, 0.01)), "NSGA-II better");
        assert_eq!(
            verdict(&row("igd_plus", 0.0, 0.2)),
            "cannot tell with 5 seeds"
        );
    }
}
