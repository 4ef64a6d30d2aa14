//! The wire protocol: layout as documented, bit-exact round trips, every decode error, the tag.

use controller::DamperSignals;
use ecu_core::auth::{Authenticator, KeyError, TAG_LEN};
use ecu_core::protocol::{
    COMMAND_FRAME_LEN, CommandFrame, DamperOutput, DecodeError, Field, LinkStatus, MAGIC,
    MessageType, OutputMode, SENSOR_FRAME_LEN, SensorFrame, crc32, peek_frame,
};

fn sensor_frame() -> SensorFrame {
    let mut frame = SensorFrame::new(0xDEAD_BEEF, 1_234_567_890_123);
    for (d, s) in frame.dampers.iter_mut().enumerate() {
        let d = d as f64;
        *s = DamperSignals {
            displacement: Some(0.001 * (d + 1.0) + 1e-17),
            force: Some(-1234.5678 * (d + 1.0)),
            body_velocity: Some(-0.0),
            body_acceleration: Some(f64::MIN_POSITIVE / 3.0), // subnormal
            bogie_velocity: if d == 2.0 { None } else { Some(0.1 / 3.0) },
            bogie_acceleration: if d == 1.0 { None } else { Some(-2.5 * (d + 1.0)) },
        };
    }
    frame.dampers[3].force = None;
    frame
}

const SESSION: u32 = 0x5E55_1011;

fn none() -> Authenticator {
    Authenticator::none()
}

fn command_frame() -> CommandFrame {
    CommandFrame {
        session: 0xC0DE,
        sequence: 7,
        timestamp_ns: 99,
        echo_session: SESSION,
        echo_sequence: 0xDEAD_BEEF,
        status: LinkStatus(LinkStatus::TIMEOUT.0 | LinkStatus::LINK_FAULT.0),
        dampers: [
            DamperOutput {
                current: 1.25,
                desired_force: 321.0,
                mode: OutputMode::ForceFeedback,
                clipped: false,
                faults: 0,
            },
            DamperOutput {
                current: 0.0,
                desired_force: -5.5,
                mode: OutputMode::ObserverTakeover,
                clipped: true,
                faults: 0b10,
            },
            DamperOutput::safe(0.0, OutputMode::SafeCurrent),
            DamperOutput::safe(0.3, OutputMode::LinkSafe),
        ],
    }
}

fn bits(frame: &SensorFrame) -> Vec<Option<u64>> {
    frame
        .dampers
        .iter()
        .flat_map(|s| {
            [
                s.displacement,
                s.force,
                s.body_velocity,
                s.body_acceleration,
                s.bogie_velocity,
                s.bogie_acceleration,
            ]
            .map(|v| v.map(f64::to_bits))
        })
        .collect()
}

#[test]
fn crc_is_crc32_iso_hdlc() {
    // The standard check value of CRC-32/ISO-HDLC.
    assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
}

#[test]
fn sensor_frame_layout_matches_the_documented_table() {
    let frame = sensor_frame();
    let mut buf = [0u8; 256];
    let bytes = frame.encode(SESSION, &none(), &mut buf).unwrap();
    assert_eq!(bytes.len(), SENSOR_FRAME_LEN);
    assert_eq!(SENSOR_FRAME_LEN, 240);
    assert_eq!(&bytes[..4], &MAGIC);
    assert_eq!(bytes[4], 3);
    assert_eq!(bytes[5], 1);
    assert_eq!(u16::from_le_bytes([bytes[6], bytes[7]]), 240);
    assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()), SESSION);
    assert_eq!(u32::from_le_bytes(bytes[12..16].try_into().unwrap()), 0xDEAD_BEEF);
    assert_eq!(u64::from_le_bytes(bytes[16..24].try_into().unwrap()), 1_234_567_890_123);
    let mask = u32::from_le_bytes(bytes[24..28].try_into().unwrap());
    // All 24 signals present except bogie acceleration of damper 1 (bit 8·1+5), bogie velocity
    // of damper 2 (bit 8·2+4) and force of damper 3 (bit 8·3+1).
    assert_eq!(mask, 0x3F3F_3F3F & !(1 << 13) & !(1 << 20) & !(1 << 25));
    let f64_at = |o: usize| f64::from_le_bytes(bytes[o..o + 8].try_into().unwrap());
    for d in 0..4 {
        let s = frame.dampers[d];
        assert_eq!(f64_at(28 + 48 * d).to_bits(), s.displacement.unwrap().to_bits());
        assert_eq!(f64_at(44 + 48 * d).to_bits(), (-0.0f64).to_bits());
    }
    assert_eq!(f64_at(36 + 48 * 2), -1234.5678 * 3.0);
    assert_eq!(f64_at(60 + 48 * 2), 0.0, "absent signals are sent as 0.0");
    assert_eq!(f64_at(68 + 48 * 3), -10.0, "bogie acceleration of damper 3");
    assert_eq!(f64_at(68 + 48), 0.0, "absent signals are sent as 0.0");
    assert_eq!(&bytes[220..236], &[0u8; TAG_LEN], "no key: zero tag");
    assert_eq!(u32::from_le_bytes(bytes[236..240].try_into().unwrap()), crc32(&bytes[..236]));
    assert_eq!(peek_frame(bytes), Some((MessageType::Sensor, SENSOR_FRAME_LEN)));
}

