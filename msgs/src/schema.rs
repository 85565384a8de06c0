//! `.msg` parsing and rosbag2-style `ros2msg` schema assembly.
//!
//! The dependency list of a schema is computed from the `.msg` texts, the way
//! rosbag2's `LocalMessageDefinitionSource` does it: the field types of a
//! message (unqualified names resolved in the message's own package, `Header`
//! meaning `std_msgs/Header`) form a sorted set; the full text is the root's
//! text followed, depth first, by each dependency not yet written.

use std::collections::{BTreeSet, HashSet};
use std::fmt;

/// The line that precedes each dependency in a `ros2msg` schema.
pub const SEPARATOR: &str = "================================================================================";

/// Primitive (built-in) `.msg` types.
pub const PRIMITIVE_TYPES: &[&str] = &[
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64",
    "uint64", "string", "wstring",
];

/// rosbag2 gives up beyond this nesting depth.
const MAX_DEPTH: usize = 50;

/// One `.msg` definition compiled into the crate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MsgDef {
    /// ROS package, e.g. `"geometry_msgs"`.
    pub package: &'static str,
    /// `"msg"`, or `"srv"` for a service's request or response.
    pub kind: &'static str,
    /// Type name, e.g. `"Pose"`, `"StepSimulation_Request"`.
    pub name: &'static str,
    /// The `.msg` file's text.
    pub text: &'static str,
}

impl MsgDef {
    /// `"pkg/Type"`, the form used in `MSG:` lines and field types.
    pub fn short_name(&self) -> String {
        format!("{}/{}", self.package, self.name)
    }

    /// `"pkg/msg/Type"` (`"pkg/srv/Type_Request"` for a service's request).
    pub fn ros_name(&self) -> String {
        format!("{}/{}/{}", self.package, self.kind, self.name)
    }
}

/// Every `.msg` definition this crate knows, one per Rust message type.
pub fn registry() -> &'static [MsgDef] {
    crate::registry::REGISTRY
}

/// Finds a definition by `"pkg/Type"`, `"pkg/msg/Type"` or `"pkg/srv/Type"`.
pub fn lookup(name: &str) -> Option<&'static MsgDef> {
    let short = normalize(name)?;
    registry().iter().find(|d| d.short_name() == short)
}

/// A problem assembling a schema.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SchemaError {
    /// The name is not of the form `pkg/Type` or `pkg/msg/Type`.
    #[error("not a message type name: {0:?}")]
    BadName(String),
    /// No `.msg` text is known for a type.
    #[error("no .msg definition for {0}")]
    Unknown(String),
    /// A line of a `.msg` text could not be parsed.
    #[error("{type_name}: cannot parse line {line:?}")]
    BadLine {
        /// `pkg/Type` of the definition.
        type_name: String,
        /// The offending line.
        line: String,
    },
    /// Types nest deeper than rosbag2 allows (or are recursive).
    #[error("definition of {0} nests too deeply")]
    TooDeep(String),
}

/// Array-ness of a field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArrayKind {
    /// A single value.
    Scalar,
    /// `T[N]`: exactly `N` values, no length on the wire.
    Fixed(usize),
    /// `T[]`: a length-prefixed sequence.
    Unbounded,
    /// `T[<=N]`: a length-prefixed sequence of at most `N`.
    Bounded(usize),
}

/// A field of a `.msg` definition.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Field {
    /// A primitive type (`"float64"`, `"string"`, ...) or a resolved `"pkg/Type"`.
    pub type_name: String,
    /// Whether and how it is an array.
    pub array: ArrayKind,
    /// Field name.
    pub name: String,
    /// `N` of a bounded string element (`string<=N`), else 0.
    pub string_capacity: usize,
}

impl Field {
    /// The member rosidl gives a message with no field (CDR has no empty structure):
    /// `uint8 structure_needs_at_least_one_member`.
    pub fn placeholder() -> Field {
        Field {
            type_name: "uint8".into(),
            array: ArrayKind::Scalar,
            name: "structure_needs_at_least_one_member".into(),
            string_capacity: 0,
        }
    }

    /// Whether the element type is a primitive.
    pub fn is_primitive(&self) -> bool {
        PRIMITIVE_TYPES.contains(&self.type_name.as_str())
    }
}

/// A constant of a `.msg` definition (`uint8 MODE_NONE=0`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Constant {
    /// Primitive type.
    pub type_name: String,
    /// Constant name.
    pub name: String,
    /// The value as written.
    pub value: String,
}

/// The parsed content of a `.msg` text.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ParsedMsg {
    /// Fields in order.
    pub fields: Vec<Field>,
    /// Constants in order.
    pub constants: Vec<Constant>,
}

impl ParsedMsg {
    /// The sorted set of non-primitive field types (`"pkg/Type"`).
    pub fn dependencies(&self) -> BTreeSet<String> {
        self.fields.iter().filter(|f| !f.is_primitive()).map(|f| f.type_name.clone()).collect()
    }
}

/// `"pkg/Type"` or `"pkg/msg/Type"` to `"pkg/Type"`.
pub(crate) fn normalize_name(name: &str) -> Option<String> {
    normalize(name)
}

