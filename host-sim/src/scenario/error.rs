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

/// The line where `key` is assigned under header `table` (None: top level); else the
/// header's line; else 1.
pub fn line_of_key(src: &str, table: Option<&str>, key: &str) -> usize {
    let mut current: Option<String> = None;
    let mut header_line = None;
    for (i, l) in src.lines().enumerate() {
        if let Some(h) = header(l) {
            if Some(h.as_str()) == table && header_line.is_none() {
                header_line = Some(i + 1);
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
    header_line.unwrap_or(1)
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
