//! The ECU's wire protocol: fixed-size little-endian binary frames with a session, a sequence
//! number, an optional HMAC-SHA-256 tag ([`crate::auth`]) and a CRC-32.
//!
//! The same framing carries sensor frames (vehicle/simulator → ECU) and command frames
//! (ECU → vehicle/simulator), over UDP (one frame per datagram) or a byte stream (stdin/stdout:
//! frames back to back, self-delimited by their `length` field). Encoding and decoding work on
//! caller-owned byte slices and never allocate. The full specification, with the sequence window
//! and the restart rule, is `docs/physics.md` §11.
//!
//! Values are `f64`: the simulator integrates in `f64`, and lock-step hardware-in-the-loop must
//! hand the controller the very bits the in-process closed loop would (an `f32` wire format
//! would round them, and the currents would differ from the in-process run).
//!
//! ## Header (both types, 24 bytes)
//!
//! | offset | size | type | field |
//! |---:|---:|---|---|
//! | 0 | 4 | `[u8; 4]` | magic `b"MRTE"` ([`MAGIC`]) |
//! | 4 | 1 | `u8` | protocol version, [`VERSION`] = 3 |
//! | 5 | 1 | `u8` | message type: 1 sensor frame, 2 command frame ([`MessageType`]) |
//! | 6 | 2 | `u16` | frame length in bytes including tag and CRC (240 or 136) |
//! | 8 | 4 | `u32` | session of the sender: chosen anew at each start (random or a boot counter) |
//! | 12 | 4 | `u32` | sequence number of the sender within its session, +1 per frame, wrapping |
//! | 16 | 8 | `u64` | timestamp of the sender, ns (simulation time or the sender's clock) |
//!
//! ## Trailer (both types, 20 bytes)
//!
//! | offset | size | type | field |
//! |---:|---:|---|---|
//! | len − 20 | 16 | `[u8; 16]` | tag: HMAC-SHA-256(key, bytes 0..len − 20), first 16 bytes; zeros without a key |
//! | len − 4 | 4 | `u32` | CRC-32 (ISO-HDLC, as zlib/Ethernet) of bytes 0..len − 4 (tag included) |
//!
//! ## Sensor frame (type 1, [`SENSOR_FRAME_LEN`] = 240 bytes)
//!
//! | offset | size | type | field |
//! |---:|---:|---|---|
//! | 0 | 24 | | header |
//! | 24 | 4 | `u32` | validity mask: bit `8·d + s` set ⇔ signal `s` of damper `d` is present |
//! | 28 + 48·d | 8 | `f64` | damper `d`: LVDT displacement `x`, m (s = 0) |
//! | 36 + 48·d | 8 | `f64` | damper `d`: strain-gauge force `f`, N (s = 1) |
//! | 44 + 48·d | 8 | `f64` | damper `d`: car-body lateral velocity at the damper `ẋ_s`, m/s (s = 2) |
//! | 52 + 48·d | 8 | `f64` | damper `d`: car-body lateral acceleration at the damper `ẍ_s`, m/s² (s = 3) |
//! | 60 + 48·d | 8 | `f64` | damper `d`: bogie lateral velocity at the damper `ẋ_u`, m/s (s = 4) |
//! | 68 + 48·d | 8 | `f64` | damper `d`: bogie lateral acceleration at the damper `ẍ_u`, m/s² (s = 5) |
//! | 220 | 20 | | trailer (tag, CRC) |
//!
//! Dampers `d` = 0 ll, 1 lr, 2 tl, 3 tr (leading/trailing truck, left/right), as
//! [`controller::LEADING_LEFT`] …; sign conventions as [`controller::DamperSignals`]. An absent
//! signal (mask bit clear) is sent as 0.0 and decodes to `None`.
//!
//! ## Command frame (type 2, [`COMMAND_FRAME_LEN`] = 136 bytes)
//!
//! | offset | size | type | field |
//! |---:|---:|---|---|
//! | 0 | 24 | | header (the ECU's own session, sequence number and clock) |
//! | 24 | 4 | `u32` | session of the last sensor frame accepted (echo) |
//! | 28 | 4 | `u32` | sequence number of the last sensor frame accepted (echo) |
//! | 32 | 4 | `u32` | link status bits ([`LinkStatus`]) |
//! | 36 + 20·d | 8 | `f64` | damper `d`: commanded coil current, A (finite, in `[0, i_max]`) |
//! | 44 + 20·d | 8 | `f64` | damper `d`: the law's desired force, N (NaN on the safe current) |
//! | 52 + 20·d | 1 | `u8` | damper `d`: mode ([`OutputMode`]) |
//! | 53 + 20·d | 1 | `u8` | damper `d`: bit 0 clipped to passive-off |
//! | 54 + 20·d | 2 | `u16` | damper `d`: fault bits, bit `s` = signal `s` invalid, bit 6 = bad `dt` |
//! | 116 | 20 | | trailer (tag, CRC) |
//!
//! ## Use from a HIL client (the vehicle simulator)
//!
//! ```
//! use controller::DamperSignals;
//! use ecu_core::auth::Authenticator;
//! use ecu_core::protocol::{COMMAND_FRAME_LEN, CommandFrame, LinkStatus, SENSOR_FRAME_LEN, SensorFrame};
//!
//! let auth = Authenticator::from_hex("000102030405060708090a0b0c0d0e0f").unwrap();
//! let session = 0x5EED_0001; // new at every start of the simulator
//! // Simulator side: one frame per control step, sequence = step index, time in ns.
//! let mut frame = SensorFrame::new(42, 42_000_000);
//! frame.dampers[0] = DamperSignals { displacement: Some(0.003), force: Some(850.0), ..Default::default() };
//! let mut tx = [0u8; SENSOR_FRAME_LEN];
//! let datagram: &[u8] = frame.encode(session, &auth, &mut tx).unwrap(); // send this to the ECU
//! # let reply = {
//! #     let mut c = [0u8; COMMAND_FRAME_LEN];
//! #     let cmd = CommandFrame { session: 7, sequence: 0, timestamp_ns: 0, echo_session: session,
//! #         echo_sequence: 42, status: LinkStatus::default(),
//! #         dampers: [ecu_core::protocol::DamperOutput::safe(0.0, ecu_core::protocol::OutputMode::SafeCurrent); 4] };
//! #     cmd.encode(&auth, &mut c).unwrap().to_vec()
//! # };
//! # assert_eq!(datagram.len(), SENSOR_FRAME_LEN);
//! // … and for the reply datagram `reply` (a forged or corrupted one is an error):
//! let command = CommandFrame::decode(&reply, &auth).unwrap();
//! // In lock-step, the answer to this step echoes its session and sequence number and carries a
//! // new output.
//! if command.answers(session, 42) {
//!     let currents: [f64; 4] = command.currents(); // A, apply to the dampers ll, lr, tl, tr
//!     # assert_eq!(currents, [0.0; 4]);
//! }
//! ```
//!
//! Decoding checks, in order: length ≥ header, magic, version, type, length field = expected
//! size = slice length, CRC, tag, then (for [`SensorFrame::decode`] and [`CommandFrame::decode`])
//! that every present value is finite (NaN desired forces excepted), naming the first bad field.

