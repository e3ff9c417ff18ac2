//! Scenario files with a comment on every key: what it means, its unit, its range.
//!
//! `rover show` prints this form and the files under `scenarios/` are exactly it, so
//! a user who copies a built-in scenario gets its documentation with it.

/// Comment lines above each table, keyed by the table path (array indices dropped).
const TABLES: &[(&str, &str)] = &[
    ("simulation", "Time stepping: inputs are held over each control period; one output row per period."),
    (
        "simulation.slip_integrator",
        "Integrator of the slip model (stiff near standstill): rosenbrock23 (default), ros2, dopri5 or rk4.",
    ),
    ("simulation.torque_integrator", "Integrator of the torque model: the reference uses RK4 at the control period."),
    ("environment", "Gravity, air and ground."),
    (
        "environment.terrain",
        "The ground: flat, inclined-plane (slope_deg, uphill_deg) or height-map (file, origin_x, origin_y, dx, dy).",
    ),
    (
        "rover",
        "The rover body (reference: Lynxmotion 4WD3, Glasgow MATLAB model fourWheelModel.m; docs/sources.md [G1]).",
    ),
    ("rover.slip", "The slip friction model (paper section III)."),
    (
        "rover.slip.low_speed",
        "The slip denominator (which speeds, the floor that keeps it from 0/0) and what holds a wheel at standstill.",
    ),
    (
        "rover.slip.caster",
        "Caster offset behind the aligning torque: none, constant (trail) or brush (vertical_stiffness).",
    ),
    ("rover.torque", "The torque-model baseline: current -> force with efficiency a + b i, linear ground damping."),
    ("rover.wheels", "One wheel; order 1 front-left, 2 rear-left, 3 front-right, 4 rear-right."),
    ("rover.wheels.motor", "This wheel's DC motor, referred to the wheel shaft."),
    ("rover.wheels.tyre", "This wheel's friction-coefficient model (used by the slip model)."),
    ("rover.wheels.soil", "This wheel's width and grousers on soil, where they differ from [rover.soil]'s."),
    (
        "rover.soil",
        "The wheels on soil (the soil model, --friction soil): width and grousers; the radius is each wheel's.",
    ),
    (
        "environment.soil",
        "Deformable soil for the soil model (--friction soil): the ground beneath, patches, soils of the file's own (docs/soils.md).",
    ),
    ("environment.soil.patches", "A patch of one soil: a rectangle or a polygon; patches may touch, not overlap."),
    ("environment.soil.patches.rectangle", "An axis-aligned rectangle."),
    (
        "environment.soil.soils.*",
        "A soil of this file: every key of docs/soils.md, or base = a catalogue soil and the keys that differ.",
    ),
    ("start", "Initial pose, at rest."),
    ("input", "What drives the motors: voltage-schedule (open loop) or autopilot (closed loop)."),
    ("input.segments", "Voltage on every motor until `until`."),
    ("input.waypoints", "A waypoint, visited in order."),
    (
        "input.autopilot",
        "Guidance and control (paper section II-C; reference values from src.m, objRover.m: docs/sources.md [G1]).",
    ),
    ("input.autopilot.guidance", "Guidance law: waypoint-los (the paper's) or lookahead-los (with lookahead)."),
    ("input.autopilot.heading_filter", "Critically damped second-order filter on the desired heading."),
    ("input.autopilot.speed_gains", "PID on the speed (V per m/s)."),
    ("input.autopilot.heading_gains", "PD(+I) on the wrapped heading error (V per rad)."),
    ("input.autopilot.noise", "Seeded Gaussian navigation noise (absent: ideal navigation)."),
    (
        "sweep.axis",
        "A grid axis: a key path (rover show prints them; [*] for every element) and values, or from..=to in steps; axes combine, one run per point (docs/monte-carlo.md; rover run writes sweep.csv, aggregate.json and report.html).",
    ),
    (
        "monte_carlo",
        "A Monte Carlo study: one run per sample of the fields below (docs/monte-carlo.md); rover run writes samples.csv, aggregate.json and report.html.",
    ),
    (
        "monte_carlo.vary",
        "A varied field: a key path (rover show prints them; [*] for every element) and its distribution.",
    ),
];

