//! Scenario errors that name the file, line and key.

use std::fmt;

/// A refused scenario: where and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScenarioError {
    /// The file (or `builtin:NAME`).
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// Dotted key, e.g. `table.axis`.
    pub key: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, self.key.is_empty()) {
            (0, _) => write!(f, "{}: {}", self.file, self.message),
            (_, true) => write!(f, "{}:{}: {}", self.file, self.line, self.message),
            _ => write!(
                f,
                "{}:{}: key `{}`: {}",
                self.file, self.line, self.key, self.message
            ),
        }
    }
}

impl std::error::Error for ScenarioError {}

/// 1-based line of byte `offset` in `src`.
pub fn line_of(src: &str, offset: usize) -> usize {
    src.get(..offset.min(src.len()))
        .map_or(1, |s| s.bytes().filter(|b| *b == b'\n').count() + 1)
}

/// The header (`[a.b]` or `[[a.b]]`) in force at line `line` (1-based), if any.
pub fn table_at(src: &str, line: usize) -> Option<String> {
    src.lines().take(line).filter_map(header).last()
}

/// The table a header line `[a.b]` or `[[a.b]]` names, if the line is one.
pub fn header(l: &str) -> Option<String> {
    let t = l.split('#').next().unwrap_or("").trim();
    let inner = t.strip_prefix("[[").and_then(|x| x.strip_suffix("]]"));
    let inner = inner.or_else(|| t.strip_prefix('[').and_then(|x| x.strip_suffix(']')));
    inner.map(|s| s.trim().to_string())
}

/// The key assigned on a line (`key = …`), if it is an assignment.
pub fn key_on_line(src: &str, line: usize) -> Option<String> {
    let l = src.lines().nth(line.checked_sub(1)?)?;
    let (k, _) = l.split_once('=')?;
    let k = k.trim();
    (!k.is_empty() && !k.starts_with('[')).then(|| k.trim_matches('"').to_string())
}

/// The line where `key` is assigned under header `table` (None: top level); else that of
/// the first `[[table.key]]` entry (an array of tables, such as `[[table.faults]]`); else
/// the header's line; else 1.
pub fn line_of_key(src: &str, table: Option<&str>, key: &str) -> usize {
    let mut current: Option<String> = None;
    let mut header_line = None;
    let mut entry_line = None;
    let entry = table.map_or_else(|| key.to_string(), |t| format!("{t}.{key}"));
    for (i, l) in src.lines().enumerate() {
        if let Some(h) = header(l) {
            if Some(h.as_str()) == table && header_line.is_none() {
                header_line = Some(i + 1);
            }
            if h == entry && entry_line.is_none() {
                entry_line = Some(i + 1);
            }
            current = Some(h);
            continue;
        }
        if current.as_deref() == table {
            if let Some((k, _)) = l.split_once('=') {
                if k.trim().trim_matches('"') == key {
                    return i + 1;
                }
            }
        }
    }
    entry_line.or(header_line).unwrap_or(1)
}

/// The line of the `n`-th (from 0) `[[table.key]]` entry; else [`line_of_key`].
pub fn line_of_entry(src: &str, table: Option<&str>, key: &str, n: usize) -> usize {
    let entry = table.map_or_else(|| key.to_string(), |t| format!("{t}.{key}"));
    src.lines()
        .enumerate()
        .filter(|(_, l)| l.trim_start().starts_with("[[") && header(l).as_deref() == Some(&entry))
        .nth(n)
        .map_or_else(|| line_of_key(src, table, key), |(i, _)| i + 1)
}

/// Levenshtein distance of two short strings (for "did you mean").
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = "[table]\nscheme = \"x\"\n\n[[table.faults]]\nkind = \"stall\"\nat_s = 1.0\n\n[[table.faults]]\nkind = \"stall\"\nat_s = -1.0\n\n[[imu.faults]]\nat_s = 2.0\n";

    #[test]
    fn an_array_of_tables_key_is_found_at_its_entries() {
        // A key assigned under the table is found where it is assigned.
        assert_eq!(line_of_key(SRC, Some("table"), "scheme"), 2);
        // An array of tables has no `key =` line: the first entry's header.
        assert_eq!(line_of_key(SRC, Some("table"), "faults"), 4);
        assert_eq!(line_of_key(SRC, Some("imu"), "faults"), 12);
        // Entry n of it: its own header.
        assert_eq!(line_of_entry(SRC, Some("table"), "faults", 0), 4);
        assert_eq!(line_of_entry(SRC, Some("table"), "faults", 1), 8);
        // Past the last entry, or a key that is nowhere: as line_of_key.
        assert_eq!(line_of_entry(SRC, Some("table"), "faults", 2), 4);
        assert_eq!(line_of_key(SRC, Some("table"), "outer_faults"), 1);
    }
}
