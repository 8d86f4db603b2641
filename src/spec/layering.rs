//! Layering: a spec's text merged over the spec it `extends`, `--set`
//! overrides applied, and the variants expanded, each a YAML tree that
//! [`super::schema`] parses; with the sources kept so that an error found
//! later names the file and line that wrote the key.

use std::path::{Path, PathBuf};

use serde_yaml::{Mapping, Value};

use serde::de::DeserializeOwned;

use super::limits::MAX_SPEC_BYTES;
use super::locate;
use super::schema::Spec;
use crate::error::{sanitise, token, Error, Result};

/// A parse error with the path of the key it is about (`roads[0].name`;
/// empty at the top level).
struct Tracked {
    error: serde_yaml::Error,
    path: String,
}

impl Tracked {
    /// Its message without the parser's trailing position, tokens bounded.
    fn message(&self) -> String {
        let msg = self.error.to_string();
        let mut msg = match msg.rfind(" at line ") {
            Some(i) => &msg[..i],
            None => &msg,
        };
        // The parser may start with the path the field already names.
        if let Some((p, rest)) = msg.split_once(": ") {
            if !self.path.is_empty() && self.path.starts_with(p) && !p.contains(' ') {
                msg = rest;
            }
        }
        sanitise(msg)
    }

    /// The error in the file whose text was parsed: the key and its line.
    fn in_text(&self, path: &Path, text: &str) -> Error {
        let at = self
            .error
            .location()
            .map(|l| (l.line(), l.column()))
            .or_else(|| locate::locate(text, &self.path));
        let key = token(&self.path);
        let field = match (self.path.is_empty(), at) {
            (true, Some((l, c))) => format!("line {l} column {c}"),
            (false, Some((l, c))) => format!("{key} (line {l} column {c})"),
            (false, None) => key,
            (true, None) => String::new(),
        };
        Error::input(
            path,
            (!field.is_empty()).then_some(field.as_str()),
            self.message(),
        )
    }
}

/// Parses with enums written as one-key mappings, tracking the key path.
fn tracked<'de, T: DeserializeOwned>(
    de: impl serde::Deserializer<'de, Error = serde_yaml::Error>,
) -> std::result::Result<T, Tracked> {
    let mut track = serde_path_to_error::Track::new();
    let de = serde_path_to_error::Deserializer::new(de, &mut track);
    serde_yaml::with::singleton_map_recursive::deserialize(de).map_err(|error| {
        let mut path = track.path().to_string();
        if path == "?" || path == "." {
            path.clear();
        }
        // An unknown key is the error's subject, not its place: name where it stands.
        let message = error.to_string();
        if let Some(name) = message
            .find("unknown field `")
            .and_then(|i| message[i + 15..].split('`').next())
        {
            if path == name || path.ends_with(&format!(".{name}")) {
                path.truncate(path.len() - name.len());
                path = path.trim_end_matches('.').to_string();
            }
        }
        Tracked { error, path }
    })
}

