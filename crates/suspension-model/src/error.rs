//! The library's error type: every failure a user can cause names the file,
//! the field and what was expected.

use std::path::PathBuf;

/// Errors the library reports to the command line.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input: a spec, road file or results folder that is not what was expected.
    #[error("{}: {}{message}", file.display(), field.as_ref().map(|f| format!("{f}: ")).unwrap_or_default())]
    Input {
        /// The file at fault.
        file: PathBuf,
        /// The key, column or line within it, where known.
        field: Option<String>,
        /// What was wrong and what was expected.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder involved.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// Writing or reading tabular results failed.
    #[error("{}: {message}", path.display())]
    Results {
        /// The results file involved.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// Drawing a figure failed (a font, a backend or the PNG encoder).
    #[error("{}: drawing failed: {message}", path.display())]
    Drawing {
        /// The figure's file.
        path: PathBuf,
        /// What the drawing library said.
        message: String,
    },
    /// The run was stopped by the user before it finished; earlier results are untouched.
    #[error("interrupted: nothing was written over earlier results")]
    Interrupted,
    /// `check` found figures outside their tolerance.
    #[error("{0}")]
    Drift(String),
}

impl Error {
    /// A bad-input error for `file`, at `field` when known.
    pub fn input(
        file: impl Into<PathBuf>,
        field: Option<&str>,
        message: impl Into<String>,
    ) -> Self {
        Error::Input {
            file: file.into(),
            field: field.map(str::to_owned),
            message: message.into(),
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}

/// An empty buffer with room for `n` elements, reserved fallibly: where the
/// study's memory estimate was wrong, the allocation ends in an error naming
/// `file` and `what` needs the room, never in an abort.
pub fn reserve<T>(n: usize, file: &std::path::Path, what: &str) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| {
        Error::input(
            file,
            Some(what),
            format!(
                "{n} values of {} bytes do not fit in the memory this process may use",
                std::mem::size_of::<T>()
            ),
        )
    })?;
    Ok(v)
}

/// A token of user input as an error message shows it: escaped, and cut to
/// at most 40 characters, so an error about a file never prints its content.
pub fn token(s: &str) -> String {
    let escaped: String = s.escape_debug().collect();
    if escaped.chars().count() <= 40 {
        escaped
    } else {
        format!("{}…", escaped.chars().take(39).collect::<String>())
    }
}

/// The first 12 characters of a hash as an error shows it, escaped: a forged
/// hash of multibyte or control characters is cut by characters, not bytes.
pub fn short_hash(hash: &str) -> String {
    token(&hash.chars().take(12).collect::<String>())
}

/// Every backtick- or double-quote-delimited token of a parser's message,
/// through [`token`].
pub fn sanitise(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(i) = rest.find(['`', '"']) {
        let q = rest.as_bytes()[i] as char;
        out.push_str(&rest[..=i]);
        rest = &rest[i + 1..];
        match rest.find(q) {
            Some(j) => {
                out.push_str(&token(&rest[..j]));
                out.push(q);
                rest = &rest[j + 1..];
            }
            None => break,
        }
    }
    out.push_str(&token_tail(rest));
    out
}

/// The rest of a message after its last token, bounded like a token but longer.
fn token_tail(s: &str) -> String {
    if s.chars().count() <= 400 {
        s.chars().filter(|c| !c.is_control()).collect()
    } else {
        format!(
            "{}…",
            s.chars()
                .filter(|c| !c.is_control())
                .take(399)
                .collect::<String>()
        )
    }
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
