//! The measurement files' common form: `#` comment lines, one header line of column names,
//! then one row of comma-separated numbers per line. An empty cell is a missing value; any
//! other cell must parse as a finite number.

use crate::CalibrateError;

/// A file read into named numeric columns.
#[derive(Debug, Clone)]
pub(crate) struct Table {
    /// The file's name, for messages.
    pub file: String,
    /// The column names, as written (trimmed).
    pub header: Vec<String>,
    /// Each data row: its line number (from 1) and its cells (`None` for an empty cell).
    pub rows: Vec<(usize, Vec<Option<f64>>)>,
}

impl Table {
    /// Parses `text` (named `file` in errors).
    pub fn parse(text: &str, file: &str) -> Result<Self, CalibrateError> {
        let mut header: Option<Vec<String>> = None;
        let mut rows = Vec::new();
        for (index, raw) in text.lines().enumerate() {
            let line = index + 1;
            let trimmed = raw.trim();
            if trimmed.is_empty() || trimmed.starts_with('#') {
                continue;
            }
            let Some(names) = &header else {
                header = Some(trimmed.split(',').map(|c| c.trim().to_string()).collect());
                continue;
            };
            let cells: Vec<&str> = trimmed.split(',').map(str::trim).collect();
            if cells.len() != names.len() {
                return Err(CalibrateError::Value {
                    file: file.into(),
                    line,
                    column: names.last().cloned().unwrap_or_default(),
                    message: format!("{} cells where the header has {} columns", cells.len(), names.len()),
                });
            }
            let mut values = Vec::with_capacity(cells.len());
            for (cell, name) in cells.iter().zip(names) {
                if cell.is_empty() {
                    values.push(None);
                    continue;
                }
                match cell.parse::<f64>() {
                    Ok(v) if v.is_finite() => values.push(Some(v)),
                    _ => {
                        return Err(CalibrateError::Value {
                            file: file.into(),
                            line,
                            column: name.clone(),
                            message: format!("must be a finite number, got `{cell}`"),
                        });
                    }
                }
            }
            rows.push((line, values));
        }
        let header = header.ok_or_else(|| CalibrateError::Empty {
            file: file.into(),
            message: "no header line (the column names, comma separated)".into(),
        })?;
        if rows.is_empty() {
            return Err(CalibrateError::Empty { file: file.into(), message: "no data rows after the header".into() });
        }
        Ok(Self { file: file.into(), header, rows })
    }

    /// Reads and parses the file at `path`.
    pub fn read(path: &std::path::Path) -> Result<Self, CalibrateError> {
        let file = path.display().to_string();
        let text =
            std::fs::read_to_string(path).map_err(|source| CalibrateError::Read { file: file.clone(), source })?;
        Self::parse(&text, &file)
    }

    /// The index of column `name`, if present.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The index of the required column `name`.
    pub fn required(&self, name: &str) -> Result<usize, CalibrateError> {
        self.column(name).ok_or_else(|| CalibrateError::MissingColumn {
            file: self.file.clone(),
            column: name.into(),
            header: self.header.join(", "),
        })
    }

    /// The value of column `column` in row `row`, which must be present.
    pub fn value(&self, row: usize, column: usize) -> Result<f64, CalibrateError> {
        let (line, cells) = &self.rows[row];
        cells[column].ok_or_else(|| CalibrateError::Value {
            file: self.file.clone(),
            line: *line,
            column: self.header[column].clone(),
            message: "empty, but this column needs a value in every row".into(),
        })
    }

    /// A value error at row `row`, column `column`.
    pub fn error(&self, row: usize, column: usize, message: impl Into<String>) -> CalibrateError {
        CalibrateError::Value {
            file: self.file.clone(),
            line: self.rows[row].0,
            column: self.header[column].clone(),
            message: message.into(),
        }
    }
}