use core::fmt;

use controller::DamperSignals;

use crate::auth::{Authenticator, TAG_LEN};

/// Frame magic, the first four bytes.
pub const MAGIC: [u8; 4] = *b"MRTE";
/// Protocol version this module speaks (1 had no session and no tag; 2 had five signals per
/// damper, no bogie acceleration, and the bad-`dt` fault at bit 5).
pub const VERSION: u8 = 3;
/// Number of dampers in a frame (the vehicle's ll, lr, tl, tr).
pub const DAMPERS: usize = 4;
/// Header length, bytes.
pub const HEADER_LEN: usize = 24;
/// Trailer length (tag and CRC), bytes.
pub const TRAILER_LEN: usize = TAG_LEN + 4;
/// Sensor frame length, bytes.
pub const SENSOR_FRAME_LEN: usize = HEADER_LEN + 4 + SENSOR_DAMPER_STRIDE * DAMPERS + TRAILER_LEN;
/// Command frame length, bytes.
pub const COMMAND_FRAME_LEN: usize =
    HEADER_LEN + 12 + COMMAND_DAMPER_STRIDE * DAMPERS + TRAILER_LEN;
/// The longest frame, bytes (buffer size for either type).
pub const MAX_FRAME_LEN: usize = SENSOR_FRAME_LEN;

const SIGNALS: usize = 6;
const SENSOR_DAMPER_STRIDE: usize = 8 * SIGNALS;
const COMMAND_DAMPER_STRIDE: usize = 20;

