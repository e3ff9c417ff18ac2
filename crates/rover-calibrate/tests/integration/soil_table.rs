//! Soil parameters fitted to single-wheel tables made by the terramechanics with known values.

use rover_calibrate::soil_fit::predict_soil;
use rover_calibrate::{FitOptions, SoilFitSpec, WheelTable, WheelTest, fit_soil};
use rover_terramechanics::SoilWheel;

use crate::common::normals;

/// Ishigami et al.'s test wheel (r 0.09 m, b 0.11 m).
const WHEEL: SoilWheel = SoilWheel { radius: 0.09, width: 0.11, grouser_height: 0.0, grouser_count: 0 };

#[test]
fn a_soil_table_gives_back_its_soil_within_the_intervals() {
    // Toyoura sand with its friction angle, shear modulus and frictional modulus changed
    // to known values; 40 tests (slips -0.8 to 0.9, two loads) with noise of 0.3 N on the
    // drawbar pull and 0.5 mm on the sinkage. The fit must find the three values inside
    // their 95 % intervals and the two noise levels from the residuals.
    let free = [("phi".to_string(), 20.0, 45.0), ("k".to_string(), 0.005, 0.08), ("k_phi".to_string(), 1e5, 5e6)];
    let truth = [33.0, 0.02, 1.2e6];
    let spec = SoilFitSpec::new("toyoura-sand", &free, &[], WHEEL, 9.81).unwrap();
    let contact = spec.contact(&truth).unwrap();
    let noise = normals(17, 80);
    let mut text = String::from("slip,skid_angle_deg,load_n,drawbar_pull_n,sinkage_m\n");
    for k in 0..40 {
        let slip = -0.8 + 1.7 * k as f64 / 39.0;
        let load = if k % 2 == 0 { 50.0 } else { 80.0 };
        let test = WheelTest {
            line: 0,
            slip,
            skid_angle_deg: 0.0,
            load_n: load,
            drawbar_pull_n: 0.0,
            lateral_force_n: None,
            torque_nm: None,
            sinkage_m: None,
        };
        let [dp, _, _, z] = predict_soil(&contact, &test);
        text += &format!("{slip},0,{load},{},{}\n", dp + 0.3 * noise[2 * k], z + 5e-4 * noise[2 * k + 1]);
    }
    let table = WheelTable::parse(&text, "soil.csv").unwrap();
    let fitted = fit_soil(&spec, &table, &[], &FitOptions { starts: 4, ..FitOptions::default() }).unwrap();
    assert!(fitted.fit.converged, "{}", fitted.fit.termination);
    for (e, truth) in fitted.fit.parameters.iter().zip(truth) {
        let (low, high) = (e.low95.unwrap(), e.high95.unwrap());
        assert!(low <= truth && truth <= high, "{}: {truth} not in [{low}, {high}] ({})", e.name, e.estimate);
    }
    let sigma = |name: &str| fitted.channels.iter().find(|c| c.name == name).unwrap().sigma;
    assert!((sigma("drawbar_pull_n") / 0.3 - 1.0).abs() < 0.3, "{}", sigma("drawbar_pull_n"));
    assert!((sigma("sinkage_m") / 5e-4 - 1.0).abs() < 0.3, "{}", sigma("sinkage_m"));
    assert!((fitted.soil.phi - fitted.fit.parameters[0].estimate).abs() < 1e-12, "the soil holds the estimates");
}

#[test]
fn bad_soil_fits_are_refused() {
    let message = |free: &[(String, f64, f64)], fixed: &[(String, f64)], soil: &str| {
        SoilFitSpec::new(soil, free, fixed, WHEEL, 9.81).unwrap_err().to_string()
    };
    assert!(message(&[], &[], "mud").starts_with("--soil: "));
    assert!(
        message(&[("phi".into(), 10.0, 95.0)], &[], "toyoura-sand").contains("the bound 95 is outside the valid range")
    );
    assert!(message(&[("zeta".into(), 0.0, 1.0)], &[], "toyoura-sand").contains("unknown soil parameter `zeta`"));
    assert!(
        message(&[("c".into(), 0.0, 1.0)], &[("c".into(), 5.0)], "toyoura-sand").contains("also given with --free")
    );
}
