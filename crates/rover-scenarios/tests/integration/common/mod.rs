//! Scenarios that between them hold every key a scenario file can have.

use rover_friction::{CasterOffset, LoadModel};
use rover_gnc::{GuidanceConfig, NoiseConfig};
use rover_scenarios::{
    BUILTIN_NAMES, InputConfig, PatchConfig, RectangleConfig, RoverSoilConfig, Scenario, SoilLayoutConfig,
    TerrainConfig, builtin, tyre_spec_from_label,
};
use rover_sim::{IntegratorConfig, Tolerances};

/// A 3 x 3 height map in a file of its own, for the `height-map` terrain.
pub fn height_map_file() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rover-coverage-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("heights.csv");
    std::fs::write(&file, "0.0,0.0,0.0\n0.0,0.01,0.02\n0.0,0.02,0.04\n").unwrap();
    file
}

/// The built-in scenarios, then variants with every other variant of every tagged table:
/// each tyre model (on wheel 2 only, so that paths carry an index other than 0), the
/// presets, the integrators, the casters, the load model, the guidance laws, navigation
/// noise and the two other terrains.
pub fn coverage_scenarios() -> Vec<(String, Scenario)> {
    let mut out: Vec<(String, Scenario)> =
        BUILTIN_NAMES.iter().map(|&name| (name.to_string(), builtin(name).unwrap())).collect();
    let straight = || {
        let mut s = builtin("straight-line").unwrap();
        s.duration = 1.0;
        s
    };
    // A study with every kind of distribution (the built-in has all but a choice).
    let mut s = builtin("serpentine-mc").unwrap();
    if let Some(study) = s.monte_carlo.as_mut() {
        study.vary.push(rover_scenarios::monte_carlo::VaryConfig::Choice {
            path: "rover.slip.max_load_iterations".into(),
            values: vec![20.0, 50.0],
        });
    }
    out.push(("serpentine-mc with a choice".into(), s));
    // A grid of two axes, one listed and one a range.
    let mut s = builtin("serpentine-3d").unwrap();
    s.sweep = Some(rover_scenarios::SweepConfig {
        axis: vec![
            rover_scenarios::SweepAxis::range("environment.terrain.slope_deg", 0.0, 20.0, 10.0),
            rover_scenarios::SweepAxis {
                path: "rover.wheels[*].tyre.mu_max".into(),
                values: Some(vec![0.5, 1.0]),
                from: None,
                to: None,
                step: None,
            },
        ],
    });
    out.push(("a grid of slope and friction".into(), s));
    for label in rover_friction::TyreSpec::MODEL_NAMES.iter().copied().chain(["burckhardt:snow", "magic-formula:wet"]) {
        let mut s = straight();
        s.rover.wheels[2].tyre = tyre_spec_from_label(label).unwrap().into();
        out.push((format!("tyre {label}"), s));
    }
    let mut s = straight();
    s.simulation.slip_integrator = IntegratorConfig::Dopri5(Tolerances::default());
    s.simulation.torque_integrator = IntegratorConfig::stiff_default();
    s.rover.slip.caster = CasterOffset::Constant { trail: 0.002 };
    s.rover.slip.load_model = LoadModel::Compliant;
    s.environment.terrain = TerrainConfig::InclinedPlane { slope_deg: 5.0, uphill_deg: 30.0 };
    out.push(("dopri5, constant caster, inclined plane".into(), s));
    let mut s = straight();
    s.simulation.slip_integrator = IntegratorConfig::Rk4 { substeps: 4 };
    s.simulation.torque_integrator = IntegratorConfig::Dopri5(Tolerances::default());
    s.rover.slip.caster = CasterOffset::None;
    let file = height_map_file();
    s.environment.terrain =
        TerrainConfig::HeightMap { file: file.display().to_string(), origin_x: -1.0, origin_y: -1.0, dx: 1.0, dy: 1.0 };
    out.push(("rk4, no caster, height map".into(), s));
    let mut s = builtin("serpentine-2d").unwrap();
    if let InputConfig::Autopilot { autopilot, .. } = &mut s.input {
        autopilot.guidance = GuidanceConfig::LookaheadLos { lookahead: 0.4 };
        autopilot.noise = Some(NoiseConfig {
            seed: 7,
            position_std: 0.01,
            heading_std: 0.01,
            velocity_std: 0.01,
            yaw_rate_std: 0.01,
        });
    }
    out.push(("lookahead guidance, noise".into(), s));
    out.push(("soil: own soil everywhere, a rectangle and a polygon, grousers".into(), soil_everywhere()));
    out
}

/// The straight line on a soil of the file's own, with a patch of each shape and grousers:
/// every key of `[rover.soil]` and `[environment.soil]`.
pub fn soil_everywhere() -> Scenario {
    let mut s = builtin("straight-line").unwrap();
    s.duration = 1.0;
    s.rover.soil = RoverSoilConfig { wheel_width: 0.05, grouser_height: 0.004, grouser_count: 12 };
    // Wheel 2 has wheels of its own (wider, smooth).
    s.rover.wheels[2].soil = Some(RoverSoilConfig { wheel_width: 0.07, grouser_height: 0.0, grouser_count: 0 });
    let own: toml::Table = toml::from_str(
        r#"
        base = "dry-sand"
        n = 1.05
        n1 = 0.1
        k_c = 900.0
        k_phi = 1.4e6
        k_c_prime = 10.0
        k_phi_prime = 100.0
        c = 900.0
        phi = 30.0
        k = 0.02
        k_y = 0.015
        density = 1550.0
        a0 = 0.4
        a1 = 0.2
        rear_ratio = 0.5
        pressure = "bekker"
        shear = "independent"
        skid = "driving-formula"
        "#,
    )
    .unwrap();
    s.environment.soil = SoilLayoutConfig {
        ground: Some("own-sand".into()),
        edge_band: 0.05,
        patches: vec![
            PatchConfig {
                soil: "lunar-nominal".into(),
                rectangle: Some(RectangleConfig { north: [1.0, 2.0], east: [-1.0, 1.0] }),
                polygon: None,
            },
            PatchConfig {
                soil: "toyoura-sand".into(),
                rectangle: None,
                polygon: Some(vec![[3.0, -1.0], [4.0, -1.0], [3.5, 1.0]]),
            },
        ],
        soils: [("own-sand".to_owned(), own)].into_iter().collect(),
    };
    s
}