/// The message type byte.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum MessageType {
    /// Sensor frame, vehicle → ECU.
    Sensor = 1,
    /// Command frame, ECU → vehicle.
    Command = 2,
}

impl MessageType {
    /// The frame length of this type, bytes.
    pub const fn frame_len(self) -> usize {
        match self {
            Self::Sensor => SENSOR_FRAME_LEN,
            Self::Command => COMMAND_FRAME_LEN,
        }
    }
}

/// A field of a frame, for error reports (`force[2]` = damper 2's force).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    /// LVDT displacement of a damper.
    Displacement(u8),
    /// Strain-gauge force of a damper.
    Force(u8),
    /// Car-body velocity at a damper.
    BodyVelocity(u8),
    /// Car-body acceleration at a damper.
    BodyAcceleration(u8),
    /// Bogie velocity at a damper.
    BogieVelocity(u8),
    /// Bogie acceleration at a damper.
    BogieAcceleration(u8),
    /// Commanded current of a damper.
    Current(u8),
    /// Desired force of a damper.
    DesiredForce(u8),
    /// Mode byte of a damper.
    Mode(u8),
}

impl Field {
    /// The sensor field of signal `s` (0..6, as the validity mask) of damper `d`.
    const fn sensor(signal: usize, damper: usize) -> Self {
        let d = damper as u8;
        match signal {
            0 => Self::Displacement(d),
            1 => Self::Force(d),
            2 => Self::BodyVelocity(d),
            3 => Self::BodyAcceleration(d),
            4 => Self::BogieVelocity(d),
            _ => Self::BogieAcceleration(d),
        }
    }
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (name, d) = match *self {
            Self::Displacement(d) => ("displacement", d),
            Self::Force(d) => ("force", d),
            Self::BodyVelocity(d) => ("body_velocity", d),
            Self::BodyAcceleration(d) => ("body_acceleration", d),
            Self::BogieVelocity(d) => ("bogie_velocity", d),
            Self::BogieAcceleration(d) => ("bogie_acceleration", d),
            Self::Current(d) => ("current", d),
            Self::DesiredForce(d) => ("desired_force", d),
            Self::Mode(d) => ("mode", d),
        };
        write!(f, "{name}[{d}]")
    }
}

/// Why bytes are not a valid frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DecodeError {
    /// Fewer bytes than the header or than the frame type needs.
    TooShort {
        /// Bytes given.
        len: usize,
        /// Bytes needed.
        needed: usize,
    },
    /// More bytes than the frame type has (or a length field that disagrees with the type).
    WrongLength {
        /// Bytes given (or the header's length field).
        len: usize,
        /// The frame type's length.
        expected: usize,
    },
    /// The first four bytes are not [`MAGIC`].
    BadMagic([u8; 4]),
    /// A protocol version this module does not speak.
    BadVersion(u8),
    /// An unknown message type, or the other type than asked for.
    WrongType {
        /// The type byte found.
        found: u8,
        /// The type byte expected.
        expected: u8,
    },
    /// The CRC-32 does not match the bytes.
    BadCrc {
        /// CRC stored in the frame.
        stored: u32,
        /// CRC computed over the frame.
        computed: u32,
    },
    /// The tag does not authenticate the frame under the configured key (forged, or sent with
    /// another key or none).
    BadTag,
    /// A present value is NaN or infinite.
    NonFinite(Field),
    /// A mode byte outside [`OutputMode`].
    BadMode(Field, u8),
}

impl fmt::Display for DecodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::TooShort { len, needed } => write!(f, "frame too short: {len} < {needed} bytes"),
            Self::WrongLength { len, expected } => {
                write!(f, "wrong frame length: {len} bytes, expected {expected}")
            }
            Self::BadMagic(m) => write!(f, "bad magic {m:02x?}"),
            Self::BadVersion(v) => write!(f, "unsupported protocol version {v} (speaks {VERSION})"),
            Self::WrongType { found, expected } => {
                write!(f, "message type {found}, expected {expected}")
            }
            Self::BadCrc { stored, computed } => {
                write!(f, "bad CRC: stored {stored:#010x}, computed {computed:#010x}")
            }
            Self::BadTag => write!(f, "authentication tag does not match (forged or wrong key)"),
            Self::NonFinite(field) => write!(f, "non-finite value in {field}"),
            Self::BadMode(field, value) => write!(f, "invalid {field} = {value}"),
        }
    }
}