fn normalize(name: &str) -> Option<String> {
    let parts: Vec<&str> = name.split('/').collect();
    let ok = |s: &str| !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    match parts.as_slice() {
        [pkg, ty] if ok(pkg) && ok(ty) => Some(format!("{pkg}/{ty}")),
        [pkg, "msg" | "srv", ty] if ok(pkg) && ok(ty) => Some(format!("{pkg}/{ty}")),
        _ => None,
    }
}

/// Resolves a field's base type within `package`.
fn resolve(base: &str, package: &str) -> Option<String> {
    if PRIMITIVE_TYPES.contains(&base) {
        return Some(base.to_string());
    }
    if base == "Header" {
        return Some("std_msgs/Header".to_string());
    }
    if base.contains('/') {
        normalize(base)
    } else {
        normalize(&format!("{package}/{base}"))
    }
}

/// Splits `Type[...]` into the base type, its array kind and a string bound
/// (`string<=10`: 10; 0 without one).
fn split_type(token: &str) -> Option<(&str, ArrayKind, usize)> {
    let (base, array) = match token.find('[') {
        None => (token, ArrayKind::Scalar),
        Some(i) => {
            let inner = token[i + 1..].strip_suffix(']')?;
            let kind = if inner.is_empty() {
                ArrayKind::Unbounded
            } else if let Some(n) = inner.strip_prefix("<=") {
                ArrayKind::Bounded(n.parse().ok()?)
            } else {
                ArrayKind::Fixed(inner.parse().ok()?)
            };
            (&token[..i], kind)
        }
    };
    let (base, bound) = match base.find("<=") {
        Some(i) if matches!(&base[..i], "string" | "wstring") => (&base[..i], base[i + 2..].parse().ok()?),
        Some(_) => return None,
        None => (base, 0),
    };
    (!base.is_empty()).then_some((base, array, bound))
}

/// Parses a `.msg` text of package `package`.
pub fn parse_msg(text: &str, package: &str, type_name: &str) -> Result<ParsedMsg, SchemaError> {
    let mut parsed = ParsedMsg::default();
    for raw in text.lines() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let bad = || SchemaError::BadLine { type_name: format!("{package}/{type_name}"), line: raw.to_string() };
        let (type_token, rest) = line.split_once(char::is_whitespace).ok_or_else(bad)?;
        let rest = rest.trim_start();
        let (base, array, string_capacity) = split_type(type_token).ok_or_else(bad)?;
        let resolved = resolve(base, package).ok_or_else(bad)?;
        let uncommented = rest.split('#').next().unwrap_or("").trim();
        let constant = uncommented.split_once('=').filter(|(name, _)| !name.trim().contains(char::is_whitespace));
        if let Some((name, value)) = constant {
            // A constant; string constants keep everything after '='.
            let value = if matches!(base, "string" | "wstring") {
                rest.split_once('=').map(|(_, v)| v).unwrap_or("").trim()
            } else {
                value.trim()
            };
            parsed.constants.push(Constant {
                type_name: resolved,
                name: name.trim().to_string(),
                value: value.to_string(),
            });
        } else {
            // A field, possibly with a default value after its name.
            let name = uncommented.split_whitespace().next().ok_or_else(bad)?;
            parsed.fields.push(Field { type_name: resolved, array, name: name.to_string(), string_capacity });
        }
    }
    Ok(parsed)
}

/// Parses a registered definition.
pub fn parse_def(def: &MsgDef) -> Result<ParsedMsg, SchemaError> {
    parse_msg(def.text, def.package, def.name)
}

/// The full `ros2msg` schema of `root` (`"pkg/msg/Type"` or `"pkg/Type"`),
/// exactly as rosbag2 writes it into MCAP.
pub fn full_text(root: &str) -> Result<String, SchemaError> {
    let short = normalize(root).ok_or_else(|| SchemaError::BadName(root.to_string()))?;
    let mut seen = HashSet::new();
    let mut out = String::new();
    append(&short, &mut seen, &mut out, MAX_DEPTH)?;
    Ok(out)
}

fn append(short: &str, seen: &mut HashSet<String>, out: &mut String, depth: usize) -> Result<(), SchemaError> {
    if depth == 0 {
        return Err(SchemaError::TooDeep(short.to_string()));
    }
    let def = lookup(short).ok_or_else(|| SchemaError::Unknown(short.to_string()))?;
    out.push_str(def.text);
    for dep in parse_def(def)?.dependencies() {
        if seen.insert(dep.clone()) {
            out.push('\n');
            out.push_str(SEPARATOR);
            out.push_str("\nMSG: ");
            out.push_str(&dep);
            out.push('\n');
            append(&dep, seen, out, depth - 1)?;
        }
    }
    Ok(())
}

/// The `pkg/Type` names of the sections of a `ros2msg` schema, root first.
pub fn section_names(schema: &str, root: &str) -> Vec<String> {
    let mut names = vec![normalize(root).unwrap_or_else(|| root.to_string())];
    let mut lines = schema.lines().peekable();
    while let Some(line) = lines.next() {
        if line == SEPARATOR {
            if let Some(name) = lines.peek().and_then(|l| l.strip_prefix("MSG: ")) {
                names.push(name.to_string());
            }
        }
    }
    names
}

impl fmt::Display for ArrayKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ArrayKind::Scalar => Ok(()),
            ArrayKind::Fixed(n) => write!(f, "[{n}]"),
            ArrayKind::Unbounded => f.write_str("[]"),
            ArrayKind::Bounded(n) => write!(f, "[<={n}]"),
        }
    }
}
