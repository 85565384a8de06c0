//! Serialized payloads: RTPS encapsulation header + plain CDR body.

use byteorder::{BigEndian, LittleEndian};

use crate::RosMessage;

/// Encapsulation header for plain CDR, little-endian (what [`encode`] writes).
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];
/// Encapsulation header for plain CDR, big-endian ([`decode`] accepts it).
pub const CDR_BE_HEADER: [u8; 4] = [0x00, 0x00, 0x00, 0x00];

/// CDR has no trailing data; senders may pad the payload to a multiple of 4.
const MAX_TRAILING_PADDING: usize = 3;

/// Why a payload could not be decoded.
#[derive(Debug, thiserror::Error)]
pub enum DecodeError {
    /// Fewer than 4 bytes: no room for the encapsulation header.
    #[error("payload of {0} bytes is too short for the 4-byte encapsulation header")]
    TooShort(usize),
    /// The representation identifier is not plain CDR (LE or BE).
    #[error("unsupported representation identifier {0:02x?} (want plain CDR 00 01 or 00 00)")]
    UnsupportedEncoding([u8; 2]),
    /// The CDR body does not match the message type.
    #[error("invalid CDR body for {type_name}: {source}")]
    Cdr {
        /// `pkg/msg/Type` of the requested message.
        type_name: &'static str,
        /// The CDR deserializer's error.
        #[source]
        source: cdr_encoding::Error,
    },
    /// More bytes follow the message than alignment padding explains.
    #[error("{trailing} unexpected bytes after a {type_name} message")]
    TrailingBytes {
        /// `pkg/msg/Type` of the requested message.
        type_name: &'static str,
        /// Number of bytes left over.
        trailing: usize,
    },
}

/// Serializes `m` as RustDDS puts it on the wire: `00 01 00 00` followed by
/// the little-endian CDR body.
pub fn encode<M: RosMessage>(m: &M) -> Vec<u8> {
    let mut out = Vec::with_capacity(64);
    encode_into(m, &mut out);
    out
}

/// Like [`encode`], appending to `out` (which it does not clear).
pub fn encode_into<M: RosMessage>(m: &M, out: &mut Vec<u8>) {
    let start = out.len();
    out.extend_from_slice(&CDR_LE_HEADER);
    // Alignment in CDR is relative to the start of the body, so serialize the
    // body on its own and append it.
    let body = cdr_encoding::to_vec::<M, LittleEndian>(m)
        // Writing into a Vec cannot fail, and every sequence has a known length.
        .unwrap_or_else(|e| panic!("CDR serialization of {} failed: {e}", M::ROS_NAME));
    out.extend_from_slice(&body);
    debug_assert!(out.len() >= start + 4);
}

/// Decodes a serialized payload (encapsulation header + CDR body) as `M`.
///
/// Accepts little- and big-endian plain CDR and up to 3 bytes of trailing
/// padding; never panics on malformed input.
pub fn decode<M: RosMessage>(bytes: &[u8]) -> Result<M, DecodeError> {
    if bytes.len() < 4 {
        return Err(DecodeError::TooShort(bytes.len()));
    }
    let body = &bytes[4..];
    let result = match [bytes[0], bytes[1]] {
        [0x00, 0x01] => cdr_encoding::from_bytes::<M, LittleEndian>(body),
        [0x00, 0x00] => cdr_encoding::from_bytes::<M, BigEndian>(body),
        other => return Err(DecodeError::UnsupportedEncoding(other)),
    };
    let (msg, consumed) = result.map_err(|source| DecodeError::Cdr { type_name: M::ROS_NAME, source })?;
    let trailing = body.len().saturating_sub(consumed);
    if trailing > MAX_TRAILING_PADDING {
        return Err(DecodeError::TrailingBytes { type_name: M::ROS_NAME, trailing });
    }
    Ok(msg)
}
