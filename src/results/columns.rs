//! Each results file's columns declared once, beside its row type: name (or,
//! for a family such as the design variables, how the names are made), type,
//! unit and meaning. The tables of `docs/results.md` are printed from these
//! declarations (a test fails when the docs differ), and a test holds every
//! file a run writes against them, so the declaration, the writer and the
//! documentation cannot drift apart.

use std::fmt::Write as _;

use super::table::Values;

/// A column's type as the file stores it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Text.
    Str,
    /// 64-bit integers.
    I64,
    /// 64-bit integers where a cell may hold none (null).
    OptI64,
    /// 64-bit floats.
    F64,
    /// Booleans.
    Bool,
}

impl Kind {
    /// Its name in the documentation.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Str => "string",
            Kind::I64 => "int64",
            Kind::OptI64 => "int64 (null)",
            Kind::F64 => "f64",
            Kind::Bool => "bool",
        }
    }

    /// The kind of a column's values as read from a file.
    pub fn of(values: &Values) -> Kind {
        match values {
            Values::F64(_) => Kind::F64,
            Values::I64(_) => Kind::I64,
            Values::OptI64(_) => Kind::OptI64,
            Values::Str(_) => Kind::Str,
            Values::Bool(_) => Kind::Bool,
        }
    }

    /// True when a file's column of kind `stored` is this kind: a nullable
    /// integer column without nulls reads back as plain integers.
    pub fn admits(self, stored: Kind) -> bool {
        self == stored || (self == Kind::OptI64 && stored == Kind::I64)
    }
}

/// Which column names a declaration covers.
#[derive(Debug, Clone, Copy)]
pub enum Names {
    /// These names exactly (one documentation row may declare several
    /// columns of the same type and meaning).
    Exactly(&'static [&'static str]),
    /// A family whose names the rows make (the design variables, every
    /// metric, `best_J1`, …): how the documentation names it, and which
    /// names belong to it.
    Family(&'static str, fn(&str) -> bool),
}

/// One row of a file's column table: what the declared columns are called,
/// their type, unit and meaning.
#[derive(Debug, Clone, Copy)]
pub struct Column {
    /// The names it covers.
    pub names: Names,
    /// Their type.
    pub kind: Kind,
    /// Their unit (empty where none or where it is in the meaning).
    pub unit: &'static str,
    /// What they hold.
    pub meaning: &'static str,
}

impl Column {
    /// Columns named exactly `names`.
    pub const fn named(
        names: &'static [&'static str],
        kind: Kind,
        unit: &'static str,
        meaning: &'static str,
    ) -> Column {
        Column {
            names: Names::Exactly(names),
            kind,
            unit,
            meaning,
        }
    }

    /// A family of columns, documented as `label`, whose names `member` accepts.
    pub const fn family(
        label: &'static str,
        member: fn(&str) -> bool,
        kind: Kind,
        unit: &'static str,
        meaning: &'static str,
    ) -> Column {
        Column {
            names: Names::Family(label, member),
            kind,
            unit,
            meaning,
        }
    }

    /// True when this declaration covers the column `name`.
    pub fn covers(&self, name: &str) -> bool {
        match self.names {
            Names::Exactly(n) => n.contains(&name),
            Names::Family(_, member) => member(name),
        }
    }

    /// The first cell of its documentation row.
    fn label(&self) -> String {
        match self.names {
            Names::Exactly(n) => n
                .iter()
                .map(|x| format!("`{x}`"))
                .collect::<Vec<_>>()
                .join(", "),
            Names::Family(label, _) => label.to_string(),
        }
    }
}

/// A design variable's column: any grouping's variable (`front_stiffness`, …)
/// or a benchmark's `x1`, `x2`, ….
pub fn is_variable(name: &str) -> bool {
    crate::problems::Grouping::ALL
        .iter()
        .any(|g| g.variables().iter().any(|v| v == name))
        || numbered(name, "x")
}

