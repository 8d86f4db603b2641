//! Each results file's columns declared once, beside its row type, by
//! [`record!`](crate::record): one line per field says which column (or
//! columns) hold it and what they mean, and the declaration generates the
//! row's writer, its reader (a missing or mistyped column, or a cell that
//! does not parse, is an error naming the file and the column) and its
//! column table, which `docs/results.md` prints.
//!
//! A field held in one column is a [`Cell`]; a value spread over several
//! columns (the run key, every metric, a design's variables by its
//! grouping) is a [`Part`], written and read by one codec that every file
//! holding it shares.

use super::columns::Kind;
use super::table::{Builder, Columns};
use crate::error::Result;

/// A value held in one cell: how it is written, and how its column reads back.
pub trait Cell: Sized {
    /// The column type that holds it.
    const KIND: Kind;
    /// Writes it as column `name` of the current row.
    fn put(&self, b: &mut Builder, name: &str);
    /// Reads column `name` of every row; a cell that does not parse is an
    /// error naming the file and the column.
    fn column(c: &Columns, name: &str) -> Result<Vec<Self>>;
}

impl Cell for String {
    const KIND: Kind = Kind::Str;
    fn put(&self, b: &mut Builder, name: &str) {
        b.s(name, self);
    }
    fn column(c: &Columns, name: &str) -> Result<Vec<Self>> {
        Ok(c.str(name)?.to_vec())
    }
}

impl Cell for f64 {
    const KIND: Kind = Kind::F64;
    fn put(&self, b: &mut Builder, name: &str) {
        b.f(name, *self);
    }
    fn column(c: &Columns, name: &str) -> Result<Vec<Self>> {
        Ok(c.f64(name)?.to_vec())
    }
}

impl Cell for bool {
    const KIND: Kind = Kind::Bool;
    fn put(&self, b: &mut Builder, name: &str) {
        b.b(name, *self);
    }
    fn column(c: &Columns, name: &str) -> Result<Vec<Self>> {
        Ok(c.bool(name)?.to_vec())
    }
}

impl Cell for u64 {
    const KIND: Kind = Kind::I64;
    fn put(&self, b: &mut Builder, name: &str) {
        b.i(name, *self as i64);
    }
    fn column(c: &Columns, name: &str) -> Result<Vec<Self>> {
        c.count(name)
    }
}

impl Cell for usize {
    const KIND: Kind = Kind::I64;
    fn put(&self, b: &mut Builder, name: &str) {
        b.i(name, *self as i64);
    }
    fn column(c: &Columns, name: &str) -> Result<Vec<Self>> {
        Ok(c.count(name)?.into_iter().map(|v| v as usize).collect())
    }
}

impl Cell for Option<u64> {
    const KIND: Kind = Kind::OptI64;
    fn put(&self, b: &mut Builder, name: &str) {
        b.oi(name, self.map(|v| v as i64));
    }
    fn column(c: &Columns, name: &str) -> Result<Vec<Self>> {
        c.opt_i64(name)?
            .into_iter()
            .enumerate()
            .map(|(i, v)| match v {
                None => Ok(None),
                Some(r) => u64::try_from(r).map(Some).map_err(|_| {
                    c.error(format!(
                        "row {i}: column `{name}`: expected a non-negative integer, got {r}"
                    ))
                }),
            })
            .collect()
    }
}

/// A knee's index (`J1`, `J2`), or none (`""`): the pick by the rule. A
/// file written before the column was added has none in every row.
impl Cell for Option<crate::model::Metric> {
    const KIND: Kind = Kind::Str;
    fn put(&self, b: &mut Builder, name: &str) {
        b.s(name, self.map_or("", |m| m.name()));
    }
    fn column(c: &Columns, name: &str) -> Result<Vec<Self>> {
        if !c.has(name) {
            return Ok(vec![None; c.height()]);
        }
        c.str(name)?
            .iter()
            .enumerate()
            .map(|(i, v)| match v.as_str() {
                "" => Ok(None),
                v => crate::model::Metric::from_name(v).map(Some).ok_or_else(|| {
                    c.error(format!(
                        "row {i}: column `{name}`: expected a metric's name or nothing, got `{v}`"
                    ))
                }),
            })
            .collect()
    }
}