/// Trailing comments, keyed by `table.key` (array indices dropped).
const KEYS: &[(&str, &str)] = &[
    ("name", "identifier, used for the output folder"),
    ("description", "one line"),
    ("duration", "s, > 0, a whole number of control periods (the time limit of closed-loop runs)"),
    ("simulation.control_period", "s, > 0 (reference 0.01)"),
    (
        "simulation.input_lookahead",
        "true: under a voltage schedule, steps may span control instants until its next change; false: a step ends at every instant (as in the FMU)",
    ),
    ("simulation.slip_integrator.method", "rosenbrock23 | ros2 | dopri5 | rk4"),
    ("simulation.slip_integrator.rtol", "relative tolerance, in (0, 1)"),
    ("simulation.slip_integrator.atol", "absolute tolerance, > 0, state units"),
    ("simulation.slip_integrator.min_step", "s, > 0: smaller steps stop the run"),
    ("simulation.slip_integrator.max_step", "s, > min_step"),
    ("simulation.slip_integrator.max_jacobian_age", "accepted steps per Jacobian refresh, >= 1"),
    ("simulation.slip_integrator.substeps", "RK4 steps per control period, >= 1"),
    ("simulation.torque_integrator.method", "rk4 | dopri5 | rosenbrock23 | ros2"),
    ("simulation.torque_integrator.substeps", "RK4 steps per control period, >= 1"),
    ("simulation.torque_integrator.rtol", "relative tolerance, in (0, 1)"),
    ("simulation.torque_integrator.atol", "absolute tolerance, > 0"),
    ("simulation.torque_integrator.min_step", "s, > 0"),
    ("simulation.torque_integrator.max_step", "s, > min_step"),
    ("simulation.torque_integrator.max_jacobian_age", "accepted steps per Jacobian refresh, >= 1"),
    ("environment.gravity", "m/s^2, > 0 (Earth 9.81, Mars 3.711)"),
    ("environment.air_density", "kg/m^3, >= 0 (Earth 1.29, Mars about 0.020)"),
    ("environment.terrain.kind", "flat | inclined-plane | height-map"),
    ("environment.terrain.slope_deg", "deg, strictly between -90 and 90"),
    ("environment.terrain.uphill_deg", "deg from north, clockwise: direction of steepest ascent"),
    ("environment.terrain.file", "CSV of heights (m): one row per north grid line, values running east"),
    ("environment.terrain.origin_x", "m, north coordinate of the first row"),
    ("environment.terrain.origin_y", "m, east coordinate of the first column"),
    ("environment.terrain.dx", "m, > 0, row spacing northwards"),
    ("environment.terrain.dy", "m, > 0, column spacing eastwards"),
    ("rover.mass", "kg, > 0"),
    ("rover.inertia", "kg m^2, [Ix, Iy, Iz] about the CoG, each > 0"),
    ("rover.cog_height", "m, > 0: CoG above the ground (assumption 0.09)"),
    ("rover.drag_coefficient", "Cd, >= 0 (surge air drag 0.5 rho Cd A u|u|)"),
    ("rover.frontal_area", "m^2, >= 0"),
    ("rover.slip.k_y", "lateral attenuation of equation (14), in (0, 1] (Kiencke: 0.8-0.95)"),
    ("rover.slip.combined", "resultant (the paper's equation 14) | friction-ellipse | model (the tyre's own rule)"),
    ("rover.slip.load_model", "product (the paper's equation 4) | compliant (any layout)"),
    (
        "rover.slip.load_balance",
        "with-wheel-spin (pitch and roll balance hold the wheels' angular momentum) | paper (the chassis alone)",
    ),
    ("rover.slip.load_tolerance", "weight-transfer loop tolerance, fraction of the weight, > 0"),
    ("rover.slip.max_load_iterations", "weight-transfer map evaluations, >= 1"),
    ("rover.slip.low_speed.velocity_floor", "m/s, > 0 (Chrono TMeasy 0.01)"),
    (
        "rover.slip.low_speed.normalisation",
        "wheel-centre-speed (max(|V_c|, |r_W omega|): bounded at any sliding direction) | paper (max(|u_wc|, |r_W omega|), equations 8-9)",
    ),
    (
        "rover.slip.low_speed.standstill",
        "damper (the floor alone: a parked rover creeps) | elastic (a deflecting contact patch per wheel: holds a parked rover)",
    ),
    ("rover.slip.low_speed.relaxation_length", "m, > 0: elastic patch relaxation length (contact half-length 0.004)"),
    ("rover.slip.caster.kind", "none | constant | brush"),
    ("rover.slip.caster.vertical_stiffness", "N/m, > 0: tyre deflection sets the contact length"),
    ("rover.slip.caster.trail", "m, >= 0"),
    ("rover.torque.efficiency_intercept", "a of eta(i) = a + b i (reference 0.6)"),
    ("rover.torque.efficiency_slope", "b of eta(i) = a + b i, 1/A, current signed (reference -0.133)"),
    ("rover.torque.damping_u", "N s/m, >= 0 (reference 0.22 W)"),
    ("rover.torque.damping_v", "N s/m, >= 0 (reference W)"),
    ("rover.torque.damping_r", "N m s/rad, >= 0"),
    ("rover.wheels.x", "m, wheel centre forward of the CoG"),
    ("rover.wheels.y", "m, wheel centre right of the CoG (left wheels negative, not 0)"),
    ("rover.wheels.radius", "m, > 0: rolling radius r_W"),
    ("rover.wheels.motor.resistance", "ohm, > 0"),
    ("rover.wheels.motor.inductance", "H, >= 0 (0: quasi-static current)"),
    ("rover.wheels.motor.torque_constant", "Kt, N m/A, > 0"),
    ("rover.wheels.motor.back_emf_constant", "Ke, V s/rad, > 0"),
    ("rover.wheels.motor.inertia", "Jm, kg m^2, > 0: rotor plus wheel"),
    ("rover.wheels.motor.viscous_friction", "b, N m s/rad, >= 0"),
    ("rover.wheels.motor.wheel_friction", "zeta, N m s/rad, >= 0"),
    ("rover.wheels.motor.supply_limit", "V, > 0: commands are clamped to +-this"),
    ("rover.soil.wheel_width", "m, > 0 (reference: 0.06, an estimate)"),
    ("rover.soil.grouser_height", "m, in [0, radius): the soil shears at radius + grouser_height"),
    ("rover.soil.grouser_count", "a whole number of grousers; 0 for a smooth rim"),
    ("rover.wheels.soil.wheel_width", "m, > 0"),
    ("rover.wheels.soil.grouser_height", "m, in [0, radius)"),
    ("rover.wheels.soil.grouser_count", "a whole number of grousers; 0 for a smooth rim"),
    ("environment.soil.ground", "a soil's name: laid wherever no patch is (absent: rigid ground, the tyres)"),
    (
        "environment.soil.edge_band",
        "m, >= 0: a wheel crossing a patch's edge passes from one ground to the other over this",
    ),
    ("environment.soil.patches.soil", "a catalogue soil (`rover soil --list`) or one of [environment.soil.soils]"),
    ("environment.soil.patches.rectangle", "{ north = [min, max], east = [min, max] } in m"),
    ("environment.soil.patches.rectangle.north", "m, [min, max]"),
    ("environment.soil.patches.rectangle.east", "m, [min, max]"),
    ("environment.soil.patches.polygon", "[[north, east], ...] in m, at least 3 vertices, a simple outline"),
    ("environment.soil.soils.*.base", "a catalogue soil whose keys this soil starts from"),
    ("environment.soil.soils.*.n", "sinkage exponent n0, in (0, 3]"),
    ("environment.soil.soils.*.n1", "slip-sinkage: n = n0 + n1 |s|, in [0, 2]"),
    ("environment.soil.soils.*.k_c", "Bekker cohesive modulus, N/m^(n+1)"),
    ("environment.soil.soils.*.k_phi", "Bekker frictional modulus, N/m^(n+2), >= 0"),
    ("environment.soil.soils.*.k_c_prime", "Reece cohesive modulus, dimensionless"),
    ("environment.soil.soils.*.k_phi_prime", "Reece frictional modulus, dimensionless, >= 0"),
    ("environment.soil.soils.*.c", "cohesion, Pa, >= 0"),
    ("environment.soil.soils.*.phi", "internal friction angle, deg, in (0, 90)"),
    ("environment.soil.soils.*.k", "shear deformation modulus K, m, > 0"),
    ("environment.soil.soils.*.k_y", "lateral shear deformation modulus, m, > 0 (absent: k)"),
    ("environment.soil.soils.*.density", "bulk density, kg/m^3, >= 0"),
    ("environment.soil.soils.*.a0", "maximum-stress angle theta_m = (a0 + a1 s) theta_f, in [0, 1]"),
    ("environment.soil.soils.*.a1", "in [-1, 1]"),
    ("environment.soil.soils.*.rear_ratio", "rear angle theta_r = -acos(1 - rear_ratio z / r), in [0, 1]; 0 for none"),
    ("environment.soil.soils.*.pressure", "bekker (k_c, k_phi) | reece (k_c_prime, k_phi_prime)"),
    (
        "environment.soil.soils.*.shear",
        "resultant (one Janosi-Hanamoto law on the resultant displacement) | independent (Ishigami 2007)",
    ),
    (
        "environment.soil.soils.*.skid",
        "exact (shear of a skidding wheel from its kinematics) | driving-formula (Wong-Reece's at every slip)",
    ),
    (
        "rover.wheels.tyre.model",
        "pacejka-paper (equations 12-13) or another model of `rover tyre --list`; see docs/tyre-models.md",
    ),
    ("rover.wheels.tyre.mu_max", "peak friction coefficient, >= 0"),
    ("rover.wheels.tyre.b", "stiffness factor B, > 0 (initial slope mu_max B C)"),
    ("rover.wheels.tyre.c", "shape factor C, strictly between 1 and 2"),
    ("rover.wheels.tyre.s_crit", "slip of the peak, > 0 (E derived, must be <= 1)"),
    ("start.x", "m north"),
    ("start.y", "m east"),
    ("start.heading_deg", "deg from north, clockwise"),
    ("input.kind", "voltage-schedule | autopilot"),
    ("input.segments.until", "s, end of the segment, increasing"),
    ("input.segments.voltage", "V on every motor"),
    ("input.waypoints.x", "m north"),
    ("input.waypoints.y", "m east"),
    ("input.autopilot.speed_measure", "signed (default) | magnitude (the reference's unsigned speed)"),
    ("input.autopilot.desired_speed", "m/s, > 0 (reference mission 0.1)"),
    ("input.autopilot.control_period", "s, must equal simulation.control_period"),
    ("input.autopilot.acceptance_radius", "m, > 0 (reference 0.175)"),
    ("input.autopilot.supply_limit", "V, > 0: controller output limit"),
    ("input.autopilot.guidance.kind", "waypoint-los | lookahead-los"),
    ("input.autopilot.guidance.lookahead", "m, > 0"),
    ("input.autopilot.heading_filter.enabled", "true | false"),
    ("input.autopilot.heading_filter.natural_frequency", "rad/s, > 0 (reference 2.9)"),
    ("input.autopilot.speed_gains.kp", "V per m/s, >= 0 (reference 3)"),
    ("input.autopilot.speed_gains.ki", "V per m, >= 0 (reference 13.75)"),
    ("input.autopilot.speed_gains.kd", "V s^2/m, >= 0 (reference 0)"),
    ("input.autopilot.heading_gains.kp", "V/rad, >= 0 (reference 45)"),
    ("input.autopilot.heading_gains.ki", "V/(rad s), >= 0 (the paper's loop is PD: 0; reference code 3)"),
    ("input.autopilot.heading_gains.kd", "V s/rad, >= 0 (reference 0.75)"),
    ("input.autopilot.noise.seed", "integer seed: the same seed gives the same noise"),
    ("input.autopilot.noise.position_std", "m, >= 0"),
    ("input.autopilot.noise.heading_std", "rad, >= 0"),
    ("input.autopilot.noise.velocity_std", "m/s, >= 0"),
    ("input.autopilot.noise.yaw_rate_std", "rad/s, >= 0"),
    ("sweep.axis.path", "key path of a numeric field, e.g. environment.terrain.slope_deg"),
    ("sweep.axis.values", "the axis's values, in order (or from, to, step)"),
    ("sweep.axis.from", "first value of the range"),
    ("sweep.axis.to", ">= from: last value (included when a step lands on it)"),
    ("sweep.axis.step", "> 0: step of the range"),
    ("monte_carlo.samples", ">= 1: runs (sobol: base rows, samples * (fields + 2) runs)"),
    ("monte_carlo.seed", "integer in 0..2^63: sample i's values depend only on the seed and i"),
    ("monte_carlo.sampling", "random | latin-hypercube | sobol (adds Sobol indices)"),
    ("monte_carlo.bootstrap", ">= 1: resamples for the Sobol indices' intervals"),
    ("monte_carlo.vary.path", "key path of a numeric field, e.g. rover.wheels[*].tyre.mu_max"),
    (
        "monte_carlo.vary.distribution",
        "uniform (low, high) | normal (mean, sd) | lognormal (mu, sigma) | choice (values)",
    ),
    ("monte_carlo.vary.low", "uniform: smallest value; normal, lognormal: optional truncation"),
    ("monte_carlo.vary.high", "uniform: largest value; normal, lognormal: optional truncation"),
    ("monte_carlo.vary.mean", "normal: mean, a valid value of the field"),
    ("monte_carlo.vary.sd", "normal: standard deviation, > 0 (truncated to the field's valid range)"),
    ("monte_carlo.vary.mu", "lognormal: mean of ln(value); exp(mu) is the median"),
    ("monte_carlo.vary.sigma", "lognormal: standard deviation of ln(value), > 0"),
    ("monte_carlo.vary.values", "choice: the values, equally likely"),
];

