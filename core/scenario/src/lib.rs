//! Scenario files: one TOML file configures a whole run, and every process reads the same file.
//!
//! - [`Scenario::from_toml`] parses and validates text (no I/O: the caller reads the file and
//!   passes its name for error messages). Unknown keys and out-of-range values are errors that
//!   name the file, the key, the value and the allowed range, on one line.
//! - [`Scenario::to_toml`] writes the canonical, fully-resolved form (every default spelled
//!   out); that text is what the launcher hands to every process and what the recording keeps.
//! - [`layout::Layout`] derives the seeded obstacle field and the initial lander positions.
//! - [`seeds`] derives independent random streams from (master seed, purpose, index).
//!
//! Frame and units: the planar model lives in the `map` frame, x and y in metres, origin at
//! the centre of the target area unless the file says otherwise; time in seconds (sim time is
//! kept as integer nanoseconds downstream).

pub mod faults;
pub mod layout;
pub mod seeds;
mod spec;
mod validate;

pub use spec::*;

use thiserror::Error;

/// Everything that can be wrong with a scenario. Each variant displays as one line.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ScenarioError {
    /// The text is not valid TOML for a scenario (syntax, unknown key, wrong type).
    #[error("{file}: {location}{message}")]
    Parse { file: String, location: String, message: String },
    /// A value parsed but lies outside its allowed range.
    #[error("{file}: key `{key}` = {value} is out of range (allowed: {allowed})")]
    OutOfRange { file: String, key: String, value: String, allowed: String },
    /// The seeded layout could not be built (e.g. no room to place the landers).
    #[error("{file}: {message}")]
    Layout { file: String, message: String },
    /// A key of an older version, renamed since (see [`RENAMED_KEYS`]).
    #[error("{file}: key `{old}` was renamed `{new}`; use the new name{}", renamed_hint(new))]
    Renamed { file: String, old: &'static str, new: &'static str },
}

/// What a user moving a key to its new name should also know.
fn renamed_hint(new: &str) -> &'static str {
    if new.starts_with("contact.") {
        " (the contact law is now `regolith` by default; `contact.model = \"spring_damper\"` keeps the law the old keys were for)"
    } else {
        ""
    }
}

/// Scenario keys renamed since recordings were first made, `(old, new)` as dotted paths: one
/// spelling for each unit (`_n_m` torque in N m, `_n_per_m` stiffness in N/m, `_n_s_per_m`
/// damping in N s/m). A scenario file with an old name is refused with the new one
/// ([`Scenario::from_toml`]); a recording's scenario text is read with either
/// ([`Scenario::from_recorded_toml`]).
pub const RENAMED_KEYS: &[(&str, &str)] = &[
    ("lander.wheel_max_torque_nm", "lander.wheel_max_torque_n_m"),
    ("lander.wheel_brake_torque_nm", "lander.wheel_brake_torque_n_m"),
    ("lander.contact_stiffness_n_m", "contact.stiffness_n_per_m"),
    ("lander.contact_damping_n_s_m", "contact.damping_n_s_per_m"),
    ("lander.contact_stiffness_n_per_m", "contact.stiffness_n_per_m"),
    ("lander.contact_damping_n_s_per_m", "contact.damping_n_s_per_m"),
    ("lander.friction_mu", "contact.friction_mu"),
    ("control.kp_nm_per_rad", "control.kp_n_m_per_rad"),
    ("control.kd_nm_s_per_rad", "control.kd_n_m_s_per_rad"),
];

