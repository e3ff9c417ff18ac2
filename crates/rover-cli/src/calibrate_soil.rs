//! `rover calibrate --wheel-table FILE --soil NAME`: a soil's parameters fitted to a
//! single-wheel table through the rigid-wheel terramechanics.

use std::path::Path;
use std::process::ExitCode;

use rover_calibrate::soil_fit::SoilChannel;
use rover_calibrate::{CalibrateError, SoilFitSpec, WheelTable, fit_soil};
use rover_scenarios::output::{write_json, write_text};
use rover_terramechanics::{SoilParams, SoilWheel};
use serde::Serialize;

use crate::calibrate_cmd::{
    CalibrateArgs, NOT_CONVERGED, check_out, invalid, options, parse_free, parse_pair, report_error, write_error,
};
use crate::calibrate_log::FitOut;

/// `estimates.json` of a soil fit.
#[derive(Debug, Serialize)]
struct SoilEstimates<'a> {
    kind: &'static str,
    data: &'a str,
    soil_start: &'a str,
    radius_m: f64,
    width_m: f64,
    tests_fitted: usize,
    #[serde(flatten)]
    fit: FitOut<'a>,
    channels: &'a [SoilChannel],
    /// The fitted soil, every parameter (the keys of `rover soil --param`).
    soil: &'a SoilParams,
    seed: u64,
}

pub(crate) fn main(args: &CalibrateArgs, path: &Path, radius: f64, width: f64) -> Result<ExitCode, CalibrateError> {
    let name = args.soil.as_deref().unwrap_or_default().trim();
    for (option, given) in [
        ("--holdout", args.holdout.is_some() || args.holdout_fraction.is_some()),
        ("--scenario", args.scenario.is_some()),
    ] {
        if given {
            return Err(invalid(option, "does not apply to a soil fit (--soil)"));
        }
    }
    let free = args.free.iter().map(|f| parse_free(f)).collect::<Result<Vec<_>, _>>()?;
    let fixed = args.fix.iter().map(|f| parse_pair("--fix", f)).collect::<Result<Vec<_>, _>>()?;
    let sigmas = args.sigma.iter().map(|f| parse_pair("--sigma", f)).collect::<Result<Vec<_>, _>>()?;
    if let Some((name, sigma)) = sigmas.iter().find(|(_, s)| *s <= 0.0) {
        return Err(invalid(&format!("--sigma {name}"), format!("must be greater than 0, got {sigma}")));
    }
    let wheel = SoilWheel { radius, width, grouser_height: 0.0, grouser_count: 0 };
    let spec = SoilFitSpec::new(name, &free, &fixed, wheel, 9.81)?;
    let options = options(args)?;
    check_out(args)?;
    let table = WheelTable::read(path)?;
    let started = std::time::Instant::now();
    let fitted = fit_soil(&spec, &table, &sigmas, &options)?;
    let elapsed = started.elapsed().as_secs_f64();
    std::fs::create_dir_all(&args.out).map_err(|e| write_error(&args.out, e))?;
    let data = path.display().to_string();
    let estimates = SoilEstimates {
        kind: "wheel-table-soil",
        data: &data,
        soil_start: name,
        radius_m: radius,
        width_m: width,
        tests_fitted: table.tests.len(),
        fit: FitOut::new(&fitted.fit),
        channels: &fitted.channels,
        soil: &fitted.soil,
        seed: args.seed,
    };
    write_json(&args.out.join("estimates.json"), &estimates)?;
    let mut lines = format!(
        "# {name} fitted to {data} by `rover calibrate --soil` (docs/calibration.md).\n# Every key as `rover soil --param KEY=VALUE` takes it (angles in degrees).\n"
    );
    if let Ok(toml::Value::Table(table)) = toml::Value::try_from(fitted.soil) {
        for (key, value) in &table {
            lines += &format!("{key} = {value}\n");
        }
    }
    write_text(&args.out.join("fitted_soil.toml"), &lines)?;
    rover_report::calibration::write_soil_page(&args.out, &table, &fitted).map_err(|e| report_error(&args.out, &e))?;
    for w in &fitted.fit.warnings {
        eprintln!("warning: {w}");
    }
    if !args.quiet {
        for e in &fitted.fit.parameters {
            match e.std_error {
                Some(se) => println!("{} = {} +- {se:.3e}", e.name, e.estimate),
                None => println!("{} = {}", e.name, e.estimate),
            }
        }
        for c in &fitted.channels {
            println!(
                "{}: RMS residual {:.4} (sigma {:.4}, {})",
                c.name,
                c.rms_residual,
                c.sigma,
                if c.sigma_given { "given" } else { "estimated" }
            );
        }
        println!("wrote {} ({elapsed:.2} s fitting)", args.out.join("report.html").display());
    }
    Ok(if fitted.fit.converged { ExitCode::SUCCESS } else { ExitCode::from(NOT_CONVERGED) })
}
