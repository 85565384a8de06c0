//! Messages as `ros2 topic echo` prints them.
//!
//! `ros2 topic echo` (ros2cli) turns a message into an ordered mapping of its fields
//! (`rosidl_runtime_py.convert.message_to_ordereddict`: sequences longer than the truncation
//! length, 128 by default, keep their first 128 items and a `'...'` item; longer strings keep
//! 128 characters and gain `...`; numbers become Python `int`/`float`) and dumps it with PyYAML
//! in block style (`yaml.dump(..., allow_unicode=True, width=sys.maxsize,
//! default_flow_style=False)`), each message followed by `---`. [`Value`] is that mapping,
//! built from any of this crate's wire types through serde ([`to_value`]), and
//! [`Value::to_yaml`] writes it as PyYAML does: floats as Python's `repr` (shortest round trip,
//! exponent from 1e16 and below 1e-4, `.0` added before the exponent), strings plain unless
//! YAML would read them as something else, sequences in a mapping not indented.
//!
//! Checked against PyYAML itself on every topic of a recording (`tests/tests/topic.rs`).

use serde::ser::{self, Serialize};

/// A message (or part of one) as `ros2 topic echo` sees it.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Bool(bool),
    Int(i64),
    UInt(u64),
    /// Every float; a `float32` field is widened exactly, as Python does.
    Float(f64),
    Str(String),
    Seq(Vec<Value>),
    /// Fields in `.msg` order.
    Map(Vec<(String, Value)>),
}

/// What `ros2 topic echo` leaves out or cuts (`--truncate-length`, `--full-length`, `--no-str`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EchoOptions {
    /// Sequences and strings longer than this are cut (`None`: `--full-length`).
    pub truncate_length: Option<usize>,
    /// Strings become `<string length: <N>>` (`--no-str`).
    pub no_str: bool,
}

impl Default for EchoOptions {
    /// `ros2 topic echo`'s defaults: truncated at 128, strings shown.
    fn default() -> Self {
        EchoOptions { truncate_length: Some(128), no_str: false }
    }
}

/// Why a value could not be turned into a [`Value`].
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct ValueError(String);

impl ser::Error for ValueError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        ValueError(msg.to_string())
    }
}

/// `msg` as a [`Value`] (a map of its fields for a message), numbers as serde gives them.
pub fn to_value<T: Serialize + ?Sized>(msg: &T) -> Result<Value, ValueError> {
    msg.serialize(ValueSerializer)
}

/// `msg` as `ros2 topic echo` sees it: [`to_value`], with the `byte` and `char` fields of its
/// `.msg` definition (and of the types it nests) as the strings rclpy makes of them
/// (`DiagnosticStatus.level` 0 is `"\0"`).
pub fn message_value<M: crate::RosMessage>(msg: &M) -> Result<Value, ValueError> {
    let mut v = to_value(msg)?;
    as_rclpy(&mut v, &format!("{}/{}", M::PACKAGE, M::TYPE_NAME))?;
    Ok(v)
}