impl Cell for crate::identity::DesignId {
    const KIND: Kind = Kind::Str;
    fn put(&self, b: &mut Builder, name: &str) {
        b.s(name, &self.to_string());
    }
    fn column(c: &Columns, name: &str) -> Result<Vec<Self>> {
        c.str(name)?
            .iter()
            .map(|s| {
                s.parse()
                    .map_err(|m| c.error(format!("column `{name}`: {m}")))
            })
            .collect()
    }
}

impl Cell for crate::algorithms::AlgorithmKind {
    const KIND: Kind = Kind::Str;
    fn put(&self, b: &mut Builder, name: &str) {
        b.s(name, self.name());
    }
    fn column(c: &Columns, name: &str) -> Result<Vec<Self>> {
        c.str(name)?
            .iter()
            .map(|s| super::key::parse_algorithm_in(c, name, s))
            .collect()
    }
}

impl Cell for char {
    const KIND: Kind = Kind::Str;
    fn put(&self, b: &mut Builder, name: &str) {
        b.s(name, &self.to_string());
    }
    fn column(c: &Columns, name: &str) -> Result<Vec<Self>> {
        c.str(name)?
            .iter()
            .map(|s| {
                let mut chars = s.chars();
                match (chars.next(), chars.next()) {
                    (Some(letter), None) => Ok(letter),
                    _ => Err(c.error(format!(
                        "column `{name}`: expected one ISO class letter, got `{s}`"
                    ))),
                }
            })
            .collect()
    }
}

/// Several columns that hold one value of a row, with the codec every file
/// holding such a value shares. `Ctx` is what a row tells the part beyond
/// its own columns (the grouping that names a design's variables); `()` for
/// most.
pub trait Part {
    /// The value it holds.
    type Value;
    /// What the row tells it.
    type Ctx;
    /// Its columns of one file, fetched once.
    type Reader<'c>;
    /// Writes its columns of the current row.
    fn put(v: &Self::Value, b: &mut Builder, ctx: Self::Ctx);
    /// Fetches its columns; a missing or mistyped one is an error naming it.
    fn reader(c: &Columns) -> Result<Self::Reader<'_>>;
    /// Its value in row `i`.
    fn get<'c>(
        r: &mut Self::Reader<'c>,
        c: &'c Columns,
        i: usize,
        ctx: Self::Ctx,
    ) -> Result<Self::Value>;
}

/// The kind of the field a projection names: how [`record!`](crate::record)
/// declares a cell's column type from the row's field type.
pub fn kind_of<R, T: Cell>(_: fn(&R) -> &T) -> Kind {
    T::KIND
}

/// Reads column `name` as the field a projection names, so the column's
/// type is known where the row's later fields read it.
pub fn column_of<R, T: Cell>(c: &Columns, name: &str, _: fn(&R) -> &T) -> Result<Vec<T>> {
    T::column(c, name)
}

/// Row `i` of a cell column.
pub fn at<T: Clone>(v: &[T], i: usize) -> T {
    v[i].clone()
}