/// A spec file's text: at most [`MAX_SPEC_BYTES`], and text (a binary or
/// endless file says so instead of being read whole); a UTF-8 byte-order
/// mark, which some Windows editors write, is dropped.
pub(super) fn read_text(path: &Path) -> Result<String> {
    let text = crate::road::file::read_text(path, MAX_SPEC_BYTES, "a YAML spec")?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

/// Sets `key.path=value` in a YAML tree; numeric segments index sequences.
pub fn apply_override(root: &mut Value, assignment: &str) -> std::result::Result<(), String> {
    let (path, raw) = assignment
        .split_once('=')
        .ok_or("expected key.path=value")?;
    if path.is_empty() {
        return Err("expected key.path=value".into());
    }
    super::limits::yaml_budget(raw)?;
    let value: Value = serde_yaml::from_str(raw).map_err(|e| {
        format!(
            "the value `{}` is not valid YAML: {}",
            crate::error::token(raw),
            crate::error::sanitise(&e.to_string())
        )
    })?;
    let mut cur = root;
    let segments: Vec<&str> = path.split('.').collect();
    for (i, seg) in segments.iter().enumerate() {
        let last = i + 1 == segments.len();
        if cur.is_null() {
            // A key that is not written yet: make room for it.
            *cur = Value::Mapping(Mapping::new());
        }
        cur = match cur {
            Value::Sequence(s) => {
                let idx: usize = seg
                    .parse()
                    .map_err(|_| format!("`{seg}` indexes a list: expected a number"))?;
                let len = s.len();
                s.get_mut(idx)
                    .ok_or_else(|| format!("index {idx} is past the end of a list of {len}"))?
            }
            Value::Mapping(m) => {
                if !m.contains_key(*seg) {
                    m.insert(
                        Value::String(seg.to_string()),
                        if last {
                            Value::Null
                        } else {
                            Value::Mapping(Mapping::new())
                        },
                    );
                }
                m.get_mut(*seg).expect("just inserted")
            }
            _ => {
                return Err(format!(
                    "`{}` is a value, not a mapping or list",
                    segments[..i].join(".")
                ))
            }
        };
    }
    *cur = value;
    Ok(())
}

/// In a variant, `roads: [a, b]` names road sets of the base spec and
/// `algorithms: [nsga2]` its algorithms (with their budgets): replace each name
/// by the base's entry of that name, so budgets and roads are written once.
fn resolve_names(
    base: &Value,
    over: &mut Mapping,
    key: &str,
    what: &str,
    name_of: impl Fn(&Value) -> Option<String>,
) -> std::result::Result<(), String> {
    let Some(Value::Sequence(list)) = over.get_mut(key) else {
        return Ok(());
    };
    let defined = base
        .get(key)
        .and_then(Value::as_sequence)
        .cloned()
        .unwrap_or_default();
    for item in list.iter_mut() {
        if let Value::String(name) = item {
            let found = defined
                .iter()
                .find(|r| name_of(r).as_deref() == Some(name.as_str()));
            *item = found.cloned().ok_or_else(|| {
                let names: Vec<String> = defined.iter().filter_map(&name_of).collect();
                format!(
                    "`{}` is not {} {what} of the spec; expected one of {}",
                    token(name),
                    if what.starts_with('a') { "an" } else { "a" },
                    names.join(", ")
                )
            })?;
        }
    }
    Ok(())
}

/// The spec files an experiment was read from, the extending file first, so
/// that an error found after merging names the file and line that wrote the key.
#[derive(Debug, Default)]
pub(super) struct Sources {
    files: Vec<(PathBuf, String)>,
    /// The `--set` overrides, in order: an error about a key one of them
    /// wrote names the override.
    overrides: Vec<String>,
}

/// A key path as its segments: `roads[0].step` and `roads.0.step` alike.
fn segments(path: &str) -> Vec<String> {
    path.replace('[', ".")
        .replace(']', "")
        .split(['.', ' ', '→'])
        .filter(|s| !s.is_empty())
        .map(str::to_owned)
        .collect()
}

impl Sources {
    /// The spec file that was loaded (the extending one).
    pub(super) fn main_file(&self) -> &Path {
        self.files
            .first()
            .map(|f| f.0.as_path())
            .unwrap_or(Path::new(""))
    }

    /// The last override whose key is the start of `at`'s, or `at` of its.
    fn culprit(&self, at: &[String]) -> Option<&str> {
        if at.is_empty() {
            return None;
        }
        self.overrides
            .iter()
            .rev()
            .find(|o| {
                let key = segments(o.split_once('=').map(|k| k.0).unwrap_or(o));
                // An unknown key's name reaches here as errors quote it
                // (escaped, cut): compared as quoted too.
                key.iter().zip(at).all(|(a, b)| a == b || token(a) == *b)
            })
            .map(String::as_str)
    }

    /// An input error at `field`: on the override that wrote it, else located
    /// in the first file that writes it.
    pub(super) fn error(&self, field: &str, message: String) -> Error {
        if let Some(o) = self.culprit(&segments(field)) {
            return Error::input(
                self.main_file(),
                Some(&format!("--set {}", token(o))),
                format!("{field}: {message}"),
            );
        }
        for (path, text) in &self.files {
            if let Some((l, c)) = locate::locate(text, field) {
                return Error::input(
                    path,
                    Some(&format!("{field} (line {l} column {c})")),
                    message,
                );
            }
        }
        let path = self.files.first().map(|f| f.0.clone()).unwrap_or_default();
        Error::input(path, Some(field), message)
    }
}

/// Reads a spec's text as YAML, checks it on its own (so errors carry its line
/// and column), and merges it over the spec it `extends`, recursively.
pub(super) fn resolve(path: &Path, text: &str, sources: &mut Sources) -> Result<Value> {
    super::limits::yaml_budget(text).map_err(|m| Error::input(path, None, m))?;
    // Parse once straight from the text so that errors carry line and column.
    let own: Spec =
        tracked(serde_yaml::Deserializer::from_str(text)).map_err(|t| t.in_text(path, text))?;
    let mut value: Value = serde_yaml::from_str(text).map_err(|error| {
        Tracked {
            error,
            path: String::new(),
        }
        .in_text(path, text)
    })?;
    sources.files.push((path.to_path_buf(), text.to_string()));
    let Some(parent) = own.extends else {
        return Ok(value);
    };
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let base_path = dir.join(&parent);
    let field = || {
        locate::locate(text, "extends")
            .map(|(l, c)| format!("extends (line {l} column {c})"))
            .unwrap_or_else(|| "extends".into())
    };
    let canonical = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    if sources
        .files
        .iter()
        .any(|(p, _)| canonical(p) == canonical(&base_path))
    {
        return Err(Error::input(
            path,
            Some(&field()),
            format!("`{}` extends itself through a cycle", parent.display()),
        ));
    }
    let base_text = read_text(&base_path).map_err(|e| {
        let why = match e {
            Error::Io { source, .. } => source.to_string(),
            Error::Input { message, .. } => message,
            other => other.to_string(),
        };
        Error::input(
            path,
            Some(&field()),
            format!(
                "cannot read `{}`: {why}",
                token(&base_path.display().to_string())
            ),
        )
    })?;
    let mut base = resolve(&base_path, &base_text, sources)?;
    let base_dir = base_path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    if let Value::Mapping(m) = &mut base {
        // The extending spec is its own experiment: its own name and expectations.
        m.remove("name");
        m.remove("expectations");
        m.remove("extends");
        // Road files stay relative to the spec that names them.
        if canonical(&base_dir) != canonical(&dir) {
            if let Some(Value::Sequence(roads)) = m.get_mut("roads") {
                for r in roads {
                    if let Some(Value::String(f)) = r.get_mut("file") {
                        if Path::new(f.as_str()).is_relative() {
                            *f = canonical(&base_dir).join(&*f).display().to_string();
                        }
                    }
                }
            }
        }
    }
    if let Value::Mapping(m) = &mut value {
        m.remove("extends");
        // An extending spec that lists variants runs those, not the base's too.
        if m.contains_key("variants") {
            if let Value::Mapping(b) = &mut base {
                b.remove("variants");
            }
        }
    }
    merge(&mut base, &value);
    Ok(base)
}

/// Merges `over` into `base`: mappings key by key, anything else replaced.
fn merge(base: &mut Value, over: &Value) {
    match (base, over) {
        (Value::Mapping(b), Value::Mapping(o)) => {
            for (k, v) in o {
                match b.get_mut(k) {
                    Some(bv) => merge(bv, v),
                    None => {
                        b.insert(k.clone(), v.clone());
                    }
                }
            }
        }
        (b, o) => *b = o.clone(),
    }
}

/// Reads a spec file's text, merges it over the specs it extends and applies
/// the `--set` overrides: the layered YAML tree, and the spec it parses to.
pub(super) fn layered(
    path: &Path,
    text: &str,
    overrides: &[String],
    sources: &mut Sources,
) -> Result<(Value, Spec)> {
    let mut value = resolve(path, text, sources)?;
    for o in overrides {
        let key = o.split_once('=').map(|k| k.0).unwrap_or(o);
        if key == "extends" || key.starts_with("extends.") {
            return Err(Error::input(
                path,
                Some(&format!("--set {}", token(o))),
                "`extends` chooses the file the other keys are merged over, so it cannot be \
                 overridden: write it in the spec",
            ));
        }
        apply_override(&mut value, o)
            .map_err(|m| Error::input(path, Some(&format!("--set {}", token(o))), m))?;
    }
    sources.overrides = overrides.to_vec();
    let spec: Spec = tracked(value.clone()).map_err(|t| {
        let message = t.message();
        // The key the error is about: its place, and an unknown key's name.
        let mut at = segments(&t.path);
        if let Some(name) = message
            .strip_prefix("unknown field `")
            .and_then(|r| r.split('`').next())
        {
            at.push(name.to_string());
        }
        match sources.culprit(&at) {
            Some(o) => Error::input(
                path,
                Some(&format!("--set {}", token(o))),
                if t.path.is_empty() {
                    message
                } else {
                    format!("{}: {message}", t.path)
                },
            ),
            None if t.path.is_empty() => Error::input(path, None, message),
            None => sources.error(&t.path, message),
        }
    })?;
    Ok((value, spec))
}

/// The variants of a layered spec, each its own spec: the base with the
/// variant's keys merged over it (road sets and algorithms named by name
/// replaced by the base's entries); one variant `main` where none are declared.
pub(super) fn variants(
    path: &Path,
    value: &Value,
    spec: &Spec,
    sources: &Sources,
) -> Result<Vec<(String, Spec)>> {
    if spec.variants.is_empty() {
        return Ok(vec![("main".into(), spec.clone())]);
    }
    let mut base = value.clone();
    if let Value::Mapping(m) = &mut base {
        m.remove("variants");
    }
    let mut out = Vec::new();
    for (k, v) in &spec.variants {
        let name = k
            .as_str()
            .ok_or_else(|| {
                Error::input(path, Some("variants"), "expected variant names as strings")
            })?
            .to_string();
        let field = format!("variants.{name}");
        if !super::validate::valid_name(&name) {
            return Err(sources.error(
                &field,
                format!("expected a name of {}", super::validate::name_rule()),
            ));
        }
        let mut merged = base.clone();
        match v {
            Value::Mapping(over) => {
                if over.contains_key("variants")
                    || over.contains_key("name")
                    || over.contains_key("extends")
                {
                    return Err(sources.error(
                        &field,
                        "a variant may not set `name`, `extends` or `variants`".into(),
                    ));
                }
                let mut over = over.clone();
                resolve_names(&base, &mut over, "roads", "road set", |r| {
                    r.get("name").and_then(Value::as_str).map(str::to_owned)
                })
                .map_err(|m| sources.error(&format!("{field}.roads"), m))?;
                resolve_names(&base, &mut over, "algorithms", "algorithm", |a| {
                    a.as_mapping()
                        .filter(|m| m.len() == 1)
                        .and_then(|m| m.keys().next())
                        .and_then(Value::as_str)
                        .map(str::to_owned)
                })
                .map_err(|m| sources.error(&format!("{field}.algorithms"), m))?;
                merge(&mut merged, &Value::Mapping(over));
            }
            Value::Null => {}
            _ => return Err(sources.error(&field, "expected a mapping of keys to override".into())),
        }
        let vspec: Spec = tracked(merged).map_err(|t| {
            if t.path.is_empty() {
                Error::input(path, Some(&field), t.message())
            } else {
                sources.error(&format!("{field}.{}", t.path), t.message())
            }
        })?;
        out.push((name, vspec));
    }
    Ok(out)
}