/// RFC 4231 test case 2 is for a 4-byte key, below the accepted minimum; case 1's key is 20
/// bytes of 0x0b: HMAC-SHA-256("Hi There") = b0344c61d8db3853 5ca8afceaf0bf12b … .
#[test]
fn the_tag_is_truncated_hmac_sha256_per_rfc_4231() {
    let auth = Authenticator::new(&[0x0b; 20]).unwrap();
    assert_eq!(
        auth.tag(b"Hi There"),
        [
            0xb0, 0x34, 0x4c, 0x61, 0xd8, 0xdb, 0x38, 0x53, 0x5c, 0xa8, 0xaf, 0xce, 0xaf, 0x0b,
            0xf1, 0x2b
        ]
    );
    // The key in hex is the same key.
    assert_eq!(
        Authenticator::from_hex(&"0b".repeat(20)).unwrap().tag(b"Hi There"),
        auth.tag(b"Hi There")
    );
    assert!(auth.verify(b"Hi There", &auth.tag(b"Hi There")));
    assert!(!auth.verify(b"Hi there", &auth.tag(b"Hi There")));
    assert!(!auth.verify(b"Hi There", &auth.tag(b"Hi There")[..8]), "short tags never verify");
    assert!(none().verify(b"anything", &[1; TAG_LEN]), "no key: tags not checked");
}

#[test]
fn keys_are_16_to_64_bytes_of_hex() {
    assert_eq!(Authenticator::new(&[1; 15]).unwrap_err(), KeyError::Length(15));
    assert_eq!(Authenticator::new(&[1; 65]).unwrap_err(), KeyError::Length(65));
    assert_eq!(Authenticator::from_hex("abc").unwrap_err(), KeyError::NotHex(3));
    assert_eq!(Authenticator::from_hex(&"zz".repeat(16)).unwrap_err(), KeyError::NotHex(0));
    assert_eq!(Authenticator::from_hex(&"00".repeat(8)).unwrap_err(), KeyError::Length(8));
    assert!(Authenticator::from_hex(&"Ab".repeat(64)).unwrap().is_keyed());
    assert!(!format!("{:?}", Authenticator::new(&[7; 32]).unwrap()).contains('7'));
}

#[test]
fn a_keyed_frame_decodes_under_its_key_only() {
    let key = Authenticator::new(b"0123456789abcdef0123456789abcdef").unwrap();
    let other = Authenticator::new(b"0123456789abcdef0123456789abcdeF").unwrap();
    let mut buf = [0u8; SENSOR_FRAME_LEN];
    let bytes = sensor_frame().encode(SESSION, &key, &mut buf).unwrap().to_vec();
    assert_ne!(&bytes[188..204], &[0u8; TAG_LEN]);
    assert_eq!(SensorFrame::decode(&bytes, &key).unwrap().session, SESSION);
    assert_eq!(SensorFrame::decode(&bytes, &other), Err(DecodeError::BadTag));
    assert!(SensorFrame::decode(&bytes, &none()).is_ok(), "an unkeyed receiver ignores the tag");
    let mut unkeyed = [0u8; SENSOR_FRAME_LEN];
    let unkeyed = sensor_frame().encode(SESSION, &none(), &mut unkeyed).unwrap();
    assert_eq!(SensorFrame::decode(unkeyed, &key), Err(DecodeError::BadTag));
    // Changing the session (and fixing the CRC) breaks the tag: the header is authenticated.
    let mut moved = bytes.clone();
    moved[8] ^= 1;
    reseal(&mut moved);
    assert_eq!(SensorFrame::decode(&moved, &key), Err(DecodeError::BadTag));
    let mut cmd = [0u8; COMMAND_FRAME_LEN];
    let cmd = command_frame().encode(&key, &mut cmd).unwrap().to_vec();
    let (keyed, unkeyed) =
        (CommandFrame::decode(&cmd, &key).unwrap(), CommandFrame::decode(&cmd, &none()).unwrap());
    assert_eq!(keyed.currents(), unkeyed.currents());
    assert_eq!(keyed.currents(), command_frame().currents());
    assert_eq!(CommandFrame::decode(&cmd, &other), Err(DecodeError::BadTag));
}