impl core::error::Error for DecodeError {}

/// The common header of a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Header {
    /// Message type.
    pub kind: MessageType,
    /// Sender's session (new at each start of the sender).
    pub session: u32,
    /// Sender's sequence number.
    pub sequence: u32,
    /// Sender's timestamp, ns.
    pub timestamp_ns: u64,
}

/// CRC-32/ISO-HDLC (polynomial 0x04C11DB7 reflected, init and xor-out 0xFFFFFFFF) of `bytes`.
pub fn crc32(bytes: &[u8]) -> u32 {
    crc32fast::hash(bytes)
}

/// Peeks at a frame's type and total length from its first 8 bytes, for stream framing: `None`
/// when `bytes` is shorter than 8, the magic or version is wrong or the type unknown.
pub fn peek_frame(bytes: &[u8]) -> Option<(MessageType, usize)> {
    let prefix = bytes.get(..8)?;
    if prefix[..4] != MAGIC || prefix[4] != VERSION {
        return None;
    }
    let kind = match prefix[5] {
        1 => MessageType::Sensor,
        2 => MessageType::Command,
        _ => return None,
    };
    let len = usize::from(u16::from_le_bytes([prefix[6], prefix[7]]));
    (len == kind.frame_len()).then_some((kind, len))
}

fn put_u32(buf: &mut [u8], offset: usize, value: u32) {
    buf[offset..offset + 4].copy_from_slice(&value.to_le_bytes());
}

fn put_f64(buf: &mut [u8], offset: usize, value: f64) {
    buf[offset..offset + 8].copy_from_slice(&value.to_le_bytes());
}

fn get_u32(buf: &[u8], offset: usize) -> u32 {
    let mut b = [0; 4];
    b.copy_from_slice(&buf[offset..offset + 4]);
    u32::from_le_bytes(b)
}

fn get_f64(buf: &[u8], offset: usize) -> f64 {
    let mut b = [0; 8];
    b.copy_from_slice(&buf[offset..offset + 8]);
    f64::from_le_bytes(b)
}

/// Writes the header, the tag and the CRC around a body already in
/// `buf[HEADER_LEN..len − TRAILER_LEN]`.
fn seal(buf: &mut [u8], header: &Header, auth: &Authenticator) {
    let len = header.kind.frame_len();
    buf[..4].copy_from_slice(&MAGIC);
    buf[4] = VERSION;
    buf[5] = header.kind as u8;
    buf[6..8].copy_from_slice(&(len as u16).to_le_bytes());
    put_u32(buf, 8, header.session);
    put_u32(buf, 12, header.sequence);
    buf[16..24].copy_from_slice(&header.timestamp_ns.to_le_bytes());
    let tag = auth.tag(&buf[..len - TRAILER_LEN]);
    buf[len - TRAILER_LEN..len - 4].copy_from_slice(&tag);
    let crc = crc32(&buf[..len - 4]);
    put_u32(buf, len - 4, crc);
}

/// Checks everything but the values: length, magic, version, type, CRC and tag.
fn open(bytes: &[u8], kind: MessageType, auth: &Authenticator) -> Result<Header, DecodeError> {
    let expected = kind.frame_len();
    if bytes.len() < HEADER_LEN {
        return Err(DecodeError::TooShort { len: bytes.len(), needed: HEADER_LEN });
    }
    let mut magic = [0; 4];
    magic.copy_from_slice(&bytes[..4]);
    if magic != MAGIC {
        return Err(DecodeError::BadMagic(magic));
    }
    if bytes[4] != VERSION {
        return Err(DecodeError::BadVersion(bytes[4]));
    }
    if bytes[5] != kind as u8 {
        return Err(DecodeError::WrongType { found: bytes[5], expected: kind as u8 });
    }
    let declared = usize::from(u16::from_le_bytes([bytes[6], bytes[7]]));
    if declared != expected {
        return Err(DecodeError::WrongLength { len: declared, expected });
    }
    if bytes.len() < expected {
        return Err(DecodeError::TooShort { len: bytes.len(), needed: expected });
    }
    if bytes.len() > expected {
        return Err(DecodeError::WrongLength { len: bytes.len(), expected });
    }
    let stored = get_u32(bytes, expected - 4);
    let computed = crc32(&bytes[..expected - 4]);
    if stored != computed {
        return Err(DecodeError::BadCrc { stored, computed });
    }
    let signed = expected - TRAILER_LEN;
    if !auth.verify(&bytes[..signed], &bytes[signed..expected - 4]) {
        return Err(DecodeError::BadTag);
    }
    let mut timestamp = [0; 8];
    timestamp.copy_from_slice(&bytes[16..24]);
    Ok(Header {
        kind,
        session: get_u32(bytes, 8),
        sequence: get_u32(bytes, 12),
        timestamp_ns: u64::from_le_bytes(timestamp),
    })
}