/// The comment of the key at `path` (array indices are dropped: `rover.wheels[2].radius`
/// is documented as `rover.wheels.radius`), with its unit and range; `None` for a key
/// without one. The `tyre` keys documented are those of the default model, `pacejka-paper`.
#[must_use]
pub fn key_doc(path: &str) -> Option<&'static str> {
    lookup(KEYS, &schema_path(path))
}

fn lookup(table: &[(&str, &'static str)], key: &str) -> Option<&'static str> {
    let key = own_soil_path(key);
    table.iter().find(|(k, _)| **k == *key).map(|(_, doc)| *doc)
}

/// A path into a soil of the file's own, its name replaced by `*`
/// (`environment.soil.soils.my-sand.n` is documented as `environment.soil.soils.*.n`).
fn own_soil_path(key: &str) -> std::borrow::Cow<'_, str> {
    const SOILS: &str = "environment.soil.soils.";
    match key.strip_prefix(SOILS) {
        Some(rest) if !rest.is_empty() => {
            let rest = rest.trim_start_matches('"');
            match rest.split_once('.') {
                Some((_, tail)) => format!("{SOILS}*.{tail}").into(),
                None => format!("{SOILS}*").into(),
            }
        }
        _ => key.into(),
    }
}

/// The documented form of a key's path: array indices dropped, the name of a soil of the
/// file's own replaced by `*` (`environment.soil.soils.*.n`).
#[must_use]
pub fn schema_path(path: &str) -> String {
    let mut plain = String::with_capacity(path.len());
    let mut in_index = false;
    for c in path.chars() {
        match c {
            '[' => in_index = true,
            ']' => in_index = false,
            _ if !in_index => plain.push(c),
            _ => {}
        }
    }
    own_soil_path(&plain).into_owned()
}

/// Every documented key's path (array indices dropped: `rover.wheels.radius`), for the
/// tests that walk the schema: each must be reachable in some scenario they read.
pub fn documented_keys() -> impl Iterator<Item = &'static str> {
    KEYS.iter().map(|(key, _)| *key)
}

/// The key path of every documented key and table, for the completeness test.
#[must_use]
pub fn undocumented_keys(text: &str) -> Vec<String> {
    walk(text).into_iter().filter(|(_, doc)| doc.is_none()).map(|(path, _)| path).collect()
}

/// For each line of `text`, whether a string value spanning several lines starts on it or
/// runs through it (a `description` with a line break, printed as `"""..."""`): such a line
/// is neither a header nor a key, and a comment after it would become part of the string.
fn in_multiline_string(text: &str) -> Vec<bool> {
    fn mark(value: &toml::de::DeValue<'_>, span: std::ops::Range<usize>, text: &str, lines: &mut [bool]) {
        match value {
            toml::de::DeValue::String(_) => {
                let raw = text.get(span.clone()).unwrap_or("");
                if raw.contains('\n') {
                    let first = text[..span.start].matches('\n').count();
                    let last = first + raw.matches('\n').count();
                    lines.iter_mut().take(last + 1).skip(first).for_each(|l| *l = true);
                }
            }
            toml::de::DeValue::Array(array) => {
                array.iter().for_each(|v| mark(v.get_ref(), v.span(), text, lines));
            }
            toml::de::DeValue::Table(table) => {
                table.values().for_each(|v| mark(v.get_ref(), v.span(), text, lines));
            }
            _ => {}
        }
    }
    let mut lines = vec![false; text.lines().count()];
    if let Ok(root) = toml::de::DeTable::parse(text) {
        root.get_ref().values().for_each(|v| mark(v.get_ref(), v.span(), text, &mut lines));
    }
    lines
}

/// Each header or key line of `text` with its path and documentation.
fn walk(text: &str) -> Vec<(String, Option<&'static str>)> {
    let mut table = String::new();
    let mut out = Vec::new();
    let verbatim = in_multiline_string(text);
    for (index, line) in text.lines().enumerate() {
        if verbatim[index] {
            continue;
        }
        let trimmed = line.trim();
        if let Some(header) = trimmed.strip_prefix('[') {
            table = header.trim_start_matches('[').trim_end_matches(']').to_string();
            out.push((table.clone(), lookup(TABLES, &table)));
        } else if let Some((key, _)) = trimmed.split_once(" = ") {
            let path = if table.is_empty() { key.to_string() } else { format!("{table}.{key}") };
            let doc = lookup(KEYS, &path);
            out.push((path, doc));
        }
    }
    out
}

/// The comment of a `kind` or `model` line that names a model registered in this program
/// (its keys are the model's own, which the built-in comments do not describe).
fn registered_model(key: &str, line: &str) -> Option<&'static str> {
    if key != "kind" && key != "model" {
        return None;
    }
    let name = line.split_once(" = ")?.1.trim().trim_matches('"');
    let registry = crate::registry::current();
    let registered = registry.tyre_model(name).is_some()
        || registry.actuator_factory(name).is_some()
        || registry.terrain_factory(name).is_some()
        || registry.controller_factory(name).is_some();
    registered.then_some("registered by this program (rover_scenarios::registry); its keys are its own")
}