#[test]
fn sensor_frame_round_trips_bit_exactly() {
    let frame = sensor_frame();
    let mut buf = [0u8; SENSOR_FRAME_LEN];
    let bytes = frame.encode(SESSION, &none(), &mut buf).unwrap().to_vec();
    let decoded = SensorFrame::decode(&bytes, &none()).unwrap();
    assert_eq!(decoded.session, SESSION);
    let back = decoded.frame;
    assert_eq!(back.sequence, frame.sequence);
    assert_eq!(back.timestamp_ns, frame.timestamp_ns);
    assert_eq!(bits(&back), bits(&frame));
    assert_eq!(back.dampers[2].bogie_velocity, None);
    assert_eq!(back.dampers[3].force, None);
    assert_eq!(back.dampers[1].bogie_acceleration, None);
    assert_eq!(back.dampers[0].bogie_acceleration, Some(-2.5));
}

#[test]
fn command_frame_layout_and_round_trip() {
    let frame = command_frame();
    let mut buf = [0u8; COMMAND_FRAME_LEN];
    let bytes = frame.encode(&none(), &mut buf).unwrap().to_vec();
    assert_eq!(bytes.len(), 136);
    assert_eq!(bytes[5], 2);
    assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()), 0xC0DE);
    assert_eq!(u32::from_le_bytes(bytes[24..28].try_into().unwrap()), SESSION);
    assert_eq!(u32::from_le_bytes(bytes[28..32].try_into().unwrap()), 0xDEAD_BEEF);
    assert_eq!(u32::from_le_bytes(bytes[32..36].try_into().unwrap()), 0b1_0001);
    assert_eq!(f64::from_le_bytes(bytes[36..44].try_into().unwrap()), 1.25);
    assert_eq!(f64::from_le_bytes(bytes[44 + 20..52 + 20].try_into().unwrap()), -5.5);
    assert_eq!(bytes[52 + 20], 2, "mode of damper 1");
    assert_eq!(bytes[53 + 20], 1, "clipped flag of damper 1");
    assert_eq!(bytes[54 + 20], 0b10, "fault bits of damper 1");
    assert_eq!(bytes[52 + 60], 4, "mode of damper 3: link safe");
    assert_eq!(u32::from_le_bytes(bytes[132..136].try_into().unwrap()), crc32(&bytes[..132]));
    let back = CommandFrame::decode(&bytes, &none()).unwrap();
    assert_eq!(back.sequence, 7);
    assert_eq!((back.session, back.echo_session), (0xC0DE, SESSION));
    assert!(back.answers(SESSION, 0xDEAD_BEEF));
    assert!(!back.answers(SESSION + 1, 0xDEAD_BEEF), "another session's frame");
    assert_eq!(back.echo_sequence, 0xDEAD_BEEF);
    assert_eq!(back.status, frame.status);
    assert_eq!(back.currents(), [1.25, 0.0, 0.0, 0.3]);
    assert!(back.dampers[2].desired_force.is_nan());
    assert_eq!(back.dampers[..2], frame.dampers[..2]);
    assert_eq!(back.dampers[3].mode, OutputMode::LinkSafe);
}

#[test]
fn too_short_buffers_do_not_encode() {
    assert!(sensor_frame().encode(SESSION, &none(), &mut [0u8; SENSOR_FRAME_LEN - 1]).is_none());
    assert!(command_frame().encode(&none(), &mut [0u8; COMMAND_FRAME_LEN - 1]).is_none());
}

fn encoded() -> Vec<u8> {
    let mut buf = [0u8; SENSOR_FRAME_LEN];
    sensor_frame().encode(SESSION, &none(), &mut buf).unwrap().to_vec()
}

/// Recomputes the CRC after tampering (not the tag), so that the later checks are reached.
fn reseal(bytes: &mut [u8]) {
    let n = bytes.len();
    let crc = crc32(&bytes[..n - 4]);
    bytes[n - 4..].copy_from_slice(&crc.to_le_bytes());
}

