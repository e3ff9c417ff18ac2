//! A run's time series file in the format asked for: `timeseries.csv` (the default) or
//! `timeseries.parquet` (`--format parquet`), both written atomically.

use std::path::Path;

use rover_sim::Snapshot;

use crate::columnar::{ParquetTimeseriesWriter, scenario_metadata};
use crate::output::{RowLayout, TimeseriesWriter};
use crate::run::RunObserver;
use crate::{FrictionKind, Scenario, ScenarioError};

/// The format of the time series and tables a command writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Format {
    /// CSV (`timeseries.csv`; tables `sweep.csv`, `samples.csv`).
    #[default]
    Csv,
    /// Apache Parquet: `timeseries.parquet` instead of the CSV time series, and the tables
    /// as `.parquet` beside their CSV files.
    Parquet,
}

impl Format {
    /// `csv` or `parquet`.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "csv" => Some(Self::Csv),
            "parquet" => Some(Self::Parquet),
            _ => None,
        }
    }

    /// The files' extension: `csv` or `parquet`.
    #[must_use]
    pub fn extension(self) -> &'static str {
        match self {
            Self::Csv => "csv",
            Self::Parquet => "parquet",
        }
    }

    /// The file name of a run's time series.
    #[must_use]
    pub fn timeseries_name(self) -> &'static str {
        match self {
            Self::Csv => "timeseries.csv",
            Self::Parquet => "timeseries.parquet",
        }
    }
}

/// The time series of one run, being written.
#[derive(Debug)]
pub enum SeriesFile {
    /// `timeseries.csv`.
    Csv(TimeseriesWriter),
    /// `timeseries.parquet`, with the scenario and its hash in its metadata.
    Parquet(Box<ParquetTimeseriesWriter>),
}

impl SeriesFile {
    /// Starts `path` in `format`; a Parquet file carries `scenario` (as TOML) and the hash of
    /// the scenario and friction model.
    ///
    /// # Errors
    /// [`ScenarioError::Io`], and as [`crate::to_toml`].
    pub fn create(path: &Path, format: Format, scenario: &Scenario, kind: FrictionKind) -> Result<Self, ScenarioError> {
        match format {
            Format::Csv => TimeseriesWriter::create(path).map(Self::Csv),
            Format::Parquet => {
                let metadata = scenario_metadata(&crate::to_toml(scenario)?, kind);
                ParquetTimeseriesWriter::create(path, &metadata).map(|w| Self::Parquet(Box::new(w)))
            }
        }
    }

    /// Completes the file (renames it into place).
    ///
    /// # Errors
    /// [`ScenarioError::Io`].
    pub fn finish(self) -> Result<(), ScenarioError> {
        match self {
            Self::Csv(writer) => writer.finish(),
            Self::Parquet(writer) => writer.finish(),
        }
    }
}

impl RunObserver for SeriesFile {
    fn start(&mut self, layout: &RowLayout) -> Result<(), ScenarioError> {
        match self {
            Self::Csv(writer) => writer.start(layout),
            Self::Parquet(writer) => writer.start(layout),
        }
    }

    fn record(&mut self, snapshot: &Snapshot) -> Result<(), ScenarioError> {
        match self {
            Self::Csv(writer) => writer.record(snapshot),
            Self::Parquet(writer) => writer.record(snapshot),
        }
    }
}