/// A decoded frame with its sender's session (the header field that is not part of the frame's
/// content, as it is the sender's, not the sample's).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sessioned<F> {
    /// The sender's session.
    pub session: u32,
    /// The frame.
    pub frame: F,
}

/// A sensor frame: sequence number, timestamp and the six signals of each damper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorFrame {
    /// Sender's sequence number.
    pub sequence: u32,
    /// Sender's timestamp, ns.
    pub timestamp_ns: u64,
    /// Signals of dampers ll, lr, tl, tr (`None` = absent).
    pub dampers: [DamperSignals<f64>; DAMPERS],
}

fn signal_slots(signals: &DamperSignals<f64>) -> [Option<f64>; SIGNALS] {
    [
        signals.displacement,
        signals.force,
        signals.body_velocity,
        signals.body_acceleration,
        signals.bogie_velocity,
        signals.bogie_acceleration,
    ]
}

impl SensorFrame {
    /// A frame with every signal absent.
    pub fn new(sequence: u32, timestamp_ns: u64) -> Self {
        Self { sequence, timestamp_ns, dampers: [DamperSignals::default(); DAMPERS] }
    }

    /// Encodes into `buf[..SENSOR_FRAME_LEN]` as a frame of the sender's `session`, tagged by
    /// `auth`, and returns that slice; `None` when `buf` is shorter than [`SENSOR_FRAME_LEN`].
    /// Values are written as given (NaN included).
    pub fn encode<'b>(
        &self,
        session: u32,
        auth: &Authenticator,
        buf: &'b mut [u8],
    ) -> Option<&'b [u8]> {
        let buf = buf.get_mut(..SENSOR_FRAME_LEN)?;
        let mut mask = 0u32;
        for (d, signals) in self.dampers.iter().enumerate() {
            for (s, value) in signal_slots(signals).into_iter().enumerate() {
                let offset = HEADER_LEN + 4 + SENSOR_DAMPER_STRIDE * d + 8 * s;
                if let Some(v) = value {
                    mask |= 1 << (8 * d + s);
                    put_f64(buf, offset, v);
                } else {
                    put_f64(buf, offset, 0.0);
                }
            }
        }
        put_u32(buf, HEADER_LEN, mask);
        let header = Header {
            kind: MessageType::Sensor,
            session,
            sequence: self.sequence,
            timestamp_ns: self.timestamp_ns,
        };
        seal(buf, &header, auth);
        Some(buf)
    }

    /// Decodes a frame and its sender's session, checking structure, CRC and tag (under `auth`)
    /// but not the values (NaN passes through, so the controller's own checks can fault just the
    /// affected damper); see [`Self::first_non_finite`].
    pub fn decode_unchecked(
        bytes: &[u8],
        auth: &Authenticator,
    ) -> Result<Sessioned<Self>, DecodeError> {
        let header = open(bytes, MessageType::Sensor, auth)?;
        let mask = get_u32(bytes, HEADER_LEN);
        let mut frame = Self::new(header.sequence, header.timestamp_ns);
        for (d, signals) in frame.dampers.iter_mut().enumerate() {
            let value = |s: usize| {
                let offset = HEADER_LEN + 4 + SENSOR_DAMPER_STRIDE * d + 8 * s;
                (mask & (1 << (8 * d + s)) != 0).then(|| get_f64(bytes, offset))
            };
            *signals = DamperSignals {
                displacement: value(0),
                force: value(1),
                body_velocity: value(2),
                body_acceleration: value(3),
                bogie_velocity: value(4),
                bogie_acceleration: value(5),
            };
        }
        Ok(Sessioned { session: header.session, frame })
    }

    /// Decodes a frame and rejects a non-finite present value ([`DecodeError::NonFinite`]).
    pub fn decode(bytes: &[u8], auth: &Authenticator) -> Result<Sessioned<Self>, DecodeError> {
        let decoded = Self::decode_unchecked(bytes, auth)?;
        match decoded.frame.first_non_finite() {
            Some(field) => Err(DecodeError::NonFinite(field)),
            None => Ok(decoded),
        }
    }

    /// The first present value that is NaN or infinite, in wire order.
    pub fn first_non_finite(&self) -> Option<Field> {
        self.dampers.iter().enumerate().find_map(|(d, signals)| {
            signal_slots(signals)
                .into_iter()
                .position(|v| v.is_some_and(|v| !v.is_finite()))
                .map(|s| Field::sensor(s, d))
        })
    }
}

