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
}

impl Scenario {
    /// Parse and validate scenario text; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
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
        (self.dynamics.dt_s * 1e9).round() as u64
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