/// A car metric's column (`J1`, …, `max_pitch`).
pub fn is_metric(name: &str) -> bool {
    crate::model::Metric::ALL.iter().any(|m| m.name() == name)
}

/// A benchmark objective's column (`f1`, `f2`, …).
pub fn is_objective(name: &str) -> bool {
    numbered(name, "f")
}

/// What a design scored: a car metric's or a benchmark objective's column.
pub fn is_score(name: &str) -> bool {
    is_metric(name) || is_objective(name)
}

/// A metric's improvement column (`J1_improvement`, …).
pub fn is_improvement(name: &str) -> bool {
    name.strip_suffix("_improvement").is_some_and(is_metric)
}

/// `prefix` followed by a positive number.
fn numbered(name: &str, prefix: &str) -> bool {
    name.strip_prefix(prefix)
        .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()) && n != "0")
}

/// The Markdown table `docs/results.md` shows for these columns: one row per
/// declaration, consecutive named columns of the same type, unit and
/// meaning in one row.
pub fn markdown(columns: &[Column]) -> String {
    let mut out = String::from("| column | type | unit | meaning |\n|---|---|---|---|\n");
    let mut rows: Vec<(String, Column)> = Vec::new();
    for c in columns {
        let same = |p: &Column| {
            matches!((p.names, c.names), (Names::Exactly(_), Names::Exactly(_)))
                && p.kind == c.kind
                && p.unit == c.unit
                && p.meaning == c.meaning
        };
        match rows.last_mut() {
            Some((label, p)) if same(p) => {
                label.push_str(", ");
                label.push_str(&c.label());
            }
            _ => rows.push((c.label(), *c)),
        }
    }
    for (label, c) in rows {
        let _ = writeln!(
            out,
            "| {label} | {} | {} | {} |",
            c.kind.name(),
            c.unit,
            c.meaning
        );
    }
    out
}

/// What is wrong with a file's columns against its declaration: a column no
/// declaration covers, one of another type, or a declared name missing.
pub fn mismatches(columns: &[Column], file: &[(String, Kind)]) -> Vec<String> {
    let mut out = Vec::new();
    for (name, kind) in file {
        match columns.iter().find(|c| c.covers(name)) {
            None => out.push(format!("column `{name}` is not declared")),
            Some(c) if !c.kind.admits(*kind) => out.push(format!(
                "column `{name}` is {}, declared {}",
                kind.name(),
                c.kind.name()
            )),
            Some(_) => {}
        }
    }
    for c in columns {
        if let Names::Exactly(names) = c.names {
            for n in names {
                if !file.iter().any(|(f, _)| f == n) {
                    out.push(format!("declared column `{n}` is not in the file"));
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const COLUMNS: [Column; 2] = [
        Column::named(&["a", "b"], Kind::Str, "", "two names"),
        Column::family(
            "`x1`, `x2`, …",
            |n| n.starts_with('x'),
            Kind::F64,
            "m",
            "a family",
        ),
    ];

    #[test]
    fn a_file_is_held_against_its_declaration() {
        let good = [
            ("a".to_string(), Kind::Str),
            ("b".to_string(), Kind::Str),
            ("x1".to_string(), Kind::F64),
            ("x2".to_string(), Kind::F64),
        ];
        assert!(mismatches(&COLUMNS, &good).is_empty());
        let bad = [
            ("a".to_string(), Kind::I64),
            ("x1".to_string(), Kind::F64),
            ("z".to_string(), Kind::Bool),
        ];
        assert_eq!(
            mismatches(&COLUMNS, &bad),
            vec![
                "column `a` is int64, declared string",
                "column `z` is not declared",
                "declared column `b` is not in the file",
            ]
        );
    }

    #[test]
    fn the_documentation_table_names_each_declaration_once() {
        assert_eq!(
            markdown(&COLUMNS),
            "| column | type | unit | meaning |\n|---|---|---|---|\n\
             | `a`, `b` | string |  | two names |\n\
             | `x1`, `x2`, … | f64 | m | a family |\n"
        );
    }
}
