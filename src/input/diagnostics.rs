//! Where a case- or mesh-file error is and how to say it: toml's parse errors as one line with
//! file, line and key path; the line and key path of any value from toml's spans; did-you-mean
//! suggestions; serde's type names in user terms.

use crate::error::{Result, VbiError};

/// Deserialize TOML text, turning the parser's error into a one-line message with file and line.
pub fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, file: &str) -> Result<T> {
    toml::from_str(text).map_err(|e| {
        let line = e
            .span()
            .map(|s| 1 + text[..s.start.min(text.len())].matches('\n').count());
        let message = e.message().trim().replace('\n', " ");
        let key = e.span().and_then(|s| {
            key_at(text, s.start).or_else(|| {
                // toml names no key in "duplicate key": read it from the text
                message
                    .starts_with("duplicate key")
                    .then(|| key_written_at(text, s.start))
                    .flatten()
            })
        });
        let message = match &key {
            Some(k) if message == "duplicate key" => {
                format!("duplicate key: `{k}` is given twice; remove one")
            }
            _ => message,
        };
        VbiError::Input {
            file: file.to_string(),
            line,
            key: key.unwrap_or_default(),
            message: plain_types(&with_suggestion(&message)),
        }
    })
}

/// `s` with control characters escaped (`\u{1b}`), so a title cannot drive the terminal.
pub fn printable(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// The dotted path of a key written at byte `pos` (for a duplicate key, which toml's parse
/// errors do not name): the key's text after the last table header above it.
fn key_written_at(text: &str, pos: usize) -> Option<String> {
    let pos = pos.min(text.len());
    let start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
    let line = &text[start..];
    let key = line
        .split(['=', '\n'])
        .next()?
        .trim()
        .trim_start_matches('[')
        .trim_end_matches(']')
        .trim();
    if key.is_empty() {
        return None;
    }
    let header = text[..start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    Some(match header {
        Some(h) if !line.trim_start().starts_with('[') => format!("{h}.{key}"),
        _ => key.to_string(),
    })
}

/// serde's type names in user terms: "expected f64" → "expected a number".
pub fn plain_types(message: &str) -> String {
    message
        .replace("expected f64", "expected a number")
        .replace("expected usize", "expected a whole number >= 0")
        .replace("expected u64", "expected a whole number >= 0")
        .replace("expected i64", "expected a whole number")
        .replace("expected a sequence", "expected a list [ ... ]")
        .replace("invalid type: sequence", "invalid type: a list")
        .replace("invalid type: map", "invalid type: a table")
}

/// "unknown field `Ee`, expected one of `E`, `I`" → adds "; did you mean `E`?"
pub fn with_suggestion(message: &str) -> String {
    let Some(rest) = message.strip_prefix("unknown field `") else {
        return message.to_string();
    };
    let Some((given, tail)) = rest.split_once('`') else {
        return message.to_string();
    };
    let known: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
    let best = known
        .iter()
        .map(|k| (edit_distance(&given.to_lowercase(), &k.to_lowercase()), *k))
        .min();
    match best {
        Some((d, k)) if d <= 2.max(given.len() / 3) => format!("{message}; did you mean `{k}`?"),
        _ => message.to_string(),
    }
}

/// Levenshtein distance (for did-you-mean suggestions).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != *cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The dotted path (`bridge.supports[1]`, `run.direction`) of the innermost key or value whose
/// source span contains byte `pos`: names the key a deserializer error points at.
pub fn key_at(text: &str, pos: usize) -> Option<String> {
    use toml::de::{DeTable, DeValue};
    use toml::Spanned;
    let inside = |r: std::ops::Range<usize>| r.start <= pos && pos < r.end.max(r.start + 1);
    // a standard table's span is only its header, so tables are searched, not span-tested
    fn in_value(
        v: &Spanned<DeValue>,
        inside: &dyn Fn(std::ops::Range<usize>) -> bool,
    ) -> Option<String> {
        match v.get_ref() {
            DeValue::Table(t) => in_table(t, inside),
            DeValue::Array(items) => items
                .iter()
                .enumerate()
                .find_map(|(i, item)| match in_value(item, inside) {
                    Some(sub) => Some(format!("[{i}].{sub}")),
                    None => inside(item.span()).then(|| format!("[{i}]")),
                }),
            _ => None,
        }
    }
    fn in_table(t: &DeTable, inside: &dyn Fn(std::ops::Range<usize>) -> bool) -> Option<String> {
        t.iter().find_map(|(k, v)| {
            let name = k.get_ref();
            match in_value(v, inside) {
                Some(sub) if sub.starts_with('[') => Some(format!("{name}{sub}")),
                Some(sub) => Some(format!("{name}.{sub}")),
                None => (inside(k.span()) || inside(v.span())).then(|| name.to_string()),
            }
        })
    }
    let doc = DeTable::parse(text).ok()?;
    in_table(doc.get_ref(), &inside)
}

/// The 1-based line where the value at `path` is written, e.g. `bridge.E`, `run.probes`,
/// `bridge.supports[2]`, `vehicle.axles[1].load` — found in toml's spans, so keys in inline
/// tables, dotted keys and arrays of tables are found too. A path that is only partly present
/// (a missing key) gives the line of its deepest present table; `None` when nothing matches or
/// the text does not parse.
pub fn key_line(text: &str, path: &str) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let doc = DeTable::parse(text).ok()?;
    let line =
        |span: std::ops::Range<usize>| 1 + text[..span.start.min(text.len())].matches('\n').count();
    let mut table = doc.get_ref();
    let mut found = None;
    for seg in path.split('.').filter(|s| !s.is_empty()) {
        let (name, index) = match seg.split_once('[') {
            Some((n, rest)) => (n, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (seg, None),
        };
        let Some((key, value)) = table.iter().find(|(k, _)| k.get_ref().as_ref() == name) else {
            break;
        };
        found = Some(line(key.span()));
        let mut value = value;
        if let (Some(i), DeValue::Array(items)) = (index, value.get_ref()) {
            match items.get(i) {
                Some(item) => {
                    found = Some(line(item.span()));
                    value = item;
                }
                None => break,
            }
        }
        match value.get_ref() {
            DeValue::Table(t) => table = t,
            _ => break,
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lines come from toml's spans: inline tables, dotted keys, arrays of tables and
    /// multi-line arrays are found where a line scan would miss them.
    #[test]
    fn key_lines_follow_the_toml_structure() {
        let text = "title = \"t\"\n\
            run.dt = 0.001\n\
            bridge = { E = 1e9,\n  I = 2.0 }\n\
            [vehicle]\n\
            loads = [\n  1.0,\n  2.0,\n]\n\
            [[axle]]\nload = 1.0\n\
            [[axle]]\nload = 2.0\n\
            [road]\nrough = { class = \"A\" }\n";
        for (path, line) in [
            ("title", Some(1)),
            ("run.dt", Some(2)),
            ("bridge.E", Some(3)),
            ("bridge.I", Some(4)),
            ("vehicle", Some(5)),
            ("vehicle.loads", Some(6)),
            ("vehicle.loads[1]", Some(8)),
            ("axle[0].load", Some(11)),
            ("axle[1].load", Some(13)),
            ("road.rough.class", Some(15)),
            ("road.speed", Some(14)),
            ("nothing.here", None),
        ] {
            assert_eq!(key_line(text, path), line, "{path}");
        }
        assert_eq!(key_line("not = toml = at all", "not"), None);
    }

    #[test]
    fn a_duplicate_key_is_named_and_control_characters_are_escaped() {
        let e = parse_toml::<toml::Table>("[bridge]\nspans = [1.0]\nspans = [2.0]\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("c.toml:3") && e.contains("bridge.spans"), "{e}");
        let e = parse_toml::<toml::Table>("title = \"a\"\ntitle = \"b\"\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`title`"), "{e}");
        assert_eq!(printable("a\u{1b}[2Jb\tc Frýba"), "a\\u{1b}[2Jb\\tc Frýba");
    }
}
