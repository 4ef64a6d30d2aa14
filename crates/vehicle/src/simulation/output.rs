//! Writing a run: CSV of the time series, and MCAP with one JSON-schema channel per signal group.

use std::io::Write;
use std::path::Path;

use serde::ser::{Serialize, SerializeMap, Serializer};
use telemetry::{McapLogger, TelemetryError, number_object_schema};

use super::Record;
use super::record::{Column, RowSink, WIDTH};

/// Writes every column of `record` as CSV (header `name [unit]`, one row per sample) to `path`.
pub fn write_csv(record: &Record, path: &Path) -> std::io::Result<()> {
    let mut csv = CsvRows::create(path)?;
    for n in 0..record.len() {
        csv.push(&record.row(n));
    }
    csv.finish()
}

/// 15-DOF rows streamed to a CSV file as the run makes them: header `name [unit]` of
/// [`super::Record::columns`], time with 6 decimals, every other value as `{:.9e}`. The first
/// write error is kept and returned by [`CsvRows::finish`] (later rows are dropped).
pub struct CsvRows {
    out: std::io::BufWriter<std::fs::File>,
    line: String,
    error: Option<std::io::Error>,
}

impl CsvRows {
    /// Creates `path` and writes the header.
    pub fn create(path: &Path) -> std::io::Result<Self> {
        let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
        writeln!(out, "{}", csv_header(&super::record::columns()))?;
        Ok(Self { out, line: String::with_capacity(24 * WIDTH), error: None })
    }

    /// Flushes the file; the first error of any write, if one failed.
    pub fn finish(mut self) -> std::io::Result<()> {
        match self.error.take() {
            Some(error) => Err(error),
            None => self.out.flush(),
        }
    }
}

impl RowSink for CsvRows {
    fn push(&mut self, row: &[f64; WIDTH]) {
        if self.error.is_some() {
            return;
        }
        csv_line(&mut self.line, row);
        if let Err(error) = writeln!(self.out, "{}", self.line) {
            self.error = Some(error);
        }
    }
}

/// The CSV header of `columns`: `name [unit]`, comma-separated.
pub(super) fn csv_header(columns: &[Column]) -> String {
    let header: Vec<String> = columns.iter().map(|c| format!("{} [{}]", c.name, c.unit)).collect();
    header.join(",")
}

/// One CSV line of `row` into `line` (cleared first, no newline): the first value (the time, s)
/// with 6 decimals, every other as `{:.9e}`.
pub(super) fn csv_line(line: &mut String, row: &[f64]) {
    line.clear();
    for (i, value) in row.iter().enumerate() {
        if i > 0 {
            line.push(',');
        }
        if i == 0 {
            line.push_str(&format!("{value:.6}"));
        } else {
            line.push_str(&format!("{value:.9e}"));
        }
    }
}

/// One MCAP message: a group's columns of one row, as a flat JSON object.
struct GroupRow<'a> {
    names: &'a [String],
    columns: &'a [usize],
    row: &'a [f64],
}

impl Serialize for GroupRow<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.columns.len()))?;
        for &i in self.columns {
            map.serialize_entry(&self.names[i], &self.row[i])?;
        }
        map.end()
    }
}

/// Rows of a run streamed to an MCAP file as the run makes them, one channel per signal group of
/// its columns: for the 15-DOF ([`McapRows::create`]) `/<prefix>/carbody`, `/trucks`,
/// `/wheelsets`, `/floor`, `/dampers`; for the quarter car
/// ([`super::QuarterCarResult::write_mcap`]) `/<prefix>/quarter_car`, `/damper` (JSON schema, one
/// field per signal with its unit as description; log time = simulated time in ns). The logger
/// writes bounded chunks, so memory does not grow with the run. The first write error is kept
/// and returned by [`McapRows::finish`].
pub struct McapRows {
    logger: McapLogger,
    names: Vec<String>,
    /// Per channel, the row's column indices.
    groups: Vec<(telemetry::ChannelId, Vec<usize>)>,
    /// The column of the time, s.
    time: usize,
    error: Option<TelemetryError>,
}

impl McapRows {
    /// Creates `path` with one channel per signal group of the 15-DOF record under `/<prefix>/`.
    pub fn create(path: &Path, prefix: &str) -> Result<Self, TelemetryError> {
        Self::with_columns(path, prefix, super::record::columns())
    }

    /// Creates `path` with one channel per group of `columns` under `/<prefix>/`; the column of
    /// group `time` (s) is each message's log time, not a field.
    pub fn with_columns(
        path: &Path,
        prefix: &str,
        columns: Vec<Column>,
    ) -> Result<Self, TelemetryError> {
        let time = columns.iter().position(|c| c.group == "time").unwrap_or(0);
        let mut logger = McapLogger::create(path)?;
        let mut members: Vec<(&'static str, Vec<usize>)> = Vec::new();
        for (i, column) in columns.iter().enumerate() {
            if column.group == "time" {
                continue;
            }
            match members.iter_mut().find(|(g, _)| *g == column.group) {
                Some((_, m)) => m.push(i),
                None => members.push((column.group, vec![i])),
            }
        }
        let mut groups = Vec::with_capacity(members.len());
        for (group, indices) in members {
            let fields: Vec<(&str, &str)> =
                indices.iter().map(|&i| (columns[i].name.as_str(), columns[i].unit)).collect();
            let title = format!("mrtrain.{group}");
            let schema = number_object_schema(&title, &fields);
            groups.push((
                logger.add_channel(&format!("/{prefix}/{group}"), &title, &schema)?,
                indices,
            ));
        }
        let names = columns.into_iter().map(|c| c.name).collect();
        Ok(Self { logger, names, time, groups, error: None })
    }

    /// Finishes the file (summary and index); the number of messages written, or the first
    /// error of any write.
    pub fn finish(mut self) -> Result<u64, TelemetryError> {
        match self.error.take() {
            Some(error) => Err(error),
            None => self.logger.finish(),
        }
    }
}

impl RowSink for McapRows {
    fn push(&mut self, row: &[f64; WIDTH]) {
        self.push_row(row);
    }
}

impl McapRows {
    /// Writes one row: a message per channel. `row` holds a value per column, in the order of
    /// the columns the file was created with.
    pub fn push_row(&mut self, row: &[f64]) {
        if self.error.is_some() {
            return;
        }
        let time_ns = (row[self.time] * 1e9).round() as u64;
        for (channel, columns) in &self.groups {
            let message = GroupRow { names: &self.names, columns, row };
            if let Err(error) = self.logger.write(*channel, time_ns, time_ns, &message) {
                self.error = Some(error);
                return;
            }
        }
    }
}

/// Writes `record` to an MCAP file at `path` ([`McapRows`]). Returns the number of messages
/// written.
pub fn write_mcap(record: &Record, prefix: &str, path: &Path) -> Result<u64, TelemetryError> {
    let mut mcap = McapRows::create(path, prefix)?;
    for n in 0..record.len() {
        mcap.push(&record.row(n));
    }
    mcap.finish()
}
