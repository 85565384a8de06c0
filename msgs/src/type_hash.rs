//! ROS 2 type hashes (`RIHS01_<sha256>`, REP-2011 "Evolving Message Types", ROS 2 Iron and
//! later), computed from the `.msg` texts compiled into this crate.
//!
//! The hash is the SHA-256 of the type's description, as `rosidl_generator_type_description`
//! (ros2/rosidl, branch `jazzy`, `calculate_type_hash`) writes it: a JSON object
//! `{"type_description": T, "referenced_type_descriptions": [R...]}` with each description
//! `{"type_name": "pkg/msg/Type", "fields": [{"name", "type": {"type_id", "capacity",
//! "string_capacity", "nested_type_name"}}]}`, the referenced types every type reachable from
//! the root, sorted by name, serialised by Python's `json.dumps` with separators `", "` and
//! `": "` and no other whitespace. Default values and constants are not part of the hash. The
//! field type ids are `type_description_interfaces/msg/FieldType`'s.
//!
//! The hash goes where rmw puts it: the `USER_DATA` QoS of every DDS endpoint as
//! `typehash=RIHS01_...;` ([`user_data`], `rmw_dds_common::encode_type_hash_for_user_data_qos`)
//! and the `topic_type_hash` metadata of every MCAP channel rosbag2 writes.

use crate::schema::{lookup, normalize_name, parse_def, ArrayKind, Field, SchemaError};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::sync::Mutex;

/// The prefix of a version-1 ROS interface hash string.
pub const RIHS01_PREFIX: &str = "RIHS01_";

/// `type_description_interfaces/msg/FieldType` ids of the `.msg` primitives (`char` is
/// `uint8` and `byte` is `octet` once rosidl has turned the `.msg` into IDL).
fn primitive_id(name: &str) -> Option<u8> {
    Some(match name {
        "int8" => 2,
        "uint8" | "char" => 3,
        "int16" => 4,
        "uint16" => 5,
        "int32" => 6,
        "uint32" => 7,
        "int64" => 8,
        "uint64" => 9,
        "float32" => 10,
        "float64" => 11,
        "bool" => 15,
        "byte" => 16,
        "string" => 17,
        "wstring" => 18,
        _ => return None,
    })
}

/// `FIELD_TYPE_NESTED_TYPE`.
const NESTED: u8 = 1;
/// `FIELD_TYPE_BOUNDED_STRING` and `FIELD_TYPE_BOUNDED_WSTRING`.
const BOUNDED_STRING: u8 = 21;
const BOUNDED_WSTRING: u8 = 22;

/// The JSON of one field's `FieldType`.
fn field_json(f: &Field) -> String {
    let base = if f.is_primitive() {
        match (f.type_name.as_str(), f.string_capacity) {
            ("string", n) if n > 0 => BOUNDED_STRING,
            ("wstring", n) if n > 0 => BOUNDED_WSTRING,
            (t, _) => primitive_id(t).unwrap_or(0),
        }
    } else {
        NESTED
    };
    let (offset, capacity) = match f.array {
        ArrayKind::Scalar => (0, 0),
        ArrayKind::Fixed(n) => (48, n),
        ArrayKind::Bounded(n) => (96, n),
        ArrayKind::Unbounded => (144, 0),
    };
    let nested = if f.is_primitive() { String::new() } else { ros_name(&f.type_name) };
    format!(
        "{{\"name\": \"{}\", \"type\": {{\"type_id\": {}, \"capacity\": {capacity}, \"string_capacity\": {}, \
         \"nested_type_name\": \"{nested}\"}}}}",
        f.name,
        u16::from(base) + offset,
        f.string_capacity
    )
}

/// `"pkg/Type"` to `"pkg/msg/Type"` (`"pkg/srv/Type"` for a service's request or response).
fn ros_name(short: &str) -> String {
    match lookup(short) {
        Some(def) => def.ros_name(),
        None => match short.split_once('/') {
            Some((pkg, ty)) => format!("{pkg}/msg/{ty}"),
            None => short.to_string(),
        },
    }
}

/// The JSON of one `IndividualTypeDescription` (an empty message has rosidl's placeholder
/// member), and the nested types it names.
fn individual(short: &str) -> Result<(String, Vec<String>), SchemaError> {
    let def = lookup(short).ok_or_else(|| SchemaError::Unknown(short.to_string()))?;
    let mut fields = parse_def(def)?.fields;
    if fields.is_empty() {
        fields.push(Field::placeholder());
    }
    let nested = fields.iter().filter(|f| !f.is_primitive()).map(|f| f.type_name.clone()).collect();
    let list: Vec<String> = fields.iter().map(field_json).collect();
    Ok((format!("{{\"type_name\": \"{}\", \"fields\": [{}]}}", ros_name(short), list.join(", ")), nested))
}

/// The hashed representation of `root`'s type description (`"pkg/msg/Type"` or `"pkg/Type"`):
/// the exact bytes whose SHA-256 is the type hash.
pub fn hashable_description(root: &str) -> Result<String, SchemaError> {
    let short = normalize_name(root).ok_or_else(|| SchemaError::BadName(root.to_string()))?;
    let (root_json, mut queue) = individual(&short)?;
    // every type reachable from the root, keyed (so sorted) by its full name
    let mut referenced: BTreeMap<String, String> = BTreeMap::new();
    while let Some(t) = queue.pop() {
        let key = ros_name(&t);
        if referenced.contains_key(&key) {
            continue;
        }
        if referenced.len() > 1000 {
            return Err(SchemaError::TooDeep(short));
        }
        let (json, more) = individual(&t)?;
        referenced.insert(key, json);
        queue.extend(more);
    }
    let refs: Vec<&str> = referenced.values().map(String::as_str).collect();
    Ok(format!("{{\"type_description\": {root_json}, \"referenced_type_descriptions\": [{}]}}", refs.join(", ")))
}

/// The type hash of `root`, `"RIHS01_"` and 64 lower-case hex digits; computed once per type
/// and process (every endpoint and recording channel of a type asks for it).
pub fn type_hash(root: &str) -> Result<String, SchemaError> {
    static CACHE: Mutex<BTreeMap<String, String>> = Mutex::new(BTreeMap::new());
    if let Some(h) = CACHE.lock().unwrap_or_else(|p| p.into_inner()).get(root) {
        return Ok(h.clone());
    }
    let h = compute(root)?;
    CACHE.lock().unwrap_or_else(|p| p.into_inner()).insert(root.to_string(), h.clone());
    Ok(h)
}

fn compute(root: &str) -> Result<String, SchemaError> {
    let digest = Sha256::digest(hashable_description(root)?.as_bytes());
    let mut out = String::with_capacity(RIHS01_PREFIX.len() + 64);
    out.push_str(RIHS01_PREFIX);
    for b in digest {
        let _ = write!(out, "{b:02x}");
    }
    Ok(out)
}