#[test]
fn every_decode_error_is_typed() {
    let good = encoded();
    assert_eq!(
        SensorFrame::decode(&[], &none()),
        Err(DecodeError::TooShort { len: 0, needed: 24 })
    );
    assert_eq!(
        SensorFrame::decode(&good[..23], &none()),
        Err(DecodeError::TooShort { len: 23, needed: 24 })
    );
    assert_eq!(
        SensorFrame::decode(&good[..100], &none()),
        Err(DecodeError::TooShort { len: 100, needed: SENSOR_FRAME_LEN })
    );
    let mut long = good.clone();
    long.push(0);
    assert_eq!(
        SensorFrame::decode(&long, &none()),
        Err(DecodeError::WrongLength { len: 241, expected: SENSOR_FRAME_LEN })
    );
    let mut bad = good.clone();
    bad[6] = 100;
    assert_eq!(
        SensorFrame::decode(&bad, &none()),
        Err(DecodeError::WrongLength { len: 100, expected: 240 })
    );
    let mut bad = good.clone();
    bad[0] = b'X';
    assert_eq!(SensorFrame::decode(&bad, &none()), Err(DecodeError::BadMagic(*b"XRTE")));
    let mut bad = good.clone();
    bad[4] = 9;
    assert_eq!(SensorFrame::decode(&bad, &none()), Err(DecodeError::BadVersion(9)));
    assert_eq!(
        CommandFrame::decode(&good, &none()),
        Err(DecodeError::WrongType { found: 1, expected: 2 })
    );
    let mut bad = good.clone();
    bad[5] = 77;
    assert_eq!(
        SensorFrame::decode(&bad, &none()),
        Err(DecodeError::WrongType { found: 77, expected: 1 })
    );
    let mut bad = good.clone();
    bad[100] ^= 0x10;
    assert!(matches!(SensorFrame::decode(&bad, &none()), Err(DecodeError::BadCrc { .. })));

    // A NaN force of damper 2 at offset 36 + 48·2, an infinite bogie velocity of damper 3.
    let mut bad = good.clone();
    bad[132..140].copy_from_slice(&f64::NAN.to_le_bytes());
    reseal(&mut bad);
    assert_eq!(SensorFrame::decode(&bad, &none()), Err(DecodeError::NonFinite(Field::Force(2))));
    let lenient = SensorFrame::decode_unchecked(&bad, &none()).unwrap().frame;
    assert!(lenient.dampers[2].force.unwrap().is_nan());
    assert_eq!(lenient.first_non_finite(), Some(Field::Force(2)));
    let mut bad = good.clone();
    bad[204..212].copy_from_slice(&f64::INFINITY.to_le_bytes());
    reseal(&mut bad);
    assert_eq!(
        SensorFrame::decode(&bad, &none()),
        Err(DecodeError::NonFinite(Field::BogieVelocity(3)))
    );
    // A NaN in an absent slot is not a value.
    let mut absent = good.clone();
    absent[60 + 96..68 + 96].copy_from_slice(&f64::NAN.to_le_bytes());
    reseal(&mut absent);
    assert!(SensorFrame::decode(&absent, &none()).is_ok());

    let mut cmd = [0u8; COMMAND_FRAME_LEN];
    let cmd = command_frame().encode(&none(), &mut cmd).unwrap().to_vec();
    let mut bad = cmd.clone();
    bad[36 + 40..44 + 40].copy_from_slice(&f64::NAN.to_le_bytes());
    reseal(&mut bad);
    assert_eq!(CommandFrame::decode(&bad, &none()), Err(DecodeError::NonFinite(Field::Current(2))));
    let mut bad = cmd.clone();
    bad[44..52].copy_from_slice(&f64::NEG_INFINITY.to_le_bytes());
    reseal(&mut bad);
    assert_eq!(
        CommandFrame::decode(&bad, &none()),
        Err(DecodeError::NonFinite(Field::DesiredForce(0)))
    );
    let mut bad = cmd;
    bad[52 + 20] = 9;
    reseal(&mut bad);
    assert_eq!(CommandFrame::decode(&bad, &none()), Err(DecodeError::BadMode(Field::Mode(1), 9)));
}

#[test]
fn every_single_bit_error_is_detected() {
    // CRC-32 detects every single-bit error; the header checks catch some first. Either way no
    // corrupted frame decodes.
    let good = encoded();
    for bit in 0..good.len() * 8 {
        let mut bad = good.clone();
        bad[bit / 8] ^= 1 << (bit % 8);
        assert!(
            SensorFrame::decode_unchecked(&bad, &none()).is_err(),
            "bit {bit} flipped went unnoticed"
        );
    }
}

#[test]
fn errors_name_the_field() {
    assert_eq!(
        DecodeError::NonFinite(Field::BodyAcceleration(1)).to_string(),
        "non-finite value in body_acceleration[1]"
    );
    assert!(DecodeError::BadCrc { stored: 1, computed: 2 }.to_string().contains("bad CRC"));
}
