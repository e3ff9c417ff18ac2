//! `timeseries.csv`, written on a thread of its own: the run copies each row's numbers into
//! a batch and goes on integrating, while the writer formats the batches and writes them.
//! Formatting (shortest round-trip digits for every number) costs more than the straight
//! line's integration, so the two overlap instead of adding up, and the file is synced
//! ahead as it grows, so that the sync at the end waits for less
//! (docs/performance.md, "Writing the time series"). The bytes are the same as formatting
//! in line.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use rover_sim::Snapshot;

use crate::ScenarioError;
use crate::output::{AtomicFile, RowLayout, extend_row, io_error, push_number, timeseries_header};
use crate::run::RunObserver;

/// Rows per batch handed to the writer: large enough that the hand-over costs nothing
/// per row, small enough that the writer starts early.
const BATCH_ROWS: usize = 256;
/// Batches in flight: the run waits for the writer beyond this (memory stays bounded).
const IN_FLIGHT: usize = 4;

/// What the run hands to the writer.
enum Message {
    /// The header line (without its newline).
    Header(String),
    /// Whole rows of `columns` numbers each.
    Rows { values: Vec<f64>, columns: usize },
}

/// Writes one CSV row per control instant, formatted on a thread of its own.
#[derive(Debug)]
pub struct TimeseriesWriter {
    target: PathBuf,
    sinkage: bool,
    columns: usize,
    batch: Vec<f64>,
    to_writer: Option<SyncSender<Message>>,
    recycled: Receiver<Vec<f64>>,
    writer: Option<JoinHandle<Result<AtomicFile, ScenarioError>>>,
}

impl TimeseriesWriter {
    /// Starts `path` (not visible under that name until [`TimeseriesWriter::finish`]).
    ///
    /// # Errors
    /// [`ScenarioError::Io`].
    pub fn create(path: &Path) -> Result<Self, ScenarioError> {
        let file = AtomicFile::create(path)?;
        let (to_writer, messages) = sync_channel::<Message>(IN_FLIGHT);
        let (give_back, recycled) = sync_channel::<Vec<f64>>(IN_FLIGHT + 2);
        let target = path.to_path_buf();
        let writer = std::thread::Builder::new()
            .name("timeseries.csv".into())
            .spawn(move || write_batches(file, &messages, &give_back))
            .map_err(|e| io_error(&target, e))?;
        Ok(Self {
            target,
            sinkage: false,
            columns: 0,
            batch: Vec::new(),
            to_writer: Some(to_writer),
            recycled,
            writer: Some(writer),
        })
    }

    /// Completes the file: the last rows written, synced and renamed into place.
    ///
    /// # Errors
    /// [`ScenarioError::Io`].
    pub fn finish(mut self) -> Result<(), ScenarioError> {
        self.send_batch()?;
        self.join()?.commit()
    }

    /// Hands the rows collected so far to the writer.
    fn send_batch(&mut self) -> Result<(), ScenarioError> {
        if self.batch.is_empty() {
            return Ok(());
        }
        // A buffer the writer is done with, or a new one while the pool fills up.
        let next = self.recycled.try_recv().unwrap_or_else(|_| Vec::with_capacity(self.batch.capacity()));
        let values = std::mem::replace(&mut self.batch, next);
        self.send(Message::Rows { values, columns: self.columns })
    }

    fn send(&mut self, message: Message) -> Result<(), ScenarioError> {
        let sent = self.to_writer.as_ref().is_some_and(|to_writer| to_writer.send(message).is_ok());
        if sent {
            Ok(())
        } else {
            // The writer stopped: its error says why.
            Err(self
                .join()
                .err()
                .unwrap_or_else(|| io_error(&self.target, std::io::Error::other("the writer stopped"))))
        }
    }

    /// Closes the channel and waits for the writer, which gives the file back.
    fn join(&mut self) -> Result<AtomicFile, ScenarioError> {
        self.to_writer = None;
        let writer =
            self.writer.take().ok_or_else(|| io_error(&self.target, std::io::Error::other("already finished")))?;
        writer.join().unwrap_or_else(|_| Err(io_error(&self.target, std::io::Error::other("the writer panicked"))))
    }
}

/// Dropped before [`TimeseriesWriter::finish`] (an error, an interruption): the writer is
/// stopped and its temporary file removed before this returns.
impl Drop for TimeseriesWriter {
    fn drop(&mut self) {
        if self.writer.is_some() {
            let _ = self.join();
        }
    }
}