/// What a recording made before a key existed is read with.
#[derive(Clone, Copy, Debug)]
pub enum Before {
    /// This number.
    Float(f64),
    /// This integer.
    Integer(i64),
    /// This string.
    Str(&'static str),
    /// This boolean.
    Bool(bool),
    /// The value of that other key of the same text (its default when the text lacks it).
    Copy(&'static str),
}

/// Scenario keys added since recordings were first made, each with what a recording made before
/// it existed is read with ([`Scenario::from_recorded_toml`]), so that it re-simulates as recorded.
pub const ADDED_KEYS: &[(&str, Before)] = &[
    // before the [contact] table, the contact law was the spring-damper
    ("contact.model", Before::Str("spring_damper")),
    // before the planner's settling rule: no fade, no start threshold above the deadband
    ("planner.fade_m", Before::Float(0.0)),
    ("planner.start_force_n", Before::Copy("planner.min_force_n")),
    // before the settled window: one step's displacement (planar), at rest (rigid body)
    ("metrics.settle_window_steps", Before::Integer(0)),
    // before hops were aimed in the rotating frame: the uniform-field plan
    ("control.hop_aim", Before::Str("uniform")),
    // before lander-lander contact in the rigid-body model: landers passed through each other
    ("contact.between_landers", Before::Bool(false)),
];

/// The default value of the dotted key `path`.
fn default_value(path: &str) -> Option<toml::Value> {
    let mut defaults: toml::Table =
        Scenario::from_toml("name = \"default\"", "default").ok()?.to_toml().parse().ok()?;
    parent(&mut defaults, path).and_then(|(t, k)| t.get(k).cloned())
}

/// Sets `path` (a dotted key) to `value` in `table`, creating its table if needed.
fn insert(table: &mut toml::Table, path: &str, value: toml::Value) -> bool {
    let (head, key) = path.rsplit_once('.').unwrap_or(("", path));
    if !head.is_empty() && !table.contains_key(head) {
        table.insert(head.to_string(), toml::Value::Table(toml::Table::new()));
    }
    parent(table, path).map(|(t, _)| t.insert(key.to_string(), value)).is_some()
}

/// The table holding `path`'s last key, and that key.
fn parent<'a>(table: &'a mut toml::Table, path: &'a str) -> Option<(&'a mut toml::Table, &'a str)> {
    let (head, key) = path.rsplit_once('.').unwrap_or(("", path));
    let mut t = table;
    for part in head.split('.').filter(|p| !p.is_empty()) {
        t = t.get_mut(part)?.as_table_mut()?;
    }
    Some((t, key))
}

impl Scenario {
    /// Parse and validate scenario text; `file` names it in errors. A key renamed since
    /// ([`RENAMED_KEYS`]) is refused with its new name.
    pub fn from_toml(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
        if let Ok(mut table) = text.parse::<toml::Table>() {
            for &(old, new) in RENAMED_KEYS {
                if parent(&mut table, old).is_some_and(|(t, key)| t.contains_key(key)) {
                    return Err(ScenarioError::Renamed { file: file.to_string(), old, new });
                }
            }
        }
        Self::parse(text, file)
    }

    /// [`Scenario::from_toml`] for the scenario text a recording keeps, which may use the names
    /// of [`RENAMED_KEYS`] from before they were renamed, and may lack the keys of [`ADDED_KEYS`]
    /// (a recording keeps every key spelled out, so a missing one was added after it was made):
    /// those are read with the value that gives the behaviour of before, not today's default.
    pub fn from_recorded_toml(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
        let Ok(mut table) = text.parse::<toml::Table>() else { return Self::parse(text, file) };
        let mut changed = false;
        for &(old, new) in RENAMED_KEYS {
            let Some(v) = parent(&mut table, old).and_then(|(t, key)| t.remove(key)) else { continue };
            changed |= insert(&mut table, new, v);
        }
        for &(key, before) in ADDED_KEYS {
            if parent(&mut table, key).is_some_and(|(t, k)| t.contains_key(k)) {
                continue;
            }
            let value = match before {
                Before::Float(v) => Some(toml::Value::Float(v)),
                Before::Integer(v) => Some(toml::Value::Integer(v)),
                Before::Str(v) => Some(toml::Value::String(v.to_string())),
                Before::Bool(v) => Some(toml::Value::Boolean(v)),
                Before::Copy(other) => {
                    parent(&mut table, other).and_then(|(t, k)| t.get(k).cloned()).or_else(|| default_value(other))
                }
            };
            if let Some(v) = value {
                changed |= insert(&mut table, key, v);
            }
        }
        if !changed {
            return Self::parse(text, file);
        }
        Self::parse(&toml::to_string(&table).unwrap_or_default(), file)
    }

    fn parse(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
        let de = toml::Deserializer::new(text);
        let scenario: Scenario = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            let line = inner.span().map(|s| line_of(text, s.start));
            let message = one_line(inner.message());
            let mut location = String::new();
            if let Some(l) = line {
                location.push_str(&format!("line {l}: "));
            }
            if !path.is_empty() && path != "." {
                location.push_str(&format!("key `{path}`: "));
            }
            ScenarioError::Parse { file: file.to_string(), location, message }
        })?;
        validate::validate(&scenario, file)?;
        Ok(scenario)
    }

    /// The canonical text of this scenario with every key spelled out.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serialises")
    }

    /// Apply the launcher's overrides, then re-validate.
    pub fn with_overrides(mut self, overrides: &Overrides, file: &str) -> Result<Scenario, ScenarioError> {
        if let Some(n) = overrides.landers {
            self.landers = n;
        }
        if let Some(k) = overrides.steps {
            self.steps = k;
        }
        if let Some(s) = overrides.seed {
            self.seed = s;
        }
        validate::validate(&self, file)?;
        Ok(self)
    }

    /// Re-validate after changing fields in code; `file` names the scenario in errors.
    pub fn validated(self, file: &str) -> Result<Scenario, ScenarioError> {
        validate::validate(&self, file)?;
        Ok(self)
    }

    /// The step duration in integer nanoseconds.
    pub fn dt_ns(&self) -> u64 {
        hopswarm_units::ns_of_seconds(self.dynamics.dt_s)
    }
}

/// Command-line overrides the launcher may apply to a scenario.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Overrides {
    pub landers: Option<u16>,
    pub steps: Option<u64>,
    pub seed: Option<u64>,
}

fn line_of(text: &str, byte: usize) -> usize {
    text[..byte.min(text.len())].bytes().filter(|&b| b == b'\n').count() + 1
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests;