/// Link status bits of a command frame (a small bit set).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct LinkStatus(pub u32);

impl LinkStatus {
    /// No sensor frame for longer than the configured timeout.
    pub const TIMEOUT: Self = Self(1);
    /// Sensor frames were lost (sequence gap) since the previous command.
    pub const SEQUENCE_GAP: Self = Self(1 << 1);
    /// A datagram that failed to decode (garbage, truncated, bad CRC or tag …) since the previous
    /// command.
    pub const BAD_FRAME: Self = Self(1 << 2);
    /// A duplicated or out-of-order sensor frame was discarded since the previous command.
    pub const DUPLICATE: Self = Self(1 << 3);
    /// The link is faulted: every damper is on the safe current until enough good frames.
    pub const LINK_FAULT: Self = Self(1 << 4);
    /// The previous tick overran its period.
    pub const OVERRUN: Self = Self(1 << 5);
    /// No new sensor frame this tick: the command repeats the last control output.
    pub const NO_NEW_FRAME: Self = Self(1 << 6);
    /// A well-formed, authentic frame was discarded since the previous command because it lies
    /// outside the sequence window (too far ahead) or belongs to another session while the link
    /// is live.
    pub const REJECTED: Self = Self(1 << 7);

    /// Whether every bit of `other` is set.
    pub const fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }
    /// Sets the bits of `other`.
    pub fn insert(&mut self, other: Self) {
        self.0 |= other.0;
    }
}

/// How a damper's current was decided (the command frame's mode byte).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum OutputMode {
    /// Control with the force sensor (0).
    ForceFeedback = 0,
    /// Control with the model-based observer (1).
    Observer = 1,
    /// The force signal faulted; the observer took over (2).
    ObserverTakeover = 2,
    /// A signal of this damper faulted: safe current (3).
    SafeCurrent = 3,
    /// The link faulted: safe current for every damper (4).
    LinkSafe = 4,
}

impl OutputMode {
    fn from_byte(byte: u8) -> Option<Self> {
        Some(match byte {
            0 => Self::ForceFeedback,
            1 => Self::Observer,
            2 => Self::ObserverTakeover,
            3 => Self::SafeCurrent,
            4 => Self::LinkSafe,
            _ => return None,
        })
    }
}

impl From<controller::DamperMode> for OutputMode {
    fn from(mode: controller::DamperMode) -> Self {
        match mode {
            controller::DamperMode::ForceFeedback => Self::ForceFeedback,
            controller::DamperMode::Observer => Self::Observer,
            controller::DamperMode::ObserverTakeover => Self::ObserverTakeover,
            controller::DamperMode::SafeCurrent => Self::SafeCurrent,
        }
    }
}

/// The command to one damper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DamperOutput {
    /// Coil current, A.
    pub current: f64,
    /// The law's desired force, N (NaN when the law was not evaluated).
    pub desired_force: f64,
    /// How the current was decided.
    pub mode: OutputMode,
    /// Whether a non-dissipative demand was clipped to passive-off.
    pub clipped: bool,
    /// Fault bits: bit `s` = signal `s` (displacement, force, body velocity, body acceleration,
    /// bogie velocity, bogie acceleration) invalid this tick — flagged by the controller, or, used
    /// by the law or not, present but non-finite or outside its fail-safe limits — bit 6 = bad
    /// `dt`.
    pub faults: u16,
}

impl DamperOutput {
    /// The safe output: `current` A, no desired force, mode `mode`.
    pub const fn safe(current: f64, mode: OutputMode) -> Self {
        Self { current, desired_force: f64::NAN, mode, clipped: false, faults: 0 }
    }
}