/// `text` (as printed by the TOML serialiser) with a comment above each table and after each key.
#[must_use]
pub fn annotate(text: &str) -> String {
    let mut out = String::with_capacity(text.len() * 2);
    out.push_str("# A rover scenario. Run it with `rover run FILE`; print any built-in with `rover show NAME`.\n");
    out.push_str("# SI units; angles in radians unless the key ends in _deg. Unknown keys are rejected.\n\n");
    let mut table = String::new();
    let verbatim = in_multiline_string(text);
    for (index, line) in text.lines().enumerate() {
        let trimmed = line.trim();
        if verbatim[index] {
            out.push_str(line);
        } else if let Some(header) = trimmed.strip_prefix('[') {
            table = header.trim_start_matches('[').trim_end_matches(']').to_string();
            if let Some(doc) = lookup(TABLES, &table) {
                out.push_str("# ");
                out.push_str(doc);
                out.push('\n');
            }
            out.push_str(line);
        } else if let Some((key, _)) = trimmed.split_once(" = ") {
            let path = if table.is_empty() { key.to_string() } else { format!("{table}.{key}") };
            out.push_str(line);
            if let Some(doc) = registered_model(key, line).or_else(|| lookup(KEYS, &path)) {
                out.push_str("  # ");
                out.push_str(doc);
            }
        } else {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}
