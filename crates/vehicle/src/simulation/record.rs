//! The time series of a run: one column per signal, preallocated, filled without reallocation.

use crate::lateral::{DOFS, dof};

/// Damper names in frame order (`f_ll, f_lr, f_tl, f_tr`).
pub const DAMPER_NAMES: [&str; 4] = ["ll", "lr", "tl", "tr"];

/// Number of columns: time, 15 positions, 15 accelerations, 2 floor points, 4 × 5 damper signals,
/// 4 × 2 rails.
pub const WIDTH: usize = 1 + DOFS + DOFS + 2 + 4 * DAMPER_SIGNALS.len() + 4 * RAIL_SIDES.len();

/// The rails under each wheelset, in column order (`rail_left_w1`, `rail_right_w1`, … `w4`).
const RAIL_SIDES: [&str; 2] = ["left", "right"];

/// Per-damper signals in column order, with units.
const DAMPER_SIGNALS: [(&str, &str); 5] = [
    ("displacement", "m"),
    ("velocity", "m/s"),
    ("force", "N"),
    ("current", "A"),
    ("desired_force", "N"),
];

/// Column offsets inside a row (the order of [`Record::columns`]), for a [`RowSink`] that
/// reads a few columns of each row.
pub mod offset {
    use super::DOFS;
    /// Time.
    pub const TIME: usize = 0;
    /// First DOF position.
    pub const POSITION: usize = 1;
    /// First DOF acceleration.
    pub const ACCELERATION: usize = 1 + DOFS;
    /// Floor points over the leading / trailing truck centre.
    pub const FLOOR: usize = 1 + 2 * DOFS;
    /// First damper signal; damper d's signal s is at `DAMPER + 5 d + s`.
    pub const DAMPER: usize = 3 + 2 * DOFS;
    /// The rails under the wheelsets: wheelset j's (0..4) left rail at `RAIL + 2 j`, its right
    /// rail at `RAIL + 2 j + 1`.
    pub const RAIL: usize = DAMPER + 4 * 5;
}

/// What a column holds: its name (`y_c`, `a_phi_c`, `floor_leading_ay`, `ll_force`, …), unit and
/// the signal group (MCAP channel) it belongs to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Column {
    /// Column name, used in CSV headers, MCAP fields and the Python API.
    pub name: String,
    /// SI unit.
    pub unit: &'static str,
    /// Signal group: `time`, `carbody`, `trucks`, `wheelsets`, `floor`, `dampers` or `rails`.
    pub group: &'static str,
}

fn group_of(i: usize) -> &'static str {
    if i <= dof::BODY_ROLL {
        "carbody"
    } else if i <= dof::TRUCK_YAW[1] {
        "trucks"
    } else {
        "wheelsets"
    }
}

fn is_angle(i: usize) -> bool {
    dof::NAMES[i].starts_with("phi") || dof::NAMES[i].starts_with("theta")
}

/// The column layout of every 15-DOF record.
pub fn columns() -> Vec<Column> {
    let mut columns = vec![Column { name: "t".into(), unit: "s", group: "time" }];
    for (i, name) in dof::NAMES.iter().enumerate() {
        let unit = if is_angle(i) { "rad" } else { "m" };
        columns.push(Column { name: (*name).into(), unit, group: group_of(i) });
    }
    for (i, name) in dof::NAMES.iter().enumerate() {
        let unit = if is_angle(i) { "rad/s^2" } else { "m/s^2" };
        columns.push(Column { name: format!("a_{name}"), unit, group: group_of(i) });
    }
    for point in ["floor_leading_ay", "floor_trailing_ay"] {
        columns.push(Column { name: point.into(), unit: "m/s^2", group: "floor" });
    }
    for damper in DAMPER_NAMES {
        for (signal, unit) in DAMPER_SIGNALS {
            columns.push(Column { name: format!("{damper}_{signal}"), unit, group: "dampers" });
        }
    }
    for wheelset in 1..=4 {
        for side in RAIL_SIDES {
            columns.push(Column {
                name: format!("rail_{side}_w{wheelset}"),
                unit: "m",
                group: "rails",
            });
        }
    }
    debug_assert_eq!(columns.len(), WIDTH);
    columns
}

/// A run's time series: the columns of [`Record::columns`] × samples.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    columns: Vec<Column>,
    data: Vec<Vec<f64>>,
}

/// Rows a [`Recorder`] collects before moving them into the columns.
const BLOCK: usize = 64;

/// Builds a [`Record`] row by row without reallocating: rows are gathered column by column in a
/// small block (`BLOCK` rows, 27 KB, cache-resident), and each full block is appended to the
/// columns in one contiguous copy per column — instead of one checked push per value.
pub(crate) struct Recorder {
    data: Vec<Vec<f64>>,
    /// The rows not yet in `data`: `block[column][row]`.
    block: [[f64; BLOCK]; WIDTH],
    rows_in_block: usize,
}