/// Declares a results file's row type once: its file, and for each field
/// (in the file's column order) the column that holds it,
/// `[field] = cell(name, unit, meaning)`, or the part that holds one or
/// more fields, `[field, …] = part(Codec, ctx, &[columns…])`, whose ctx
/// expression may read the fields before it. Generates `impl Record`.
#[macro_export]
macro_rules! record {
    (
        $row:ident => $file:expr;
        $( [$($f:ident),+] = $how:ident ( $($args:tt)* ) ),+ $(,)?
    ) => {
        impl $crate::results::Record for $row {
            const FILE: &'static str = $file;

            #[allow(clippy::vec_init_then_push)]
            fn columns() -> Vec<$crate::results::columns::Column> {
                let mut v = Vec::new();
                $( $crate::record!(@columns v, $row, [$($f),+], $how ($($args)*)); )+
                v
            }

            #[allow(unused_variables)]
            fn write(&self, b: &mut $crate::results::table::Builder) {
                $( $( let $f = &self.$f; )+ )+
                $( $crate::record!(@write b, [$($f),+], $how ($($args)*)); )+
                b.end();
            }

            fn read(c: &$crate::results::table::Columns) -> $crate::error::Result<Vec<Self>> {
                $( $crate::record!(@reader c, $row, [$($f),+], $how ($($args)*)); )+
                (0..c.height())
                    .map(|i| {
                        $( $crate::record!(@get c, i, [$($f),+], $how ($($args)*)); )+
                        Ok($row { $( $($f),+ ),+ })
                    })
                    .collect()
            }
        }
    };
    (@columns $v:ident, $row:ident, [$f:ident], cell ($name:expr, $unit:expr, $meaning:expr)) => {
        $v.push($crate::results::columns::Column::named(
            &[$name],
            $crate::results::codec::kind_of(|r: &$row| &r.$f),
            $unit,
            $meaning,
        ));
    };
    (@columns $v:ident, $row:ident, [$($f:ident),+], part ($codec:ty, $ctx:expr, $cols:expr)) => {
        $v.extend_from_slice($cols);
    };
    (@write $b:ident, [$f:ident], cell ($name:expr, $unit:expr, $meaning:expr)) => {
        $crate::results::codec::Cell::put($f, $b, $name);
    };
    (@write $b:ident, [$f:ident], part ($codec:ty, $ctx:expr, $cols:expr)) => {
        <$codec as $crate::results::codec::Part>::put($f, $b, $ctx);
    };
    (@write $b:ident, [$($f:ident),+], part ($codec:ty, $ctx:expr, $cols:expr)) => {
        <$codec as $crate::results::codec::Part>::put(&($($f.clone()),+), $b, $ctx);
    };
    (@reader $c:ident, $row:ident, [$f:ident], cell ($name:expr, $unit:expr, $meaning:expr)) => {
        let $f = $crate::results::codec::column_of($c, $name, |r: &$row| &r.$f)?;
    };
    (@reader $c:ident, $row:ident, [$f:ident $(, $g:ident)*], part ($codec:ty, $ctx:expr, $cols:expr)) => {
        let mut $f = <$codec as $crate::results::codec::Part>::reader($c)?;
    };
    (@get $c:ident, $i:ident, [$f:ident], cell ($name:expr, $unit:expr, $meaning:expr)) => {
        let $f = $crate::results::codec::at(&$f, $i);
    };
    (@get $c:ident, $i:ident, [$f:ident], part ($codec:ty, $ctx:expr, $cols:expr)) => {
        let $f = <$codec as $crate::results::codec::Part>::get(&mut $f, $c, $i, $ctx)?;
    };
    (@get $c:ident, $i:ident, [$f:ident $(, $g:ident)*], part ($codec:ty, $ctx:expr, $cols:expr)) => {
        let ($f $(, $g)*) = <$codec as $crate::results::codec::Part>::get(&mut $f, $c, $i, $ctx)?;
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithms::AlgorithmKind;
    use crate::identity::DesignId;
    use crate::results::columns::{Column, Names};
    use crate::results::key::{Key, RunGroup, RunKey, RUN_KEY};
    use crate::results::values::Variables;
    use crate::results::Record;

    /// A row of every kind of field the declarations use.
    #[derive(Debug, Clone, PartialEq)]
    struct Probe {
        key: RunKey,
        name: String,
        design: DesignId,
        rival: AlgorithmKind,
        count: u64,
        realisation: Option<u64>,
        value: f64,
        ok: bool,
        variables: Vec<f64>,
    }

    crate::record! {
        Probe => "probe.parquet";
        [key] = part(Key, (), &RUN_KEY),
        [name] = cell("name", "", "a text"),
        [design] = cell("design", "", "who"),
        [rival] = cell("rival", "", "an algorithm"),
        [count] = cell("count", "", "a count"),
        [realisation] = cell("realisation", "", "maybe none"),
        [value] = cell("value", "m", "a number"),
        [ok] = cell("ok", "", "a flag"),
        [variables] = part(Variables, key.group.grouping, &[]),
    }

    fn probe(seed: u64, realisation: Option<u64>) -> Probe {
        Probe {
            key: RunKey {
                group: RunGroup {
                    variant: "v".into(),
                    grouping: Some(crate::problems::Grouping::FRONT_REAR),
                    algorithm: AlgorithmKind::Nsga2,
                    road: "r".into(),
                },
                seed,
            },
            name: format!("n{seed}"),
            design: DesignId::seed("v", AlgorithmKind::Nsga3, seed),
            rival: AlgorithmKind::WeightedSumGa,
            count: 7 * seed,
            realisation,
            value: 0.25 * seed as f64,
            ok: seed.is_multiple_of(2),
            variables: vec![20_000.0, 30_000.0, 1_500.0, 2_500.0 + seed as f64],
        }
    }

    /// Writes rows to a file and reads its columns back.
    fn round_trip(rows: &[Probe], dir: &std::path::Path) -> Columns {
        let mut b = Builder::default();
        for r in rows {
            r.write(&mut b);
        }
        let p = dir.join(Probe::FILE);
        b.finish().write_parquet(&p).unwrap();
        Columns::read(&p).unwrap()
    }

    #[test]
    fn a_declared_row_writes_its_columns_in_order_and_reads_back_equal() {
        let dir = tempfile::tempdir().unwrap();
        let rows = [probe(1, None), probe(2, Some(3))];
        let c = round_trip(&rows, dir.path());
        assert_eq!(Probe::read(&c).unwrap(), rows);
        let names: Vec<&str> = c.table.names();
        assert_eq!(
            names,
            [
                "variant",
                "grouping",
                "algorithm",
                "road",
                "seed",
                "name",
                "design",
                "rival",
                "count",
                "realisation",
                "value",
                "ok",
                "front_stiffness",
                "rear_stiffness",
                "front_damping",
                "rear_damping",
            ]
        );
        // Each cell's declared type is its field's, in the file's order.
        let declared: Vec<(String, Kind)> = Probe::columns()
            .iter()
            .filter_map(|col: &Column| match col.names {
                Names::Exactly(n) => Some((n[0].to_string(), col.kind)),
                Names::Family(..) => None,
            })
            .collect();
        let kinds: Vec<Kind> = declared.iter().map(|d| d.1).collect();
        assert_eq!(
            kinds,
            [
                Kind::Str,
                Kind::Str,
                Kind::Str,
                Kind::Str,
                Kind::I64,
                Kind::Str,
                Kind::Str,
                Kind::Str,
                Kind::I64,
                Kind::OptI64,
                Kind::F64,
                Kind::Bool,
            ]
        );
        for (name, kind) in &declared {
            let stored = Kind::of(c.table.get(name).unwrap());
            assert!(kind.admits(stored), "{name}: {kind:?} against {stored:?}");
        }
    }

    #[test]
    fn a_cell_that_does_not_parse_is_an_error_naming_the_file_and_the_column() {
        let dir = tempfile::tempdir().unwrap();
        let c = round_trip(&[probe(1, None)], dir.path());
        let mut t = c.table;
        for (name, bad) in [
            ("rival", "simulated_annealing"),
            ("design", "a/b/c/d"),
            ("grouping", "sideways"),
        ] {
            let mut broken = t.clone();
            broken.push(name, crate::results::Values::Str(vec![bad.into()]));
            let c = Columns {
                path: dir.path().join(Probe::FILE),
                table: broken,
            };
            let e = Probe::read(&c).unwrap_err().to_string();
            assert!(
                e.contains("probe.parquet") && e.contains(&format!("`{name}`")),
                "{name}: {e}"
            );
        }
        // A negative count is not a count.
        t.push("count", crate::results::Values::I64(vec![-1]));
        let c = Columns {
            path: dir.path().join(Probe::FILE),
            table: t,
        };
        let e = Probe::read(&c).unwrap_err().to_string();
        assert!(e.contains("`count`") && e.contains("non-negative"), "{e}");
    }
}