fn as_rclpy(v: &mut Value, type_name: &str) -> Result<(), ValueError> {
    use crate::schema::ArrayKind;
    let def = crate::schema::lookup(type_name).ok_or_else(|| ValueError(format!("no .msg for {type_name}")))?;
    let parsed = crate::schema::parse_def(def).map_err(|e| ValueError(e.to_string()))?;
    let Value::Map(fields) = v else { return Err(ValueError(format!("{type_name} is not a mapping"))) };
    // rclpy has no member for rosidl's placeholder of a message with no field
    let placeholder = crate::schema::Field::placeholder().name;
    if parsed.fields.is_empty() && fields.len() == 1 && fields[0].0 == placeholder {
        fields.clear();
    }
    if fields.len() != parsed.fields.len() {
        return Err(ValueError(format!("{type_name}: {} fields, its .msg has {}", fields.len(), parsed.fields.len())));
    }
    let chars = |items: &[Value]| -> String {
        items.iter().map(|i| if let Value::UInt(b) = i { char::from(*b as u8) } else { '?' }).collect()
    };
    for (field, (_, fv)) in parsed.fields.iter().zip(fields.iter_mut()) {
        match (field.type_name.as_str(), field.array, &*fv) {
            ("byte" | "char", ArrayKind::Scalar, Value::UInt(b)) => *fv = Value::Str(char::from(*b as u8).to_string()),
            // rclpy: `byte[]` is `bytes`, which echo turns into a string of its characters
            ("byte", _, Value::Seq(items)) => *fv = Value::Str(chars(items)),
            (t, ArrayKind::Scalar, _) if !field.is_primitive() => as_rclpy(fv, t)?,
            (t, _, _) if !field.is_primitive() => {
                if let Value::Seq(items) = fv {
                    for item in items {
                        as_rclpy(item, t)?;
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

impl Value {
    /// The field at `path` (`["pose", "pose", "position"]`), as `--field pose.pose.position`.
    pub fn field(&self, path: &[&str]) -> Option<&Value> {
        path.iter().try_fold(self, |v, name| match v {
            Value::Map(fields) => fields.iter().find(|(k, _)| k == name).map(|(_, v)| v),
            _ => None,
        })
    }

    /// This value cut as `ros2 topic echo` cuts it (`_convert_value`).
    pub fn truncated(&self, opts: &EchoOptions) -> Value {
        match self {
            Value::Str(s) if opts.no_str => Value::Str(format!("<string length: <{}>>", s.chars().count())),
            Value::Str(s) => match opts.truncate_length {
                Some(n) if s.chars().count() > n => Value::Str(s.chars().take(n).chain("...".chars()).collect()),
                _ => self.clone(),
            },
            Value::Seq(items) => {
                let keep = opts.truncate_length.map_or(items.len(), |n| n.min(items.len()));
                let mut out: Vec<Value> = items[..keep].iter().map(|v| v.truncated(opts)).collect();
                if keep < items.len() {
                    out.push(Value::Str("...".into()));
                }
                Value::Seq(out)
            }
            Value::Map(fields) => Value::Map(fields.iter().map(|(k, v)| (k.clone(), v.truncated(opts))).collect()),
            _ => self.clone(),
        }
    }

    /// Block-style YAML as PyYAML's `yaml.dump` writes it, ending with a newline.
    pub fn to_yaml(&self) -> String {
        let mut out = String::new();
        match self {
            Value::Map(f) if !f.is_empty() => write_map(f, 0, &mut out),
            Value::Seq(s) if !s.is_empty() => write_seq(s, 0, &mut out),
            scalar => {
                let text = scalar_or_empty(scalar);
                // PyYAML ends a document that is one plain scalar explicitly
                let open_ended = !matches!(scalar, Value::Seq(_) | Value::Map(_)) && !text.starts_with(['\'', '"']);
                out.push_str(&text);
                out.push('\n');
                if open_ended {
                    out.push_str("...\n");
                }
            }
        }
        out
    }

    /// Python's `str()` of this value, which `ros2 topic echo --field` prints for a field
    /// that is not a message.
    pub fn to_python_str(&self) -> String {
        match self {
            Value::Bool(true) => "True".into(),
            Value::Bool(false) => "False".into(),
            Value::Int(i) => i.to_string(),
            Value::UInt(u) => u.to_string(),
            Value::Float(f) => python_float_repr(*f),
            Value::Str(s) => s.clone(),
            Value::Seq(items) => {
                let inner: Vec<String> = items.iter().map(Value::python_repr).collect();
                format!("[{}]", inner.join(", "))
            }
            Value::Map(_) => self.to_yaml(),
        }
    }

    fn python_repr(&self) -> String {
        match self {
            Value::Str(s) => format!("'{}'", s.replace('\\', "\\\\").replace('\'', "\\'")),
            other => other.to_python_str(),
        }
    }

    fn is_collection(&self) -> bool {
        matches!(self, Value::Map(f) if !f.is_empty()) || matches!(self, Value::Seq(s) if !s.is_empty())
    }
}

fn indent(out: &mut String, n: usize) {
    out.extend(std::iter::repeat_n(' ', n));
}

/// A mapping whose keys start at column `col` (the first key's column is already written
/// when `col` follows a `- `).
fn write_map(fields: &[(String, Value)], col: usize, out: &mut String) {
    for (i, (k, v)) in fields.iter().enumerate() {
        if i > 0 {
            indent(out, col);
        }
        out.push_str(&plain_or_quoted(k));
        out.push(':');
        match v {
            Value::Map(f) if !f.is_empty() => {
                out.push('\n');
                indent(out, col + 2);
                write_map(f, col + 2, out);
            }
            // PyYAML does not indent a sequence that is a mapping's value
            Value::Seq(s) if !s.is_empty() => {
                out.push('\n');
                indent(out, col);
                write_seq(s, col, out);
            }
            scalar => {
                out.push(' ');
                out.push_str(&scalar_or_empty(scalar));
                out.push('\n');
            }
        }
    }
}

/// A sequence whose dashes are at column `col` (the first dash's column already written).
fn write_seq(items: &[Value], col: usize, out: &mut String) {
    for (i, v) in items.iter().enumerate() {
        if i > 0 {
            indent(out, col);
        }
        out.push_str("- ");
        match v {
            Value::Map(f) if !f.is_empty() => write_map(f, col + 2, out),
            Value::Seq(s) if !s.is_empty() => write_seq(s, col + 2, out),
            scalar => {
                out.push_str(&scalar_or_empty(scalar));
                out.push('\n');
            }
        }
    }
}

/// A scalar, or an empty collection in flow style (`[]`, `{}`).
fn scalar_or_empty(v: &Value) -> String {
    debug_assert!(!v.is_collection());
    match v {
        Value::Bool(b) => b.to_string(),
        Value::Int(i) => i.to_string(),
        Value::UInt(u) => u.to_string(),
        Value::Float(f) => yaml_float(*f),
        Value::Str(s) => plain_or_quoted(s),
        Value::Seq(_) => "[]".into(),
        Value::Map(_) => "{}".into(),
    }
}

/// Python's `repr(float)`: the shortest digits that read back to `f`, positional for
/// 1e-4 <= |f| < 1e16, else with an exponent of at least two digits (`1e-05`, `1.5e+16`).
pub fn python_float_repr(f: f64) -> String {
    if f.is_nan() {
        return "nan".into();
    }
    if f.is_infinite() {
        return if f > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if f == 0.0 {
        return if f.is_sign_negative() { "-0.0".into() } else { "0.0".into() };
    }
    // Rust's `{:e}` gives the shortest round-trip digits ("-1.2345e-7"); where two candidates of
    // that length are equally near (an exact tie), Python takes the even one, as Rust's exact
    // formatting at that length does
    let shortest = format!("{f:e}");
    let n = shortest.split('e').next().unwrap_or("").chars().filter(char::is_ascii_digit).count();
    let exact = format!("{f:.*e}", n.saturating_sub(1));
    let sci = if exact.parse::<f64>() == Ok(f) { exact } else { shortest };
    let (mantissa, exp) = sci.split_once('e').expect("{:e} has an exponent");
    let exp: i32 = exp.parse().expect("an integer exponent");
    let negative = mantissa.starts_with('-');
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let sign = if negative { "-" } else { "" };
    if (-4..16).contains(&exp) {
        let point = exp + 1; // digits before the decimal point
        let body = if point <= 0 {
            format!("0.{}{digits}", "0".repeat((-point) as usize))
        } else if point as usize >= digits.len() {
            format!("{digits}{}.0", "0".repeat(point as usize - digits.len()))
        } else {
            format!("{}.{}", &digits[..point as usize], &digits[point as usize..])
        };
        format!("{sign}{body}")
    } else {
        let m = if digits.len() == 1 { digits } else { format!("{}.{}", &digits[..1], &digits[1..]) };
        format!("{sign}{m}e{}{:02}", if exp < 0 { '-' } else { '+' }, exp.abs())
    }
}

/// PyYAML's float: Python's repr in lower case, `.0` before an exponent without a point,
/// `.nan`, `.inf`, `-.inf`.
fn yaml_float(f: f64) -> String {
    if f.is_nan() {
        return ".nan".into();
    }
    if f.is_infinite() {
        return if f > 0.0 { ".inf".into() } else { "-.inf".into() };
    }
    let r = python_float_repr(f);
    if !r.contains('.') && r.contains('e') {
        r.replacen('e', ".0e", 1)
    } else {
        r
    }
}

/// Printable for PyYAML (`allow_unicode=True`): what its emitter may write as it is.
fn printable(c: char) -> bool {
    c == '\n'
        || ('\x20'..='\x7e').contains(&c)
        || ((c == '\u{85}'
            || ('\u{a0}'..='\u{d7ff}').contains(&c)
            || ('\u{e000}'..='\u{fffd}').contains(&c)
            || c >= '\u{10000}')
            && c != '\u{feff}')
}

/// A string as PyYAML writes it in block context: plain when that reads back as the same
/// string, else single-quoted (`''` for a quote), or double-quoted with PyYAML's escapes when it
/// holds characters that are not printable. (A string with line breaks is double-quoted here,
/// where PyYAML folds it in single quotes; hopswarm's messages carry none.)
fn plain_or_quoted(s: &str) -> String {
    let special = s.chars().any(|c| !printable(c));
    let breaks = s.chars().any(|c| matches!(c, '\n' | '\u{85}' | '\u{2028}' | '\u{2029}'));
    if special || breaks {
        let mut out = String::from("\"");
        for c in s.chars() {
            let plain = ('\x20'..='\x7e').contains(&c)
                || ('\u{a0}'..='\u{d7ff}').contains(&c)
                || ('\u{e000}'..='\u{fffd}').contains(&c);
            if plain && !matches!(c, '"' | '\\' | '\u{feff}') {
                out.push(c);
                continue;
            }
            match c {
                '\0' => out.push_str("\\0"),
                '\x07' => out.push_str("\\a"),
                '\x08' => out.push_str("\\b"),
                '\t' => out.push_str("\\t"),
                '\n' => out.push_str("\\n"),
                '\x0B' => out.push_str("\\v"),
                '\x0C' => out.push_str("\\f"),
                '\r' => out.push_str("\\r"),
                '\x1B' => out.push_str("\\e"),
                '"' => out.push_str("\\\""),
                '\\' => out.push_str("\\\\"),
                '\u{85}' => out.push_str("\\N"),
                '\u{a0}' => out.push_str("\\_"),
                '\u{2028}' => out.push_str("\\L"),
                '\u{2029}' => out.push_str("\\P"),
                c if (c as u32) <= 0xff => out.push_str(&format!("\\x{:02X}", c as u32)),
                c if (c as u32) <= 0xffff => out.push_str(&format!("\\u{:04X}", c as u32)),
                c => out.push_str(&format!("\\U{:08X}", c as u32)),
            }
        }
        out.push('"');
        return out;
    }
    if plain_allowed(s) && !resolves_to_non_string(s) {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "''"))
    }
}

/// PyYAML's `analyze_scalar` for block context, printable text without line breaks.
fn plain_allowed(s: &str) -> bool {
    let chars: Vec<char> = s.chars().collect();
    let Some(&first) = chars.first() else { return false };
    if s.starts_with("---") || s.starts_with("...") {
        return false;
    }
    if first == ' ' || *chars.last().unwrap() == ' ' {
        return false;
    }
    let followed_by_space = |i: usize| chars.get(i + 1).is_none_or(|c| *c == ' ');
    if "#,[]{}&*!|>'\"%@`".contains(first) || ("?:-".contains(first) && followed_by_space(0)) {
        return false;
    }
    for (i, c) in chars.iter().enumerate().skip(1) {
        match c {
            ':' if followed_by_space(i) => return false,
            '#' if chars[i - 1] == ' ' => return false,
            _ => {}
        }
    }
    true
}

/// Would YAML's implicit resolvers (PyYAML's: bool, null, int, float, timestamp, merge,
/// value) read `s` as something other than a string?
fn resolves_to_non_string(s: &str) -> bool {
    const WORDS: &[&str] = &[
        "yes", "Yes", "YES", "no", "No", "NO", "true", "True", "TRUE", "false", "False", "FALSE", "on", "On", "ON",
        "off", "Off", "OFF", "~", "null", "Null", "NULL", "<<", "=",
    ];
    if WORDS.contains(&s) {
        return true;
    }
    let Some(first) = s.chars().next() else { return true };
    if !(first.is_ascii_digit() || "+-.".contains(first)) {
        return false;
    }
    is_yaml_int(s) || is_yaml_float(s) || is_yaml_timestamp(s)
}

fn all(s: &str, ok: impl Fn(char) -> bool) -> bool {
    !s.is_empty() && s.chars().all(ok)
}

/// `[-+]?(0b[01_]+|0[0-7_]+|(0|[1-9][0-9_]*)|0x[0-9a-fA-F_]+|[1-9][0-9_]*(:[0-5]?[0-9])+)`
fn is_yaml_int(s: &str) -> bool {
    let s = s.strip_prefix(['-', '+']).unwrap_or(s);
    if let Some(b) = s.strip_prefix("0b") {
        return all(b, |c| c == '0' || c == '1' || c == '_');
    }
    if let Some(x) = s.strip_prefix("0x") {
        return all(x, |c| c.is_ascii_hexdigit() || c == '_');
    }
    if s == "0" {
        return true;
    }
    if let Some(o) = s.strip_prefix('0') {
        return all(o, |c| ('0'..='7').contains(&c) || c == '_');
    }
    let (head, sexagesimal) = match s.split_once(':') {
        Some((h, rest)) => (h, Some(rest)),
        None => (s, None),
    };
    let head_ok = head.starts_with(|c: char| ('1'..='9').contains(&c)) && all(head, |c| c.is_ascii_digit() || c == '_');
    head_ok && sexagesimal.is_none_or(|rest| rest.split(':').all(is_base60_digit_pair))
}

fn is_base60_digit_pair(p: &str) -> bool {
    let b = p.as_bytes();
    match b.len() {
        1 => b[0].is_ascii_digit(),
        2 => (b'0'..=b'5').contains(&b[0]) && b[1].is_ascii_digit(),
        _ => false,
    }
}

/// `[0-9][0-9_]*` at the start of `s`: the rest after it, if there is at least one digit.
fn digits_underscores(s: &str, first_digit: bool) -> Option<&str> {
    let mut it = s.char_indices();
    match it.next() {
        Some((_, c)) if c.is_ascii_digit() || (!first_digit && c == '_') => {}
        _ => return None,
    }
    let end = s.find(|c: char| !(c.is_ascii_digit() || c == '_')).unwrap_or(s.len());
    Some(&s[end..])
}

/// `([eE][-+][0-9]+)?` is all of `s`.
fn optional_exponent(s: &str) -> bool {
    s.is_empty()
        || s.strip_prefix(['e', 'E'])
            .and_then(|t| t.strip_prefix(['-', '+']))
            .is_some_and(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()))
}

/// PyYAML's float resolver, exactly: `[-+]?[0-9][0-9_]*\.[0-9_]*([eE][-+][0-9]+)?`,
/// `\.[0-9][0-9_]*([eE][-+][0-9]+)?` (no sign), `[-+]?[0-9][0-9_]*(:[0-5]?[0-9])+\.[0-9_]*`,
/// `[-+]?\.(inf|Inf|INF)`, `\.(nan|NaN|NAN)`.
fn is_yaml_float(s: &str) -> bool {
    if matches!(s, ".nan" | ".NaN" | ".NAN") {
        return true;
    }
    let signed = s.strip_prefix(['-', '+']);
    let unsigned = signed.unwrap_or(s);
    if matches!(unsigned, ".inf" | ".Inf" | ".INF") {
        return true;
    }
    let frac_then_exponent = |t: &str| {
        let end = t.find(|c: char| !(c.is_ascii_digit() || c == '_')).unwrap_or(t.len());
        optional_exponent(&t[end..])
    };
    // [-+]?[0-9][0-9_]* then `.` or sexagesimal
    if let Some(rest) = digits_underscores(unsigned, true) {
        if let Some(frac) = rest.strip_prefix('.') {
            return frac_then_exponent(frac);
        }
        if rest.starts_with(':') {
            let (sexa, frac) = match rest.find('.') {
                Some(i) => (&rest[..i], &rest[i + 1..]),
                None => return false,
            };
            return sexa[1..].split(':').all(is_base60_digit_pair)
                && frac.chars().all(|c| c.is_ascii_digit() || c == '_');
        }
        return false;
    }
    // \.[0-9][0-9_]* (unsigned only)
    signed.is_none()
        && s.strip_prefix('.').and_then(|t| digits_underscores(t, true)).is_some_and(|_| {
            let t = &s[1..];
            frac_then_exponent(t)
        })
}

/// PyYAML's timestamp resolver: `YYYY-MM-DD`, or `YYYY-M(M)-D(D)` with a time
/// (`[Tt]` or blanks, `H(H):MM:SS`, an optional fraction and time zone).
fn is_yaml_timestamp(s: &str) -> bool {
    let b = s.as_bytes();
    let digits = |r: std::ops::Range<usize>| r.clone().all(|i| b.get(i).is_some_and(u8::is_ascii_digit));
    if b.len() == 10 && digits(0..4) && b[4] == b'-' && digits(5..7) && b[7] == b'-' && digits(8..10) {
        return true;
    }
    // the long form: date with 1-2 digit month and day, then a time
    if !(b.len() > 10 && digits(0..4) && b[4] == b'-') {
        return false;
    }
    let take_digits = |mut i: usize, min: usize, max: usize| -> Option<usize> {
        let start = i;
        while i < b.len() && b[i].is_ascii_digit() && i - start < max {
            i += 1;
        }
        (i - start >= min).then_some(i)
    };
    let Some(i) = take_digits(5, 1, 2) else { return false };
    if b.get(i) != Some(&b'-') {
        return false;
    }
    let Some(mut i) = take_digits(i + 1, 1, 2) else { return false };
    match b.get(i) {
        Some(b'T' | b't') => i += 1,
        Some(b' ' | b'\t') => {
            while matches!(b.get(i), Some(b' ' | b'\t')) {
                i += 1;
            }
        }
        _ => return false,
    }
    let Some(i) = take_digits(i, 1, 2) else { return false };
    if b.get(i) != Some(&b':') || !digits(i + 1..i + 3) || b.get(i + 3) != Some(&b':') || !digits(i + 4..i + 6) {
        return false;
    }
    let mut i = i + 6;
    if b.get(i) == Some(&b'.') {
        i += 1;
        while b.get(i).is_some_and(u8::is_ascii_digit) {
            i += 1;
        }
    }
    while matches!(b.get(i), Some(b' ' | b'\t')) {
        i += 1;
    }
    let tz = &s[i..];
    tz.is_empty()
        || tz == "Z"
        || tz.strip_prefix(['-', '+']).is_some_and(|z| {
            let (h, m) = z.split_once(':').unwrap_or((z, "00"));
            (1..=2).contains(&h.len())
                && h.chars().all(|c| c.is_ascii_digit())
                && m.len() == 2
                && m.chars().all(|c| c.is_ascii_digit())
        })
}

struct ValueSerializer;

struct SeqBuilder(Vec<Value>);
struct MapBuilder(Vec<(String, Value)>, Option<String>);

impl ser::Serializer for ValueSerializer {
    type Ok = Value;
    type Error = ValueError;
    type SerializeSeq = SeqBuilder;
    type SerializeTuple = SeqBuilder;
    type SerializeTupleStruct = SeqBuilder;
    type SerializeTupleVariant = SeqBuilder;
    type SerializeMap = MapBuilder;
    type SerializeStruct = MapBuilder;
    type SerializeStructVariant = MapBuilder;

    fn serialize_bool(self, v: bool) -> Result<Value, ValueError> {
        Ok(Value::Bool(v))
    }
    fn serialize_i8(self, v: i8) -> Result<Value, ValueError> {
        Ok(Value::Int(v.into()))
    }
    fn serialize_i16(self, v: i16) -> Result<Value, ValueError> {
        Ok(Value::Int(v.into()))
    }
    fn serialize_i32(self, v: i32) -> Result<Value, ValueError> {
        Ok(Value::Int(v.into()))
    }
    fn serialize_i64(self, v: i64) -> Result<Value, ValueError> {
        Ok(Value::Int(v))
    }
    fn serialize_u8(self, v: u8) -> Result<Value, ValueError> {
        Ok(Value::UInt(v.into()))
    }
    fn serialize_u16(self, v: u16) -> Result<Value, ValueError> {
        Ok(Value::UInt(v.into()))
    }
    fn serialize_u32(self, v: u32) -> Result<Value, ValueError> {
        Ok(Value::UInt(v.into()))
    }
    fn serialize_u64(self, v: u64) -> Result<Value, ValueError> {
        Ok(Value::UInt(v))
    }
    fn serialize_f32(self, v: f32) -> Result<Value, ValueError> {
        Ok(Value::Float(v.into()))
    }
    fn serialize_f64(self, v: f64) -> Result<Value, ValueError> {
        Ok(Value::Float(v))
    }
    fn serialize_char(self, v: char) -> Result<Value, ValueError> {
        Ok(Value::Str(v.to_string()))
    }
    fn serialize_str(self, v: &str) -> Result<Value, ValueError> {
        Ok(Value::Str(v.to_string()))
    }
    /// `uint8[]`: rclpy holds it as an `array.array('B')`, echoed as a list of integers.
    fn serialize_bytes(self, v: &[u8]) -> Result<Value, ValueError> {
        Ok(Value::Seq(v.iter().map(|b| Value::UInt((*b).into())).collect()))
    }
    fn serialize_none(self) -> Result<Value, ValueError> {
        Err(ValueError("ROS messages have no optional fields".into()))
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<Value, ValueError> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<Value, ValueError> {
        Ok(Value::Map(Vec::new()))
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<Value, ValueError> {
        Ok(Value::Map(Vec::new()))
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, variant: &'static str) -> Result<Value, ValueError> {
        Ok(Value::Str(variant.into()))
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, v: &T) -> Result<Value, ValueError> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<Value, ValueError> {
        Ok(Value::Map(vec![(variant.into(), v.serialize(ValueSerializer)?)]))
    }
    fn serialize_seq(self, len: Option<usize>) -> Result<SeqBuilder, ValueError> {
        Ok(SeqBuilder(Vec::with_capacity(len.unwrap_or(0))))
    }
    fn serialize_tuple(self, len: usize) -> Result<SeqBuilder, ValueError> {
        Ok(SeqBuilder(Vec::with_capacity(len)))
    }
    fn serialize_tuple_struct(self, _: &'static str, len: usize) -> Result<SeqBuilder, ValueError> {
        Ok(SeqBuilder(Vec::with_capacity(len)))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        len: usize,
    ) -> Result<SeqBuilder, ValueError> {
        Ok(SeqBuilder(Vec::with_capacity(len)))
    }
    fn serialize_map(self, len: Option<usize>) -> Result<MapBuilder, ValueError> {
        Ok(MapBuilder(Vec::with_capacity(len.unwrap_or(0)), None))
    }
    fn serialize_struct(self, _: &'static str, len: usize) -> Result<MapBuilder, ValueError> {
        Ok(MapBuilder(Vec::with_capacity(len), None))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        len: usize,
    ) -> Result<MapBuilder, ValueError> {
        Ok(MapBuilder(Vec::with_capacity(len), None))
    }
}

impl ser::SerializeSeq for SeqBuilder {
    type Ok = Value;
    type Error = ValueError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), ValueError> {
        self.0.push(v.serialize(ValueSerializer)?);
        Ok(())
    }
    fn end(self) -> Result<Value, ValueError> {
        Ok(Value::Seq(self.0))
    }
}

/// The tuple serializers build a sequence, as a `Vec` or a fixed array does.
macro_rules! as_sequence {
    ($($trait:ident :: $method:ident),*) => {$(
        impl ser::$trait for SeqBuilder {
            type Ok = Value;
            type Error = ValueError;
            fn $method<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), ValueError> {
                ser::SerializeSeq::serialize_element(self, v)
            }
            fn end(self) -> Result<Value, ValueError> {
                Ok(Value::Seq(self.0))
            }
        }
    )*};
}

as_sequence!(
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

impl ser::SerializeMap for MapBuilder {
    type Ok = Value;
    type Error = ValueError;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, k: &T) -> Result<(), ValueError> {
        self.1 = Some(match k.serialize(ValueSerializer)? {
            Value::Str(s) => s,
            other => other.to_python_str(),
        });
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), ValueError> {
        let key = self.1.take().ok_or_else(|| ValueError("a map value without a key".into()))?;
        self.0.push((key, v.serialize(ValueSerializer)?));
        Ok(())
    }
    fn end(self) -> Result<Value, ValueError> {
        Ok(Value::Map(self.0))
    }
}

impl ser::SerializeStruct for MapBuilder {
    type Ok = Value;
    type Error = ValueError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, v: &T) -> Result<(), ValueError> {
        self.0.push((key.to_string(), v.serialize(ValueSerializer)?));
        Ok(())
    }
    fn end(self) -> Result<Value, ValueError> {
        Ok(Value::Map(self.0))
    }
}

impl ser::SerializeStructVariant for MapBuilder {
    type Ok = Value;
    type Error = ValueError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, v: &T) -> Result<(), ValueError> {
        ser::SerializeStruct::serialize_field(self, key, v)
    }
    fn end(self) -> Result<Value, ValueError> {
        Ok(Value::Map(self.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_print_as_python_repr_through_pyyaml() {
        // Python 3: repr(x) and yaml.dump(x) for each
        let cases: &[(f64, &str, &str)] = &[
            (0.0, "0.0", "0.0"),
            (-0.0, "-0.0", "-0.0"),
            (1.0, "1.0", "1.0"),
            (0.1, "0.1", "0.1"),
            (1e-4, "0.0001", "0.0001"),
            (1e-5, "1e-05", "1.0e-05"),
            (1.5e-7, "1.5e-07", "1.5e-07"),
            (123456789.125, "123456789.125", "123456789.125"),
            (1e16, "1e+16", "1.0e+16"),
            (9999999999999998.0, "9999999999999998.0", "9999999999999998.0"),
            (2.5e300, "2.5e+300", "2.5e+300"),
            (-3.25, "-3.25", "-3.25"),
            (f64::from(0.1f32), "0.10000000149011612", "0.10000000149011612"),
            (100.0, "100.0", "100.0"),
        ];
        for (x, repr, yaml) in cases {
            assert_eq!(python_float_repr(*x), *repr, "repr({x})");
            assert_eq!(yaml_float(*x), *yaml, "yaml({x})");
        }
        assert_eq!(yaml_float(f64::NAN), ".nan");
        assert_eq!(yaml_float(f64::NEG_INFINITY), "-.inf");
    }

    #[test]
    fn strings_are_quoted_where_yaml_would_read_something_else() {
        for plain in ["map", "lander_003/base_link", "a b", "x:y", "3 landers", "-x", "é"] {
            assert_eq!(plain_or_quoted(plain), plain, "{plain}");
        }
        for (s, quoted) in [
            ("", "''"),
            ("true", "'true'"),
            ("No", "'No'"),
            ("null", "'null'"),
            ("0", "'0'"),
            ("12", "'12'"),
            ("3.5", "'3.5'"),
            ("1e5", "1e5"), // PyYAML's float needs a point
            ("1.0e+5", "'1.0e+5'"),
            ("-7", "'-7'"),
            ("0x1f", "'0x1f'"),
            ("1:30", "'1:30'"),
            ("2026-12-20", "'2026-12-20'"),
            ("a: b", "'a: b'"),
            ("x #y", "'x #y'"),
            ("#x", "'#x'"),
            ("- x", "'- x'"),
            (" x", "' x'"),
            ("it's: ok", "'it''s: ok'"),
            ("...", "'...'"),
            ("*", "'*'"),
        ] {
            assert_eq!(plain_or_quoted(s), quoted, "{s:?}");
        }
        // PyYAML: yaml.dump('\x00') and yaml.dump('\x02')
        assert_eq!(plain_or_quoted("\0"), "\"\\0\"");
        assert_eq!(plain_or_quoted("\u{2}"), "\"\\x02\"");
    }

    #[test]
    fn a_diagnostic_level_is_the_one_character_string_rclpy_makes_of_a_byte() {
        use crate::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus};
        let a =
            DiagnosticArray { status: vec![DiagnosticStatus { level: 2, ..Default::default() }], ..Default::default() };
        let v = message_value(&a).unwrap();
        assert_eq!(
            v.field(&["status"]).and_then(|s| if let Value::Seq(s) = s { s[0].field(&["level"]) } else { None }),
            Some(&Value::Str("\u{2}".into()))
        );
        assert!(v.to_yaml().contains("- level: \"\\x02\"\n"), "{}", v.to_yaml());
    }

    #[derive(serde::Serialize)]
    struct Inner {
        x: f64,
        label: String,
    }
    #[derive(serde::Serialize)]
    struct Outer {
        header: Inner,
        values: Vec<u32>,
        items: Vec<Inner>,
        empty: Vec<f64>,
        flag: bool,
    }

    #[test]
    fn block_style_as_pyyaml_dumps_an_ordered_mapping() {
        let m = Outer {
            header: Inner { x: 1.0, label: "map".into() },
            values: vec![1, 2],
            items: vec![Inner { x: 0.5, label: "".into() }, Inner { x: -2.0, label: "true".into() }],
            empty: vec![],
            flag: false,
        };
        let v = to_value(&m).unwrap();
        // yaml.dump(OrderedDict(...), default_flow_style=False) with ros2's representer
        let want = "header:\n  x: 1.0\n  label: map\nvalues:\n- 1\n- 2\nitems:\n- x: 0.5\n  label: ''\n- x: -2.0\n  \
                    label: 'true'\nempty: []\nflag: false\n";
        assert_eq!(v.to_yaml(), want);
        assert_eq!(v.field(&["header", "x"]), Some(&Value::Float(1.0)));
        assert_eq!(v.field(&["header", "nope"]), None);
        assert_eq!(v.field(&["values"]).unwrap().to_python_str(), "[1, 2]");
        assert_eq!(Value::Bool(true).to_python_str(), "True");
    }

    #[test]
    fn long_sequences_and_strings_are_cut_at_the_truncation_length() {
        let v = Value::Map(vec![
            ("data".into(), Value::Seq((0..5).map(Value::UInt).collect())),
            ("text".into(), Value::Str("abcdef".into())),
        ]);
        let cut = v.truncated(&EchoOptions { truncate_length: Some(3), no_str: false });
        assert_eq!(cut.to_yaml(), "data:\n- 0\n- 1\n- 2\n- '...'\ntext: abc...\n");
        let hidden = v.truncated(&EchoOptions { truncate_length: None, no_str: true });
        assert_eq!(hidden.field(&["text"]), Some(&Value::Str("<string length: <6>>".into())));
        assert_eq!(hidden.field(&["data"]).map(|d| matches!(d, Value::Seq(s) if s.len() == 5)), Some(true));
    }

    #[test]
    fn every_sample_message_becomes_a_mapping_of_its_msg_fields() {
        struct Check;
        impl crate::samples::SampleVisitor for Check {
            fn visit<M: crate::RosMessage>(&mut self, sample: &M) {
                let v = message_value(sample).unwrap_or_else(|e| panic!("{}: {e}", M::ROS_NAME));
                let Value::Map(fields) = v else { panic!("{}: not a mapping", M::ROS_NAME) };
                let def = crate::schema::lookup(M::ROS_NAME).unwrap();
                let declared: Vec<String> =
                    crate::schema::parse_def(def).unwrap().fields.into_iter().map(|f| f.name).collect();
                let names: Vec<String> = fields.iter().map(|(k, _)| k.clone()).collect();
                assert_eq!(names, declared, "{}", M::ROS_NAME);
            }
        }
        crate::samples::visit_samples(&mut Check);
    }
}