impl Recorder {
    /// An empty recorder with room for `samples` rows.
    pub(crate) fn with_capacity(samples: usize) -> Self {
        Self {
            data: (0..WIDTH).map(|_| Vec::with_capacity(samples)).collect(),
            block: [[0.0; BLOCK]; WIDTH],
            rows_in_block: 0,
        }
    }
}

/// Where the rows of a 15-DOF run go, one row of [`Record::columns`] per plant step: into memory
/// (the recorder of a [`Record`]), to a file as they come ([`crate::simulation::CsvRows`]), into online
/// statistics ([`crate::simulation::SummaryRows`]), or several of these (a tuple).
pub trait RowSink {
    /// Takes one row.
    fn push(&mut self, row: &[f64; WIDTH]);
}

/// No sink: the rows are dropped (a run summarised online only).
impl RowSink for () {
    #[inline(always)]
    fn push(&mut self, _: &[f64; WIDTH]) {}
}

impl<A: RowSink, B: RowSink> RowSink for (A, B) {
    #[inline(always)]
    fn push(&mut self, row: &[f64; WIDTH]) {
        self.0.push(row);
        self.1.push(row);
    }
}

impl<S: RowSink> RowSink for Option<S> {
    #[inline(always)]
    fn push(&mut self, row: &[f64; WIDTH]) {
        if let Some(sink) = self {
            sink.push(row);
        }
    }
}

impl RowSink for Recorder {
    /// Appends one row.
    #[inline]
    fn push(&mut self, row: &[f64; WIDTH]) {
        let r = self.rows_in_block;
        for (column, &value) in self.block.iter_mut().zip(row) {
            column[r] = value;
        }
        self.rows_in_block += 1;
        if self.rows_in_block == BLOCK {
            self.flush();
        }
    }
}

impl Recorder {
    fn flush(&mut self) {
        let rows = self.rows_in_block;
        for (column, block) in self.data.iter_mut().zip(self.block.iter()) {
            column.extend_from_slice(&block[..rows]);
        }
        self.rows_in_block = 0;
    }

    /// The finished record.
    pub(crate) fn finish(mut self) -> Record {
        self.flush();
        Record { columns: columns(), data: self.data }
    }
}

impl Record {
    /// The column descriptions, in order.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.data[0].len()
    }

    /// Whether the record has no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The samples of column `name`, if it exists.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns.iter().position(|c| c.name == name).map(|i| self.data[i].as_slice())
    }

    /// The samples of column `index` (in [`Record::columns`] order).
    pub fn column_at(&self, index: usize) -> &[f64] {
        &self.data[index]
    }

    /// Sample times, s.
    pub fn time(&self) -> &[f64] {
        &self.data[offset::TIME]
    }

    /// Acceleration of DOF `i` ([`dof`]), m/s² or rad/s².
    pub fn acceleration(&self, i: usize) -> &[f64] {
        &self.data[offset::ACCELERATION + i]
    }

    /// Position of DOF `i` ([`dof`]), m or rad.
    pub fn position(&self, i: usize) -> &[f64] {
        &self.data[offset::POSITION + i]
    }

    /// Lateral acceleration at the floor point over truck `truck` (0 leading, 1 trailing), m/s².
    pub fn floor_acceleration(&self, truck: usize) -> &[f64] {
        &self.data[offset::FLOOR + truck]
    }

    /// Row `n` (sample `n` of every column, in [`Record::columns`] order).
    pub fn row(&self, n: usize) -> [f64; WIDTH] {
        core::array::from_fn(|i| self.data[i][n])
    }

    /// Damper `damper` (0..4 = ll, lr, tl, tr) signal `signal` (0 displacement m, 1 velocity
    /// m/s, 2 force N, 3 current A, 4 desired force N).
    pub fn damper(&self, damper: usize, signal: usize) -> &[f64] {
        &self.data[offset::DAMPER + DAMPER_SIGNALS.len() * damper + signal]
    }

    /// Lateral position of the left (`side` 0) or right (1) rail under wheelset `wheelset`
    /// (0..4, leading first) at each sample time, m: the track input the run saw.
    pub fn rail(&self, wheelset: usize, side: usize) -> &[f64] {
        &self.data[offset::RAIL + RAIL_SIDES.len() * wheelset + side]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows pushed one by one come out as columns in order, across full blocks and a partial one.
    #[test]
    fn recorder_transposes_rows_into_columns() {
        let rows = 2 * BLOCK + 7;
        let mut recorder = Recorder::with_capacity(rows);
        for n in 0..rows {
            recorder.push(&core::array::from_fn(|c| (1000 * n + c) as f64));
        }
        let record = recorder.finish();
        assert_eq!(record.len(), rows);
        for c in 0..WIDTH {
            let expected: Vec<f64> = (0..rows).map(|n| (1000 * n + c) as f64).collect();
            assert_eq!(record.column_at(c), expected.as_slice(), "column {c}");
        }
        assert!(Recorder::with_capacity(0).finish().is_empty());
    }
}
