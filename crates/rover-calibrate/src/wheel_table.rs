//! Single-wheel test tables: one row per test, the wheel's slip, skid angle and load, and
//! the forces measured.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::CalibrateError;
use crate::csv::Table;

/// The columns a table must have.
pub const REQUIRED_COLUMNS: [&str; 3] = ["slip", "load_n", "drawbar_pull_n"];
/// The columns read when present (`skid_angle_deg` is 0 when absent: a straight-ahead table).
pub const OPTIONAL_COLUMNS: [&str; 4] = ["skid_angle_deg", "lateral_force_n", "torque_nm", "sinkage_m"];

/// One test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WheelTest {
    /// The line of the file it came from (from 1).
    pub line: usize,
    /// Longitudinal slip `s = (r omega - v) / max(r omega, v)`, in [-1, 1].
    pub slip: f64,
    /// Skid angle `beta` (deg), `tan(beta) = v_y / v_x`, in (-90, 90).
    pub skid_angle_deg: f64,
    /// Vertical load (N), > 0.
    pub load_n: f64,
    /// Drawbar pull (N), positive forward.
    pub drawbar_pull_n: f64,
    /// Lateral force (N), positive to the wheel's right, if measured.
    pub lateral_force_n: Option<f64>,
    /// Wheel torque (N m), if measured.
    pub torque_nm: Option<f64>,
    /// Sinkage (m), if measured.
    pub sinkage_m: Option<f64>,
}

impl WheelTest {
    /// The longitudinal coefficient measured, drawbar pull over load.
    #[must_use]
    pub fn mu_x(&self) -> f64 {
        self.drawbar_pull_n / self.load_n
    }

    /// The lateral coefficient measured, lateral force over load, if measured.
    #[must_use]
    pub fn mu_y(&self) -> Option<f64> {
        self.lateral_force_n.map(|f| f / self.load_n)
    }
}

/// A table of tests.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WheelTable {
    /// The file's name.
    pub file: String,
    /// The tests, in file order.
    pub tests: Vec<WheelTest>,
    /// Whether any test has a lateral force (then the lateral coefficient is fitted too).
    pub has_lateral: bool,
}

impl WheelTable {
    /// Reads the table at `path`.
    ///
    /// # Errors
    /// [`CalibrateError`] naming the file, line and column: a missing required column, a
    /// cell that is not a finite number, a slip outside [-1, 1], a load not positive, a skid
    /// angle outside (-90, 90).
    pub fn read(path: &Path) -> Result<Self, CalibrateError> {
        Self::from_table(&Table::read(path)?)
    }

    /// Parses a table from `text`, named `file` in errors.
    ///
    /// # Errors
    /// As [`WheelTable::read`].
    pub fn parse(text: &str, file: &str) -> Result<Self, CalibrateError> {
        Self::from_table(&Table::parse(text, file)?)
    }

    fn from_table(table: &Table) -> Result<Self, CalibrateError> {
        let [slip, load, pull] = REQUIRED_COLUMNS.map(|c| table.required(c));
        let (slip, load, pull) = (slip?, load?, pull?);
        let [skid, lateral, torque, sinkage] = OPTIONAL_COLUMNS.map(|c| table.column(c));
        let optional = |row: usize, column: Option<usize>| column.and_then(|c| table.rows[row].1[c]);
        let mut tests = Vec::with_capacity(table.rows.len());
        for row in 0..table.rows.len() {
            let test = WheelTest {
                line: table.rows[row].0,
                slip: table.value(row, slip)?,
                skid_angle_deg: match skid {
                    Some(c) => table.value(row, c)?,
                    None => 0.0,
                },
                load_n: table.value(row, load)?,
                drawbar_pull_n: table.value(row, pull)?,
                lateral_force_n: optional(row, lateral),
                torque_nm: optional(row, torque),
                sinkage_m: optional(row, sinkage),
            };
            if !(-1.0..=1.0).contains(&test.slip) {
                return Err(table.error(row, slip, format!("a slip must lie in [-1, 1], got {}", test.slip)));
            }
            if test.load_n <= 0.0 {
                return Err(table.error(row, load, format!("a load must be greater than 0, got {}", test.load_n)));
            }
            if let Some(c) = skid
                && test.skid_angle_deg.abs() >= 90.0
            {
                return Err(table.error(row, c, format!("must lie in (-90, 90) degrees, got {}", test.skid_angle_deg)));
            }
            tests.push(test);
        }
        let has_lateral = tests.iter().any(|t| t.lateral_force_n.is_some());
        Ok(Self { file: table.file.clone(), tests, has_lateral })
    }

    /// The table split deterministically into (fitted, held out): `round(fraction n)` tests
    /// held out, the first of a keyed shuffle of the rows (SplitMix64 of the seed and the
    /// row index), each part in file order.
    #[must_use]
    pub fn split(&self, fraction: f64, seed: u64) -> (Self, Self) {
        let n = self.tests.len();
        let held = ((fraction.clamp(0.0, 1.0) * n as f64).round() as usize).min(n.saturating_sub(1));
        let mut order: Vec<(u64, usize)> = (0..n).map(|i| (splitmix64(seed ^ splitmix64(i as u64)), i)).collect();
        order.sort_unstable();
        let mut out = vec![false; n];
        for &(_, i) in order.iter().take(held) {
            out[i] = true;
        }
        let part = |keep: bool| {
            let tests: Vec<WheelTest> =
                self.tests.iter().zip(&out).filter(|(_, o)| **o == keep).map(|(t, _)| *t).collect();
            let has_lateral = tests.iter().any(|t| t.lateral_force_n.is_some());
            Self { file: self.file.clone(), tests, has_lateral }
        };
        (part(false), part(true))
    }
}

/// Steele, Lea and Flood's SplitMix64 finaliser (2014).
fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