/// A command frame: the ECU's session, sequence number and clock, the echo, link status and the
/// four damper outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommandFrame {
    /// The ECU's session (new at each start of the ECU).
    pub session: u32,
    /// The ECU's sequence number.
    pub sequence: u32,
    /// The ECU's timestamp, ns since its start.
    pub timestamp_ns: u64,
    /// Session of the last accepted sensor frame.
    pub echo_session: u32,
    /// Sequence number of the last accepted sensor frame.
    pub echo_sequence: u32,
    /// Link status bits.
    pub status: LinkStatus,
    /// Outputs for dampers ll, lr, tl, tr.
    pub dampers: [DamperOutput; DAMPERS],
}

impl CommandFrame {
    /// Encodes into `buf[..COMMAND_FRAME_LEN]`, tagged by `auth`, and returns that slice; `None`
    /// when `buf` is shorter than [`COMMAND_FRAME_LEN`].
    pub fn encode<'b>(&self, auth: &Authenticator, buf: &'b mut [u8]) -> Option<&'b [u8]> {
        let buf = buf.get_mut(..COMMAND_FRAME_LEN)?;
        put_u32(buf, HEADER_LEN, self.echo_session);
        put_u32(buf, HEADER_LEN + 4, self.echo_sequence);
        put_u32(buf, HEADER_LEN + 8, self.status.0);
        for (d, out) in self.dampers.iter().enumerate() {
            let o = HEADER_LEN + 12 + COMMAND_DAMPER_STRIDE * d;
            put_f64(buf, o, out.current);
            put_f64(buf, o + 8, out.desired_force);
            buf[o + 16] = out.mode as u8;
            buf[o + 17] = u8::from(out.clipped);
            buf[o + 18..o + 20].copy_from_slice(&out.faults.to_le_bytes());
        }
        let header = Header {
            kind: MessageType::Command,
            session: self.session,
            sequence: self.sequence,
            timestamp_ns: self.timestamp_ns,
        };
        seal(buf, &header, auth);
        Some(buf)
    }

    /// Decodes a frame: structure, CRC, tag (under `auth`), a finite current and a known mode for
    /// every damper (desired forces may be NaN).
    pub fn decode(bytes: &[u8], auth: &Authenticator) -> Result<Self, DecodeError> {
        let header = open(bytes, MessageType::Command, auth)?;
        let mut dampers = [DamperOutput::safe(0.0, OutputMode::SafeCurrent); DAMPERS];
        for (d, out) in dampers.iter_mut().enumerate() {
            let o = HEADER_LEN + 12 + COMMAND_DAMPER_STRIDE * d;
            let current = get_f64(bytes, o);
            if !current.is_finite() {
                return Err(DecodeError::NonFinite(Field::Current(d as u8)));
            }
            let desired_force = get_f64(bytes, o + 8);
            if desired_force.is_infinite() {
                return Err(DecodeError::NonFinite(Field::DesiredForce(d as u8)));
            }
            let mode = OutputMode::from_byte(bytes[o + 16])
                .ok_or(DecodeError::BadMode(Field::Mode(d as u8), bytes[o + 16]))?;
            *out = DamperOutput {
                current,
                desired_force,
                mode,
                clipped: bytes[o + 17] & 1 != 0,
                faults: u16::from_le_bytes([bytes[o + 18], bytes[o + 19]]),
            };
        }
        Ok(Self {
            session: header.session,
            sequence: header.sequence,
            timestamp_ns: header.timestamp_ns,
            echo_session: get_u32(bytes, HEADER_LEN),
            echo_sequence: get_u32(bytes, HEADER_LEN + 4),
            status: LinkStatus(get_u32(bytes, HEADER_LEN + 8)),
            dampers,
        })
    }

    /// Whether this command is the ECU's new output for sensor frame `sequence` of `session`
    /// (echoes both, and [`LinkStatus::NO_NEW_FRAME`] is clear): what a lock-step client waits
    /// for.
    pub fn answers(&self, session: u32, sequence: u32) -> bool {
        self.echo_session == session
            && self.echo_sequence == sequence
            && !self.status.contains(LinkStatus::NO_NEW_FRAME)
    }

    /// The four currents, A.
    pub fn currents(&self) -> [f64; DAMPERS] {
        self.dampers.map(|d| d.current)
    }
}
