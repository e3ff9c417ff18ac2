//! `rover fmu`: a scenario as an FMI 2.0 or 3.0 co-simulation FMU (docs/fmu.md).
//!
//! ```text
//! rover fmu straight-line --out rover.fmu
//! rover fmu my-rover.toml --friction torque --fmi 3 --out my-rover.fmu
//! ```
//!
//! The FMU is a zip of `modelDescription.xml` (from `rover_fmu::model_description`, the
//! same variable table the library uses), the shared library (the `rover-fmu` crate, built
//! by the workspace beside this program) as `binaries/linux64/rover_fmu.so` for FMI 2 or
//! `binaries/x86_64-linux/rover_fmu.so` for FMI 3, and the scenario as
//! `resources/scenario.toml`. It is written to a temporary file and renamed into place.

use std::io::{Seek, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use rover_fmu::FmiVersion;
use rover_scenarios::FrictionKind;
use rover_scenarios::output::temporary_beside;
use zip::ZipWriter;
use zip::write::SimpleFileOptions;

use crate::curve_command::{CommandError, exit_code};

/// This program's platform as FMI 2.0 names it (standard section 2.3).
const HOST_PLATFORM_FMI2: &str = if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
    "linux64"
} else if cfg!(all(target_os = "linux", target_arch = "x86")) {
    "linux32"
} else if cfg!(target_os = "macos") {
    "darwin64"
} else if cfg!(all(target_os = "windows", target_arch = "x86_64")) {
    "win64"
} else if cfg!(all(target_os = "windows", target_arch = "x86")) {
    "win32"
} else {
    "unknown"
};

/// This program's platform as FMI 3.0 names it (`<arch>-<system>`, standard section 2.5.1.1).
const HOST_PLATFORM_FMI3: &str = if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
    "x86_64-linux"
} else if cfg!(all(target_os = "linux", target_arch = "aarch64")) {
    "aarch64-linux"
} else if cfg!(all(target_os = "linux", target_arch = "x86")) {
    "x86-linux"
} else if cfg!(all(target_os = "macos", target_arch = "aarch64")) {
    "aarch64-darwin"
} else if cfg!(target_os = "macos") {
    "x86_64-darwin"
} else if cfg!(all(target_os = "windows", target_arch = "x86_64")) {
    "x86_64-windows"
} else if cfg!(all(target_os = "windows", target_arch = "x86")) {
    "x86-windows"
} else {
    "unknown"
};

/// The platforms of each version, with the library's name there (`rover_fmu` plus the
/// system's extension, without cargo's `lib` prefix).
const PLATFORMS_FMI2: [(&str, &str); 5] = [
    ("linux64", "rover_fmu.so"),
    ("linux32", "rover_fmu.so"),
    ("darwin64", "rover_fmu.dylib"),
    ("win64", "rover_fmu.dll"),
    ("win32", "rover_fmu.dll"),
];
const PLATFORMS_FMI3: [(&str, &str); 7] = [
    ("x86_64-linux", "rover_fmu.so"),
    ("aarch64-linux", "rover_fmu.so"),
    ("x86-linux", "rover_fmu.so"),
    ("x86_64-darwin", "rover_fmu.dylib"),
    ("aarch64-darwin", "rover_fmu.dylib"),
    ("x86_64-windows", "rover_fmu.dll"),
    ("x86-windows", "rover_fmu.dll"),
];

/// The library's file name as cargo builds it on this platform.
const CARGO_LIBRARY: &str = if cfg!(target_os = "windows") {
    "rover_fmu.dll"
} else if cfg!(target_os = "macos") {
    "librover_fmu.dylib"
} else {
    "librover_fmu.so"
};

