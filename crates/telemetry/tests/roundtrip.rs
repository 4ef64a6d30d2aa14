//! Write an MCAP file, read it back: channels, schemas, counts, values and times survive.

use serde::Serialize;
use telemetry::{LogLevel, McapLogger, Timestamp, number_object_schema, read_log};

#[derive(Serialize)]
struct Sample {
    t: f64,
    x: f64,
}

fn temp_path(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("telemetry-{}-{name}.mcap", std::process::id()))
}

#[test]
fn written_messages_read_back_per_channel() {
    let path = temp_path("roundtrip");
    let mut logger = McapLogger::create(&path).unwrap();
    let samples = logger
        .add_channel(
            "/samples",
            "Sample",
            &number_object_schema("Sample", &[("t", "s"), ("x", "m")]),
        )
        .unwrap();
    let values =
        logger.add_channel("/values", "Value", &serde_json::json!({"type": "object"})).unwrap();
    let events = logger.add_log_channel("/events").unwrap();
    let _empty = logger.add_channel("/empty", "Empty", &serde_json::json!({})).unwrap();
    for k in 0..250u64 {
        let t = k as f64 * 1e-3;
        // Values chosen so that JSON's shortest round-trip form must be exact.
        logger
            .write(samples, k * 1_000_000, k * 1_000_000 + 7, &Sample { t, x: (t * 3.7).sin() })
            .unwrap();
    }
    for k in 0..3u64 {
        logger.write(values, k, k, &serde_json::json!({ "k": k, "tag": "v" })).unwrap();
    }
    logger
        .log(events, 1_500_000_123, LogLevel::Warning, "test", "frame lost", file!(), line!())
        .unwrap();
    let written = logger.finish().unwrap();
    assert_eq!(written, 254);

    let log = read_log(&path).unwrap();
    let counts = log.message_counts();
    assert_eq!(counts.len(), 4);
    assert_eq!(counts["/samples"], 250);
    assert_eq!(counts["/values"], 3);
    assert_eq!(counts["/events"], 1);
    assert_eq!(counts["/empty"], 0);
    assert_eq!(log.summary_message_count, 254);

    let info = &log.channels["/samples"];
    assert_eq!(info.schema_name, "Sample");
    assert_eq!(info.schema_encoding, "jsonschema");
    assert_eq!(info.message_encoding, "json");
    let schema: serde_json::Value = serde_json::from_str(&info.schema).unwrap();
    assert_eq!(schema["properties"]["x"]["type"], "number");
    assert_eq!(schema["properties"]["x"]["description"], "m");

    for (k, message) in log.topic("/samples").iter().enumerate() {
        let t = k as f64 * 1e-3;
        assert_eq!(message.sequence, k as u32);
        assert_eq!(message.log_time, k as u64 * 1_000_000);
        assert_eq!(message.publish_time, k as u64 * 1_000_000 + 7);
        assert_eq!(message.value["t"].as_f64().unwrap().to_bits(), t.to_bits());
        assert_eq!(message.value["x"].as_f64().unwrap().to_bits(), (t * 3.7).sin().to_bits());
    }
    assert_eq!(log.topic("/values")[2].value["k"], 2);

    let event = &log.topic("/events")[0];
    assert_eq!(log.channels["/events"].schema_name, "foxglove.Log");
    assert_eq!(event.value["timestamp"]["sec"], 1);
    assert_eq!(event.value["timestamp"]["nsec"], 500_000_123);
    assert_eq!(event.value["level"], 3);
    assert_eq!(event.value["message"], "frame lost");
    assert_eq!(event.value["name"], "test");
    assert!(event.value["line"].as_u64().unwrap() > 0);
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn timestamp_splits_seconds_and_nanoseconds() {
    assert_eq!(Timestamp::from_nanos(0), Timestamp { sec: 0, nsec: 0 });
    assert_eq!(Timestamp::from_nanos(999_999_999), Timestamp { sec: 0, nsec: 999_999_999 });
    assert_eq!(Timestamp::from_nanos(3_000_000_001), Timestamp { sec: 3, nsec: 1 });
}

#[test]
fn unfinished_file_is_reported() {
    let path = temp_path("unfinished");
    let mut logger = McapLogger::create(&path).unwrap();
    let channel = logger.add_channel("/a", "A", &serde_json::json!({})).unwrap();
    logger.write(channel, 0, 0, &serde_json::json!({"a": 1})).unwrap();
    // Simulate a crash: the file ends after the header and an unfinished chunk.
    let bytes = std::fs::read(&path).unwrap();
    drop(logger);
    std::fs::write(&path, &bytes).unwrap();
    assert!(matches!(
        read_log(&path),
        Err(telemetry::TelemetryError::Unfinished(_)) | Err(telemetry::TelemetryError::Mcap(_))
    ));
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn missing_file_names_the_path() {
    let error = read_log("/nonexistent/dir/x.mcap").unwrap_err();
    assert!(error.to_string().contains("/nonexistent/dir/x.mcap"), "{error}");
}
