//! Where in a campaign file an error is: the same `FILE:LINE: key `KEY`` as the scenario
//! loader ([`ScenarioError`]), with its line and key finders.

use crate::scenario::{header, key_on_line, line_of, line_of_key, table_at, ScenarioError};

/// A refusal of `key` under `table` (None: top level) in `file`, at the key's line.
pub(crate) fn at_key(
    src: &str,
    file: &str,
    table: Option<&str>,
    key: &str,
    message: String,
) -> ScenarioError {
    ScenarioError {
        file: file.to_string(),
        line: line_of_key(src, table, key),
        key: table.map_or_else(|| key.to_string(), |t| format!("{t}.{key}")),
        message,
    }
}

/// A TOML parse or serde error (syntax, unknown key, wrong type, missing key) located.
pub(crate) fn toml_error(src: &str, file: &str, e: &toml::de::Error) -> ScenarioError {
    let line = e.span().map_or(1, |s| line_of(src, s.start));
    let message = e.message().trim().to_string();
    let named = message.starts_with("unknown field") || message.starts_with("missing field");
    let quoted = message.split('`').nth(1).filter(|_| named);
    let on_header = src
        .lines()
        .nth(line.saturating_sub(1))
        .and_then(header)
        .is_some();
    let table = table_at(src, line);
    let key = match (quoted, key_on_line(src, line)) {
        (Some(q), _) => q.to_string(),
        (None, Some(k)) => k,
        (None, None) => String::new(),
    };
    // An unknown table is named by its header; a key inside a table gets the table's prefix.
    let unknown_table = on_header && message.starts_with("unknown field");
    let key = match table {
        Some(t) if key.is_empty() => t,
        Some(t) if !unknown_table => format!("{t}.{key}"),
        _ => key,
    };
    ScenarioError {
        file: file.to_string(),
        line,
        key,
        message,
    }
}