/// Options of `rover fmu`.
#[derive(Debug, Clone, Args)]
pub struct FmuArgs {
    /// Built-in scenario name or path to a .toml file: the rover, its motors and tyres, the
    /// terrain and the integrator (its `[input]` is replaced by the FMU's voltage inputs).
    pub scenario: String,
    /// The FMU file to write.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// The friction model the FMU starts with (its `friction` parameter): slip, torque or soil.
    #[arg(long, default_value = "slip")]
    pub friction: String,
    /// The shared library to pack (default: librover_fmu.so in the deps/ folder beside this
    /// program, where `cargo build --release` puts it, or beside this program).
    #[arg(long, value_name = "FILE")]
    pub library: Option<PathBuf>,
    /// The version of the standard: 2 (FMI 2.0, the default) or 3 (FMI 3.0).
    #[arg(long, value_name = "2|3", default_value = "2")]
    pub fmi: String,
    /// The platform the library is for, as the standard names it: for FMI 2 linux64,
    /// linux32, darwin64, win64, win32; for FMI 3 x86_64-linux, aarch64-linux, x86-linux,
    /// x86_64-darwin, aarch64-darwin, x86_64-windows, x86-windows. For --library built for
    /// another platform (docs/fmu.md); default this program's.
    #[arg(long, value_name = "NAME", requires = "library")]
    pub platform: Option<String>,
    /// Replace FILE if it exists.
    #[arg(long)]
    pub force: bool,
    /// Print nothing but errors.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `rover fmu`.
pub fn main(args: FmuArgs) -> ExitCode {
    exit_code(write_fmu(&args))
}

fn write_fmu(args: &FmuArgs) -> Result<(), CommandError> {
    let scenario = rover_scenarios::load(&args.scenario).map_err(|e| CommandError::input(e.to_string()))?;
    let friction = match FrictionKind::from_name(&args.friction) {
        Some(kind @ (FrictionKind::Slip | FrictionKind::Torque | FrictionKind::Soil)) => kind,
        _ => {
            return Err(CommandError::input(format!(
                "--friction {}: the FMU's library carries slip, torque and soil",
                args.friction
            )));
        }
    };
    let (version, host, platforms): (_, _, &[(&str, &str)]) = match args.fmi.as_str() {
        "2" | "2.0" => (FmiVersion::Fmi2, HOST_PLATFORM_FMI2, &PLATFORMS_FMI2),
        "3" | "3.0" => (FmiVersion::Fmi3, HOST_PLATFORM_FMI3, &PLATFORMS_FMI3),
        other => return Err(CommandError::input(format!("--fmi {other}: give 2 or 3"))),
    };
    // The FMU starts from the scenario as given: refuse what would fail at initialisation.
    rover_scenarios::prepare(&scenario, friction).map_err(|e| CommandError::input(e.to_string()))?;
    let (description, scenario_toml) =
        rover_fmu::model_description(&scenario, friction, version).map_err(|e| CommandError::input(e.to_string()))?;
    let platform = args.platform.as_deref().unwrap_or(host);
    let Some(&(platform, library_name)) = platforms.iter().find(|(name, _)| *name == platform) else {
        let names: Vec<&str> = platforms.iter().map(|(name, _)| *name).collect();
        return Err(CommandError::input(format!(
            "--platform {platform}: for FMI {} give one of {}",
            args.fmi,
            names.join(", ")
        )));
    };
    let library = match &args.library {
        Some(path) => path.clone(),
        None => find_library()?,
    };
    let library_bytes = std::fs::read(&library)
        .map_err(|e| CommandError::input(format!("--library {}: cannot read it: {e}", library.display())))?;
    if args.out.exists() && !args.force {
        return Err(CommandError::input(format!("{} exists; give --force to replace it", args.out.display())));
    }
    let write_error =
        |e: &dyn std::fmt::Display| CommandError::failure(format!("cannot write {}: {e}", args.out.display()));
    let file = temporary_beside(&args.out).map_err(|e| write_error(&e))?;
    let file = pack(file, &description, &scenario_toml, friction.name(), (platform, library_name), &library_bytes)
        .map_err(|e| write_error(&e))?;
    file.as_file().sync_all().map_err(|e| write_error(&e))?;
    file.persist(&args.out).map_err(|e| write_error(&e.error))?;
    if !args.quiet {
        println!(
            "wrote {} ({} variables, library {})",
            args.out.display(),
            count_variables(&description),
            library.display()
        );
    }
    Ok(())
}

/// The FMU's zip, in the order the standard lists its parts.
fn pack<W: Write + Seek>(
    file: W,
    description: &str,
    scenario_toml: &str,
    friction: &str,
    (platform, library_name): (&str, &str),
    library: &[u8],
) -> zip::result::ZipResult<W> {
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(description.as_bytes())?;
    zip.add_directory(format!("binaries/{platform}/"), options)?;
    zip.start_file(format!("binaries/{platform}/{library_name}"), options.unix_permissions(0o755))?;
    zip.write_all(library)?;
    zip.add_directory("resources/", options)?;
    zip.start_file(format!("resources/{}", rover_fmu::SCENARIO_RESOURCE), options)?;
    zip.write_all(scenario_toml.as_bytes())?;
    zip.start_file(format!("resources/{}", rover_fmu::FRICTION_RESOURCE), options)?;
    zip.write_all(format!("{friction}\n").as_bytes())?;
    zip.finish()
}

/// The library the workspace built with this program: `cargo build --release` puts
/// `librover_fmu.so` in target/release/deps/ as a dependency of `rover`, and a copy in
/// target/release/ when `-p rover-fmu` is built.
fn find_library() -> Result<PathBuf, CommandError> {
    let exe = std::env::current_exe().map_err(|e| CommandError::input(format!("cannot locate this program: {e}")))?;
    let dir = exe.parent().unwrap_or(Path::new("."));
    // deps/ first: cargo rebuilds it with every build of `rover`, while the copy beside
    // `rover` is refreshed only by a build of the rover-fmu package itself.
    let candidates = [dir.join("deps").join(CARGO_LIBRARY), dir.join(CARGO_LIBRARY)];
    candidates.iter().find(|p| p.is_file()).cloned().ok_or_else(|| {
        CommandError::input(format!(
            "no FMU library beside this program (looked for {} and {}): build it with `cargo build --release -p rover-fmu`, or give --library FILE",
            candidates[0].display(),
            candidates[1].display()
        ))
    })
}

fn count_variables(description: &str) -> usize {
    // One `causality` attribute per variable, in either version.
    description.matches(" causality=\"").count()
}
