//! Helpers of the byte-for-byte pins (`pinned.rs`, `closed_loop.rs`) and of the MCAP read-backs.

/// FNV-1a, 64 bit: a stable hash of the bytes (no dependency, same value on every platform).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes
        .iter()
        .fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// The CSV without its `rail_*` columns (comma-separated fields, `\n`-terminated lines, the header
/// first): the bytes the pins were taken of.
#[allow(dead_code)] // each test binary that includes `common` uses a part of it
pub fn without_rail_columns(csv: &[u8]) -> Vec<u8> {
    let text = std::str::from_utf8(csv).expect("utf-8 csv");
    let header = text.lines().next().expect("header");
    let keep: Vec<bool> = header.split(',').map(|name| !name.starts_with("rail_")).collect();
    assert!(keep.iter().any(|k| !k), "the record has rail columns");
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let fields: Vec<&str> =
            line.split(',').zip(&keep).filter(|&(_, &k)| k).map(|(field, _)| field).collect();
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out.into_bytes()
}

/// Reads the MCAP log at `path` back (the standard reader, [`telemetry::read_log`]) and checks
/// that it holds, on one channel `/<prefix>/<group>` per group of `columns`, every one of the
/// `samples` rows `row(k)` bit for bit, at its simulated time (the `time` column, in ns), with
/// each field's unit in the channel's schema and nothing else logged.
#[allow(dead_code)] // each test binary that includes `common` uses a part of it
pub fn assert_log_holds_rows(
    path: &std::path::Path,
    prefix: &str,
    columns: &[vehicle::simulation::Column],
    samples: usize,
    row: impl Fn(usize) -> Vec<f64>,
) {
    let log = telemetry::read_log(path).expect("the log reads back");
    let time = columns.iter().position(|c| c.group == "time").expect("a time column");
    let mut groups: Vec<&str> = columns.iter().map(|c| c.group).filter(|g| *g != "time").collect();
    groups.dedup();
    let topics: Vec<String> = groups.iter().map(|g| format!("/{prefix}/{g}")).collect();
    let mut sorted = topics.clone();
    sorted.sort();
    assert_eq!(log.channels.keys().cloned().collect::<Vec<_>>(), sorted, "one channel a group");
    assert_eq!(log.summary_message_count as usize, groups.len() * samples);
    for (group, topic) in groups.iter().zip(&topics) {
        let messages = log.topic(topic);
        assert_eq!(messages.len(), samples, "{topic}");
        let schema: serde_json::Value =
            serde_json::from_str(&log.channels[topic].schema).expect("a JSON schema");
        let fields: Vec<(usize, &vehicle::simulation::Column)> =
            columns.iter().enumerate().filter(|(_, c)| c.group == *group).collect();
        let properties = schema["properties"].as_object().expect("schema properties");
        assert_eq!(properties.len(), fields.len(), "{topic}: {schema}");
        for (_, column) in &fields {
            let unit = &properties[&column.name]["description"];
            assert_eq!(unit.as_str(), Some(column.unit), "{topic} {}", column.name);
        }
        for (k, message) in messages.iter().enumerate() {
            let values = row(k);
            assert_eq!(message.log_time, (values[time] * 1e9).round() as u64, "{topic} [{k}]");
            let object = message.value.as_object().expect("a JSON object");
            assert_eq!(object.len(), fields.len(), "{topic} [{k}]: {object:?}");
            for &(i, column) in &fields {
                let logged = object[&column.name].as_f64();
                // JSON has no NaN: the writer logs a NaN sample as null.
                let expected = Some(values[i]).filter(|v| !v.is_nan());
                assert_eq!(logged, expected, "{topic} [{k}] {}", column.name);
            }
        }
    }
}
