//! The built-in scenarios: the paper's §3 cases, ships, and the zero-error floors. Their
//! TOML lives in `host-sim/scenarios/`, compiled in.

/// (name, TOML source) of every built-in, in listing order.
pub const BUILTINS: &[(&str, &str)] = &[
    (
        "paper-3.1-no-rotation",
        include_str!("../../scenarios/paper-3.1-no-rotation.toml"),
    ),
    (
        "paper-3.2-z-axis",
        include_str!("../../scenarios/paper-3.2-z-axis.toml"),
    ),
    (
        "paper-3.3-optimal-axis",
        include_str!("../../scenarios/paper-3.3-optimal-axis.toml"),
    ),
    (
        "paper-3.3-unequal-drifts",
        include_str!("../../scenarios/paper-3.3-unequal-drifts.toml"),
    ),
    (
        "paper-3.4-sf-no-rotation",
        include_str!("../../scenarios/paper-3.4-sf-no-rotation.toml"),
    ),
    (
        "paper-3.4-sf-continuous",
        include_str!("../../scenarios/paper-3.4-sf-continuous.toml"),
    ),
    (
        "paper-3.4-sf-reversing",
        include_str!("../../scenarios/paper-3.4-sf-reversing.toml"),
    ),
    (
        "align-static",
        include_str!("../../scenarios/align-static.toml"),
    ),
    (
        "align-static-continuous",
        include_str!("../../scenarios/align-static-continuous.toml"),
    ),
    (
        "align-static-four-position",
        include_str!("../../scenarios/align-static-four-position.toml"),
    ),
    (
        "align-dual-16-position",
        include_str!("../../scenarios/align-dual-16-position.toml"),
    ),
    (
        "align-moored",
        include_str!("../../scenarios/align-moored.toml"),
    ),
    (
        "align-optimal-axis-72h",
        include_str!("../../scenarios/align-optimal-axis-72h.toml"),
    ),
    (
        "ship-moored",
        include_str!("../../scenarios/ship-moored.toml"),
    ),
    (
        "ship-under-way",
        include_str!("../../scenarios/ship-under-way.toml"),
    ),
    (
        "zero-error-static",
        include_str!("../../scenarios/zero-error-static.toml"),
    ),
    (
        "zero-error-tilted",
        include_str!("../../scenarios/zero-error-tilted.toml"),
    ),
    (
        "zero-error-reversing",
        include_str!("../../scenarios/zero-error-reversing.toml"),
    ),
    (
        "zero-error-ship-moored",
        include_str!("../../scenarios/zero-error-ship-moored.toml"),
    ),
    (
        "dual-16-position",
        include_str!("../../scenarios/dual-16-position.toml"),
    ),
    (
        "zero-error-dual-16-position",
        include_str!("../../scenarios/zero-error-dual-16-position.toml"),
    ),
];

/// The TOML of built-in `name`.
pub fn source(name: &str) -> Option<&'static str> {
    BUILTINS.iter().find(|(n, _)| *n == name).map(|(_, s)| *s)
}

/// Every built-in's name.
pub fn names() -> Vec<&'static str> {
    BUILTINS.iter().map(|(n, _)| *n).collect()
}

/// One line of `rins-sim scenarios`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BuiltinInfo {
    /// Name to pass to `rins-sim run`.
    pub name: String,
    /// What it shows.
    pub description: String,
    /// Simulated hours.
    pub duration_h: f64,
}

/// Every built-in with its description.
pub fn list() -> Vec<BuiltinInfo> {
    BUILTINS
        .iter()
        .filter_map(|(n, s)| {
            let f: super::ScenarioFile = toml::from_str(s).ok()?;
            Some(BuiltinInfo {
                name: (*n).to_string(),
                description: f.description,
                duration_h: f.duration_h,
            })
        })
        .collect()
}
