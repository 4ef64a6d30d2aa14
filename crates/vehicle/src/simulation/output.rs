//! Writing a run: CSV of the time series, and MCAP with one JSON-schema channel per signal group.

use std::io::Write;
use std::path::Path;

use serde::ser::{Serialize, SerializeMap, Serializer};
use telemetry::{McapLogger, TelemetryError, number_object_schema};

use super::Record;

/// Writes every column of `record` as CSV (header `name [unit]`, one row per sample) to `path`.
pub fn write_csv(record: &Record, path: &Path) -> std::io::Result<()> {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    let header: Vec<String> =
        record.columns().iter().map(|c| format!("{} [{}]", c.name, c.unit)).collect();
    writeln!(out, "{}", header.join(","))?;
    let width = record.columns().len();
    let mut line = String::with_capacity(24 * width);
    for n in 0..record.len() {
        line.clear();
        for i in 0..width {
            if i > 0 {
                line.push(',');
            }
            let value = record.column_at(i)[n];
            if i == 0 {
                line.push_str(&format!("{value:.6}"));
            } else {
                line.push_str(&format!("{value:.9e}"));
            }
        }
        writeln!(out, "{line}")?;
    }
    out.flush()
}

/// One MCAP message: the group's columns at one sample, as a flat JSON object.
struct Row<'a> {
    record: &'a Record,
    columns: &'a [usize],
    sample: usize,
}

impl Serialize for Row<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.columns.len()))?;
        for &i in self.columns {
            map.serialize_entry(
                &self.record.columns()[i].name,
                &self.record.column_at(i)[self.sample],
            )?;
        }
        map.end()
    }
}

/// Writes `record` to an MCAP file at `path`: channels `/<prefix>/carbody`, `/trucks`,
/// `/wheelsets`, `/floor`, `/dampers` (JSON schema, one field per signal with its unit as
/// description; log time = simulated time in ns). Returns the number of messages written.
pub fn write_mcap(record: &Record, prefix: &str, path: &Path) -> Result<u64, TelemetryError> {
    let mut logger = McapLogger::create(path)?;
    let mut groups: Vec<(&'static str, Vec<usize>)> = Vec::new();
    for (i, column) in record.columns().iter().enumerate() {
        if column.group == "time" {
            continue;
        }
        match groups.iter_mut().find(|(g, _)| *g == column.group) {
            Some((_, members)) => members.push(i),
            None => groups.push((column.group, vec![i])),
        }
    }
    let mut channels = Vec::with_capacity(groups.len());
    for (group, members) in &groups {
        let fields: Vec<(&str, &str)> = members
            .iter()
            .map(|&i| (record.columns()[i].name.as_str(), record.columns()[i].unit))
            .collect();
        let title = format!("mrtrain.{group}");
        let schema = number_object_schema(&title, &fields);
        channels.push(logger.add_channel(&format!("/{prefix}/{group}"), &title, &schema)?);
    }
    for sample in 0..record.len() {
        let time_ns = (record.time()[sample] * 1e9).round() as u64;
        for ((_, members), &channel) in groups.iter().zip(&channels) {
            let row = Row { record, columns: members, sample };
            logger.write(channel, time_ns, time_ns, &row)?;
        }
    }
    logger.finish()
}
