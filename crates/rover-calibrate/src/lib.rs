//! Calibration from measurements (docs/calibration.md): the parameters of a tyre model from
//! a single-wheel test table, or any numeric fields of a scenario from a drive log, by
//! bounded Levenberg-Marquardt from a Latin-hypercube multi-start, with standard errors,
//! 95 % intervals, the correlation matrix and AIC/BIC for ranking models.
//!
//! ```
//! use rover_calibrate::{FitOptions, TyreFitSpec, WheelTable, fit_tyre};
//!
//! // Drawbar pull over load from a linear tyre, slope 10, saturating at 0.6.
//! let mut text = String::from("slip,load_n,drawbar_pull_n\n");
//! for k in 0..20 {
//!     let s = -0.5 + 0.05 * f64::from(k);
//!     text += &format!("{s},20,{}\n", 20.0 * (10.0 * s).clamp(-0.6, 0.6));
//! }
//! let table = WheelTable::parse(&text, "example.csv").unwrap();
//! let spec = TyreFitSpec::new("linear", &[], &[], false).unwrap();
//! let fitted = fit_tyre(&spec, &table, None, &FitOptions::default()).unwrap();
//! let slope = &fitted.fit.parameters[0];
//! assert!((slope.estimate - 10.0).abs() < 1e-6);
//! assert!(fitted.fit.converged);
//! ```

mod csv;
pub mod drive_log;
mod error;
pub mod fit;
pub mod log_compare;
pub mod soil_fit;
pub mod stats;
pub mod tyre_fit;
pub mod wheel_table;

pub use drive_log::{DriveLog, LogFit, LogProblem, fit_log, refit_log};
pub use error::CalibrateError;
pub use fit::{Estimate, Fit, FitOptions, Parameter, Residuals, fit};
pub use soil_fit::{SoilFit, SoilFitSpec, fit_soil};
pub use tyre_fit::{RankedModel, TyreFit, TyreFitSpec, fit_tyre, rank, rank_fits};
pub use wheel_table::{WheelTable, WheelTest};
