//! Typed errors of the link.

use std::io;

/// A payload that does not decode into the message its type byte names.
///
/// The robot answers such a frame with SEND_AGAIN; it is never a panic.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PayloadError {
    /// The payload ended before the message was complete.
    #[error("payload truncated: needed {needed} bytes, had {had}")]
    Truncated {
        /// Bytes the message needs.
        needed: usize,
        /// Bytes there were.
        had: usize,
    },
    /// Bytes were left over after the message.
    #[error("{0} unexpected bytes after the message")]
    Trailing(usize),
    /// The type byte is not a known message type.
    #[error("unknown message type 0x{0:02X}")]
    UnknownType(u8),
    /// The type is known but not valid in this protocol version.
    #[error("message type 0x{0:02X} does not exist in this protocol version")]
    WrongVersion(u8),
    /// A map object has a type other than POLY (1) or CIRCLE (2).
    #[error("map object {index}: unknown object type {kind}")]
    ObjectKind {
        /// Index of the object in the map.
        index: usize,
        /// The type found.
        kind: u16,
    },
    /// A field holds a value outside its range.
    #[error("field `{field}` out of range: {value}")]
    Range {
        /// Field name.
        field: &'static str,
        /// Value found.
        value: i64,
    },
    /// A text field is not UTF-8.
    #[error("reason text is not UTF-8")]
    Utf8,
}

/// A message that cannot be put on the wire.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EncodeError {
    /// The encoded payload is longer than the protocol allows.
    #[error("payload of {len} bytes exceeds the limit of {max} bytes")]
    TooLong {
        /// Encoded length.
        len: usize,
        /// Limit.
        max: usize,
    },
    /// A count does not fit its 16-bit field.
    #[error("{what} count {count} does not fit the wire format")]
    Count {
        /// What is counted.
        what: &'static str,
        /// The count.
        count: usize,
    },
    /// The message does not exist in this protocol version.
    #[error("message type 0x{0:02X} does not exist in this protocol version")]
    WrongVersion(u8),
    /// More items than the thesis's robot has room for (v1).
    #[error("{count} {what}s exceed the thesis robot's {max} (protocol v1; v2 has no such limit)")]
    Limit {
        /// What is counted.
        what: &'static str,
        /// The count.
        count: usize,
        /// The limit (e.g. `MAXPATHLEN` = 200).
        max: usize,
    },
    /// A negative coordinate, which v1's unsigned decimetres cannot carry.
    #[error("{what} {index} has a negative coordinate ({x}, {y}) dm: protocol v1 carries unsigned decimetres")]
    Negative {
        /// What holds the coordinate.
        what: &'static str,
        /// Its index.
        index: usize,
        /// East, decimetres.
        x: i16,
        /// North, decimetres.
        y: i16,
    },
}

/// Failure of a request over the link.
#[derive(Debug, thiserror::Error)]
pub enum LinkError {
    /// The transport failed (socket closed, serial port gone, ...).
    #[error("transport: {0}")]
    Io(#[from] io::Error),
    /// The message could not be encoded.
    #[error("encode: {0}")]
    Encode(#[from] EncodeError),
    /// No acceptable reply after every retry.
    #[error("no reply to {what} after {attempts} attempts")]
    NoReply {
        /// The request type.
        what: &'static str,
        /// Attempts made.
        attempts: u32,
    },
    /// The robot refused the request (validation failed); it did not act on it.
    #[error("robot refused {what}: {reason}")]
    Refused {
        /// The request type.
        what: &'static str,
        /// The robot's reason.
        reason: String,
    },
    /// The robot replied with a message that does not answer the request.
    #[error("unexpected reply {got} to {what}")]
    UnexpectedReply {
        /// The request type.
        what: &'static str,
        /// The reply type.
        got: &'static str,
    },
}
