//! Finds where a dotted field path such as `vehicle.sprung_mass` is written in
//! a YAML text, so that errors found after parsing can still name a line.

/// 1-based line and column of the last key of `path`, searching each key after
/// the previous one; `None` if a key is not written (a default was used).
pub fn locate(text: &str, path: &str) -> Option<(usize, usize)> {
    let mut from = 0usize;
    let mut found = None;
    for seg in path.split('.') {
        let key = seg.split('[').next().unwrap_or(seg).trim();
        if key.is_empty() {
            continue;
        }
        let (offset, _) = text[from..].match_indices(key).find(|(i, _)| {
            let at = from + i;
            let before = text[..at].chars().next_back();
            let after = &text[at + key.len()..];
            matches!(before, None | Some(' ' | '\n' | '{' | ',' | '-' | '\t'))
                && after.trim_start_matches(' ').starts_with(':')
        })?;
        from += offset;
        let line = text[..from].matches('\n').count() + 1;
        let col = from - text[..from].rfind('\n').map(|i| i + 1).unwrap_or(0) + 1;
        found = Some((line, col));
        from += key.len();
    }
    found
}

#[cfg(test)]
mod tests {
    use super::locate;

    #[test]
    fn finds_nested_keys_in_block_and_flow_style() {
        let t =
            "name: x\nvehicle:\n  speed: 3\n  sprung_mass: 0\nsimulation: {duration: 1, dt: 2}\n";
        assert_eq!(locate(t, "vehicle.sprung_mass"), Some((4, 3)));
        assert_eq!(locate(t, "simulation.dt"), Some((5, 27)));
        assert_eq!(locate(t, "bounds.damping"), None);
    }
}
