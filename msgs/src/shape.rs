//! Test helper: the flattened field shape of a value (via a recording serde
//! serializer) and of a `.msg` definition, to check they agree field by field.

use std::fmt;

use serde::ser::{self, Impossible, Serialize};

use crate::schema::{self, ArrayKind};

/// `(path, primitive type)` pairs, e.g. `("header.stamp.sec", "int32")`.
pub type Shape = Vec<(String, String)>;

/// The shape of the serialized value; sequences contribute their first element.
pub fn of_value<T: Serialize>(value: &T) -> Result<Shape, ShapeError> {
    let mut out = Vec::new();
    value.serialize(Recorder { out: &mut out, path: String::new() })?;
    Ok(out)
}

/// The shape the `.msg` definition `name` (`pkg/Type`) describes.
pub fn of_msg(name: &str) -> Result<Shape, String> {
    let mut out = Vec::new();
    expand(name, "", &mut out, 0)?;
    Ok(out)
}

fn expand(name: &str, prefix: &str, out: &mut Shape, depth: usize) -> Result<(), String> {
    if depth > 20 {
        return Err(format!("{name} nests too deeply"));
    }
    let def = schema::lookup(name).ok_or_else(|| format!("unknown type {name}"))?;
    let mut parsed = schema::parse_def(def).map_err(|e| e.to_string())?;
    if parsed.fields.is_empty() {
        parsed.fields.push(schema::Field::placeholder());
    }
    for field in parsed.fields {
        let suffix = match field.array {
            ArrayKind::Scalar => String::new(),
            ArrayKind::Fixed(n) => format!("[{n}]"),
            ArrayKind::Unbounded | ArrayKind::Bounded(_) => "[]".to_string(),
        };
        let path = format!("{prefix}{}{suffix}", field.name);
        if field.is_primitive() {
            let prim = match field.type_name.as_str() {
                "byte" | "char" => "uint8",
                "wstring" => "string",
                other => other,
            };
            out.push((path, prim.to_string()));
        } else {
            expand(&field.type_name, &format!("{path}."), out, depth + 1)?;
        }
    }
    Ok(())
}

#[derive(Debug)]
pub struct ShapeError(String);

impl fmt::Display for ShapeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ShapeError {}

impl ser::Error for ShapeError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Self(msg.to_string())
    }
}

struct Recorder<'a> {
    out: &'a mut Shape,
    path: String,
}

impl Recorder<'_> {
    fn leaf(self, prim: &str) -> Result<(), ShapeError> {
        self.out.push((self.path, prim.to_string()));
        Ok(())
    }

    fn unsupported(&self, what: &str) -> ShapeError {
        ShapeError(format!("{}: {what} has no ROS equivalent", self.path))
    }
}

struct Compound<'a> {
    out: &'a mut Shape,
    /// Path of elements (sequences) or prefix of fields (structs).
    path: String,
    done: bool,
}

impl<'a> ser::Serializer for Recorder<'a> {
    type Ok = ();
    type Error = ShapeError;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Impossible<(), ShapeError>;
    type SerializeTupleVariant = Impossible<(), ShapeError>;
    type SerializeMap = Impossible<(), ShapeError>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Impossible<(), ShapeError>;

    fn serialize_bool(self, _: bool) -> Result<(), ShapeError> {
        self.leaf("bool")
    }
    fn serialize_i8(self, _: i8) -> Result<(), ShapeError> {
        self.leaf("int8")
    }
    fn serialize_i16(self, _: i16) -> Result<(), ShapeError> {
        self.leaf("int16")
    }
    fn serialize_i32(self, _: i32) -> Result<(), ShapeError> {
        self.leaf("int32")
    }
    fn serialize_i64(self, _: i64) -> Result<(), ShapeError> {
        self.leaf("int64")
    }
    fn serialize_u8(self, _: u8) -> Result<(), ShapeError> {
        self.leaf("uint8")
    }
    fn serialize_u16(self, _: u16) -> Result<(), ShapeError> {
        self.leaf("uint16")
    }
    fn serialize_u32(self, _: u32) -> Result<(), ShapeError> {
        self.leaf("uint32")
    }
    fn serialize_u64(self, _: u64) -> Result<(), ShapeError> {
        self.leaf("uint64")
    }
    fn serialize_f32(self, _: f32) -> Result<(), ShapeError> {
        self.leaf("float32")
    }
    fn serialize_f64(self, _: f64) -> Result<(), ShapeError> {
        self.leaf("float64")
    }
    fn serialize_char(self, _: char) -> Result<(), ShapeError> {
        Err(self.unsupported("char"))
    }
    fn serialize_str(self, _: &str) -> Result<(), ShapeError> {
        self.leaf("string")
    }
    fn serialize_bytes(mut self, _: &[u8]) -> Result<(), ShapeError> {
        self.path.push_str("[]");
        self.leaf("uint8")
    }
    fn serialize_none(self) -> Result<(), ShapeError> {
        Err(self.unsupported("Option"))
    }
    fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> Result<(), ShapeError> {
        Err(self.unsupported("Option"))
    }
    fn serialize_unit(self) -> Result<(), ShapeError> {
        Err(self.unsupported("unit"))
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), ShapeError> {
        Err(self.unsupported("unit struct"))
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), ShapeError> {
        Err(self.unsupported("enum"))
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(self, _: &'static str, value: &T) -> Result<(), ShapeError> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<(), ShapeError> {
        Err(self.unsupported("enum"))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, ShapeError> {
        Ok(Compound { path: format!("{}[]", self.path), out: self.out, done: false })
    }
    fn serialize_tuple(self, len: usize) -> Result<Compound<'a>, ShapeError> {
        Ok(Compound { path: format!("{}[{len}]", self.path), out: self.out, done: false })
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeTupleStruct, ShapeError> {
        Err(self.unsupported("tuple struct"))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, ShapeError> {
        Err(self.unsupported("enum"))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, ShapeError> {
        Err(self.unsupported("map"))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, ShapeError> {
        let path = if self.path.is_empty() { String::new() } else { format!("{}.", self.path) };
        Ok(Compound { out: self.out, path, done: false })
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, ShapeError> {
        Err(self.unsupported("enum"))
    }
}

impl Compound<'_> {
    fn element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), ShapeError> {
        if self.done {
            return Ok(());
        }
        self.done = true;
        value.serialize(Recorder { out: &mut *self.out, path: self.path.clone() })
    }
}

impl ser::SerializeSeq for Compound<'_> {
    type Ok = ();
    type Error = ShapeError;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), ShapeError> {
        self.element(value)
    }
    fn end(self) -> Result<(), ShapeError> {
        Ok(())
    }
}

impl ser::SerializeTuple for Compound<'_> {
    type Ok = ();
    type Error = ShapeError;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), ShapeError> {
        self.element(value)
    }
    fn end(self) -> Result<(), ShapeError> {
        Ok(())
    }
}

impl ser::SerializeStruct for Compound<'_> {
    type Ok = ();
    type Error = ShapeError;
    fn serialize_field<T: ?Sized + Serialize>(&mut self, key: &'static str, value: &T) -> Result<(), ShapeError> {
        value.serialize(Recorder { out: &mut *self.out, path: format!("{}{key}", self.path) })
    }
    fn end(self) -> Result<(), ShapeError> {
        Ok(())
    }
}
