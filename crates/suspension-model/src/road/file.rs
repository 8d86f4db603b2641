//! Road files: CSV with the header `x,left,right`, distance in m strictly
//! increasing, heights in m.

use std::path::Path;

use super::Profile;
use crate::error::{Error, Result};

/// Largest road file read, in bytes (about ten million samples).
pub const MAX_BYTES: u64 = 512 << 20;

/// Reads and checks a road file, naming the line and column of anything wrong;
/// a file larger than [`MAX_BYTES`] or not text says so instead of being read whole.
pub fn read(path: &Path) -> Result<Profile> {
    let text = read_text(path, MAX_BYTES, "CSV `x,left,right`")?;
    parse(&text, path)
}

/// A file's text, read at most `max` bytes: a larger (or endless) file, or
/// one that is not text, is an error saying so and what was `expected`.
pub fn read_text(path: &Path, max: u64, expected: &str) -> Result<String> {
    use std::io::Read;
    let f = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut bytes = Vec::new();
    f.take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > max {
        return Err(Error::input(
            path,
            None,
            format!("larger than {} MiB: expected {expected}", max >> 20),
        ));
    }
    String::from_utf8(bytes)
        .ok()
        .filter(|t| !t.contains('\0'))
        .ok_or_else(|| Error::input(path, None, format!("not a text file: expected {expected}")))
}

/// Parses road-file text; `path` names the file in errors.
pub fn parse(text: &str, path: &Path) -> Result<Profile> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let header = lines
        .next()
        .map(|(_, l)| l.trim().trim_start_matches('\u{feff}'));
    let cols: Vec<&str> = header.unwrap_or("").split(',').map(str::trim).collect();
    if cols != ["x", "left", "right"] {
        return Err(Error::input(
            path,
            Some("line 1"),
            format!(
                "expected the header `x,left,right`, got `{}`",
                crate::error::token(header.unwrap_or(""))
            ),
        ));
    }
    let mut p = Profile {
        x: Vec::new(),
        left: Vec::new(),
        right: Vec::new(),
    };
    for (i, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let where_ = format!("line {}", i + 1);
        if fields.len() != 3 {
            return Err(Error::input(
                path,
                Some(&where_),
                format!(
                    "expected 3 comma-separated numbers, got {} fields",
                    fields.len()
                ),
            ));
        }
        let mut v = [0.0; 3];
        for (j, f) in fields.iter().enumerate() {
            v[j] = f
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    Error::input(
                        path,
                        Some(&format!("{where_}, column `{}`", cols[j])),
                        format!("expected a finite number, got `{}`", crate::error::token(f)),
                    )
                })?;
        }
        if let Some(&prev) = p.x.last() {
            if v[0] <= prev {
                return Err(Error::input(
                    path,
                    Some(&format!("{where_}, column `x`")),
                    format!("expected x strictly increasing, got {} after {prev}", v[0]),
                ));
            }
        }
        p.x.push(v[0]);
        p.left.push(v[1]);
        p.right.push(v[2]);
    }
    if p.x.len() < 2 {
        return Err(Error::input(
            path,
            None,
            "expected at least two rows of samples after the header",
        ));
    }
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        parse(text, Path::new("road.csv")).unwrap_err().to_string()
    }

    #[test]
    fn reads_a_good_file() {
        let p = parse("x,left,right\n0,0,0\n1,0.1,-0.1\n", Path::new("r.csv")).unwrap();
        assert_eq!(p.x, vec![0.0, 1.0]);
        assert_eq!(p.right, vec![0.0, -0.1]);
    }

    #[test]
    fn bad_files_name_line_and_column() {
        assert!(err("a,b,c\n0,0,0\n").contains("header `x,left,right`"));
        let e = err("x,left,right\n0,0,0\n1,abc,0\n");
        assert!(
            e.contains("road.csv") && e.contains("line 3, column `left`") && e.contains("`abc`"),
            "{e}"
        );
        let e = err("x,left,right\n0,0,0\n0,1,0\n");
        assert!(
            e.contains("line 3") && e.contains("strictly increasing"),
            "{e}"
        );
        assert!(err("x,left,right\n0,0\n").contains("3 comma-separated"));
        assert!(err("x,left,right\n0,0,0\n").contains("at least two rows"));
        assert!(err("x,left,right\n0,0,0\n1,NaN,0\n").contains("finite number"));
    }
}
