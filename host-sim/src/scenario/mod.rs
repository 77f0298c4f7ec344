//! Scenarios: TOML files (or built-ins) parsed, validated and resolved into SI units.
//!
//! Every refusal is a [`ScenarioError`] naming the file, line and key: syntax errors,
//! unknown keys, wrong types and missing keys come from the TOML parser with its span;
//! out-of-range values and non-unit axes from [`resolve`], which finds the key's line.

pub mod builtin;
mod dual;
pub(crate) mod error;
pub mod file;
pub(crate) mod resolve;

pub use error::ScenarioError;
/// Where in a TOML source a key or a byte is (shared with the campaign loader).
pub(crate) use error::{header, key_on_line, line_of, line_of_key, table_at};
pub use file::ScenarioFile;
pub use resolve::{AlignSetup, Scenario, TableSetup};

/// Parses and validates scenario text `src` read from `file` (for messages).
pub fn parse(src: &str, file: &str) -> Result<Scenario, ScenarioError> {
    let raw: ScenarioFile = toml::from_str(src).map_err(|e| toml_error(src, file, &e))?;
    resolve::resolve(raw, src, file)
}

/// A TOML parse error of `src` (read from `file`) as a [`ScenarioError`]: its line, and the
/// key (dotted) named by the message, assigned on that line, or the header written there.
pub(crate) fn toml_error(src: &str, file: &str, e: &toml::de::Error) -> ScenarioError {
    let line = e.span().map_or(1, |s| line_of(src, s.start));
    let msg = e.message().trim().to_string();
    // `missing field `x``/`unknown field `x``: the key is in the message; otherwise the
    // key assigned on that line, or the header being written there.
    let field = msg.starts_with("missing field") || msg.starts_with("unknown field");
    let quoted = msg.split('`').nth(1).filter(|_| field).map(str::to_string);
    let text = src.lines().nth(line.saturating_sub(1)).unwrap_or("").trim();
    let (key, in_header) = match (quoted, key_on_line(src, line)) {
        (Some(q), _) => (q, false),
        (None, Some(k)) if !text.starts_with('[') => (k, false),
        _ => (
            text.trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim()
                .to_string(),
            text.starts_with('['),
        ),
    };
    let key = match table_at(src, line) {
        _ if in_header => key,
        Some(t) if !key.is_empty() && !key.contains('.') => format!("{t}.{key}"),
        Some(t) if key.is_empty() => t,
        _ => key,
    };
    ScenarioError {
        file: file.to_string(),
        line,
        key,
        message: msg,
    }
}

/// Loads a scenario: a path to a TOML file, or the name of a built-in.
pub fn load(path_or_name: &str) -> Result<Scenario, ScenarioError> {
    if let Some(src) = builtin::source(path_or_name) {
        return parse(src, &format!("builtin:{path_or_name}"));
    }
    match std::fs::read_to_string(path_or_name) {
        Ok(src) => parse(&src, path_or_name),
        Err(e) => {
            let nearest = builtin::names()
                .into_iter()
                .min_by_key(|n| error::edit_distance(path_or_name, n));
            let message = match (e.kind(), nearest) {
                (std::io::ErrorKind::NotFound, Some(n))
                    if error::edit_distance(path_or_name, n) <= 3 =>
                {
                    format!("no such file or built-in scenario; did you mean `{n}`?")
                }
                (std::io::ErrorKind::NotFound, _) => format!(
                    "no such file or built-in scenario (built-ins: {}; `rins-sim scenarios` lists them)",
                    builtin::names().join(", ")
                ),
                _ => format!("cannot read it: {e}"),
            };
            Err(ScenarioError {
                file: path_or_name.to_string(),
                line: 0,
                key: String::new(),
                message,
            })
        }
    }
}
