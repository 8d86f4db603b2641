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

/// `O_NONBLOCK`: opening a FIFO with no writer returns at once instead of
/// waiting for one, so the check below can refuse it.
#[cfg(target_os = "linux")]
const O_NONBLOCK: i32 = 0o4000;
#[cfg(target_os = "macos")]
const O_NONBLOCK: i32 = 0x4;
#[cfg(not(any(target_os = "linux", target_os = "macos")))]
const O_NONBLOCK: i32 = 0;

/// What a path is when it is not a regular file, for the error.
fn kind_of(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a folder"
    } else {
        "not a regular file"
    }
}

/// Opens a file for reading only if it is a regular file (after links): a
/// FIFO, a device (`/dev/zero`), a socket or a folder is refused naming the
/// path and what was `expected`, before a byte is read, and opening never
/// waits for a FIFO's writer.
pub fn open_regular(path: &Path, expected: &str) -> Result<std::fs::File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(O_NONBLOCK);
    }
    let f = options.open(path).map_err(|e| Error::io(path, e))?;
    let meta = f.metadata().map_err(|e| Error::io(path, e))?;
    if !meta.is_file() {
        return Err(Error::input(
            path,
            None,
            format!(
                "{}, not a regular file: expected {expected}",
                kind_of(meta.file_type())
            ),
        ));
    }
    Ok(f)
}

/// A regular file's bytes, at most `max` of them: a larger file, or a path
/// that is not a regular file ([`open_regular`]), is an error saying so and
/// what was `expected`, and nothing beyond `max + 1` bytes is read.
pub fn read_bytes(path: &Path, max: u64, expected: &str) -> Result<Vec<u8>> {
    use std::io::Read;
    let f = open_regular(path, expected)?;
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
    Ok(bytes)
}

/// A file's text, read at most `max` bytes: a larger (or endless) file, a
/// path that is not a regular file, or one that is not text, is an error
/// saying so and what was `expected`.
pub fn read_text(path: &Path, max: u64, expected: &str) -> Result<String> {
    let bytes = read_bytes(path, max, expected)?;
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