impl RunObserver for TimeseriesWriter {
    fn start(&mut self, layout: &RowLayout) -> Result<(), ScenarioError> {
        self.sinkage = layout.sinkage;
        let header = timeseries_header(layout);
        self.columns = header.split(',').count();
        self.batch = Vec::with_capacity(BATCH_ROWS * self.columns);
        self.send(Message::Header(header))
    }

    fn record(&mut self, s: &Snapshot) -> Result<(), ScenarioError> {
        extend_row(s, self.sinkage, &mut self.batch);
        if self.batch.len() >= BATCH_ROWS * self.columns {
            self.send_batch()?;
        }
        Ok(())
    }
}

/// The writer thread: formats each batch into lines and writes them, then gives the file
/// back (uncommitted) when the run closes the channel.
fn write_batches(
    mut file: AtomicFile,
    messages: &Receiver<Message>,
    give_back: &SyncSender<Vec<f64>>,
) -> Result<AtomicFile, ScenarioError> {
    let mut text = String::with_capacity(1 << 16);
    for message in messages {
        text.clear();
        match message {
            Message::Header(header) => {
                text.push_str(&header);
                text.push('\n');
                write(&mut file, &text)?;
            }
            Message::Rows { values, columns } => {
                for row in values.chunks_exact(columns) {
                    for (index, &value) in row.iter().enumerate() {
                        if index > 0 {
                            text.push(',');
                        }
                        push_number(&mut text, value);
                    }
                    text.push('\n');
                }
                write(&mut file, &text)?;
                file.sync_ahead();
                let mut values = values;
                values.clear();
                // The run may have finished and stopped taking buffers back.
                let _ = give_back.try_send(values);
            }
        }
    }
    Ok(file)
}

fn write(file: &mut AtomicFile, text: &str) -> Result<(), ScenarioError> {
    file.write_all(text.as_bytes()).map_err(|e| io_error(file.target(), e))
}

#[cfg(test)]
mod tests {
    use rover_sim::WheelSnapshot;

    use super::*;
    use crate::output::for_each_value;

    fn snapshot(n: usize) -> Snapshot {
        // Numbers of every size and sign, and the halfway ties `push_number` special-cases.
        let x = (n as f64 + 0.1) * if n.is_multiple_of(2) { 1e-7 } else { -3.3e5 };
        // Every wheel field different, in every wheel, so that the order is checked.
        let wheel = |k: usize| {
            let field = |j: usize| x + (10 * k + j) as f64;
            let mut wheel =
                WheelSnapshot { voltage: field(0), current: 1.0 / (n as f64 + 1.0), omega: -0.0, ..Default::default() };
            let c = &mut wheel.contact;
            [c.u_wc, c.v_wc, c.u_tan, c.slip_x, c.slip_y] = [field(1), field(2), field(3), field(4), field(5)];
            [c.force_x, c.force_y, c.load, c.sinkage] = [field(6), field(7), field(8), field(9)];
            wheel
        };
        Snapshot {
            t: n as f64 * 0.01,
            eta: std::array::from_fn(|j| x * (j + 1) as f64),
            nu: [5e-324, 1e300, x, 0.3, 9007199254740993.0, 2.5e-5],
            wheels: (0..4).map(wheel).collect(),
            ..Default::default()
        }
    }

    #[test]
    fn the_file_is_the_rows_formatted_in_line_and_nothing_is_left_when_dropped() {
        let dir = std::env::temp_dir().join(format!("rover-timeseries-csv-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let rows = 3 * BATCH_ROWS + 17;
        let path = dir.join("timeseries.csv");
        let mut layout = RowLayout { wheels: 4, sinkage: false };
        for sinkage in [false, true] {
            layout.sinkage = sinkage;
            let mut writer = TimeseriesWriter::create(&path).unwrap();
            writer.start(&layout).unwrap();
            let mut expected = format!("{}\n", timeseries_header(&layout));
            for n in 0..rows {
                let s = snapshot(n);
                writer.record(&s).unwrap();
                let mut line = String::new();
                for_each_value(&s, sinkage, |index, value| {
                    if index > 0 {
                        line.push(',');
                    }
                    push_number(&mut line, value);
                });
                expected.push_str(&line);
                expected.push('\n');
            }
            assert!(!path.exists(), "not visible before finish");
            writer.finish().unwrap();
            assert_eq!(std::fs::read_to_string(&path).unwrap(), expected, "sinkage {sinkage}");
            std::fs::remove_file(&path).unwrap();
        }
        // An interrupted run: dropped before finish, it leaves neither file nor temporary.
        let mut writer = TimeseriesWriter::create(&path).unwrap();
        writer.start(&layout).unwrap();
        for n in 0..rows {
            writer.record(&snapshot(n)).unwrap();
        }
        drop(writer);
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
