//! Bad tables are refused with the file, line and column.

use rover_calibrate::{CalibrateError, TyreFitSpec, WheelTable};

fn refused(text: &str) -> String {
    let error = WheelTable::parse(text, "t.csv").unwrap_err();
    assert!(error.is_input_error());
    error.to_string()
}

#[test]
fn bad_tables_name_the_file_line_and_column() {
    assert_eq!(
        refused("# c\nslip,load_n\n0.1,20\n"),
        "t.csv: missing required column `drawbar_pull_n` (the header has: slip, load_n)"
    );
    assert_eq!(
        refused("slip,load_n,drawbar_pull_n\n0.1,20,3\n0.2,NaN,4\n"),
        "t.csv: line 3, column `load_n`: must be a finite number, got `NaN`"
    );
    assert_eq!(
        refused("slip,load_n,drawbar_pull_n\n1.5,20,3\n"),
        "t.csv: line 2, column `slip`: a slip must lie in [-1, 1], got 1.5"
    );
    assert_eq!(
        refused("slip,load_n,drawbar_pull_n\n0.5,0,3\n"),
        "t.csv: line 2, column `load_n`: a load must be greater than 0, got 0"
    );
    assert_eq!(
        refused("slip,load_n,drawbar_pull_n\n0.5,,3\n"),
        "t.csv: line 2, column `load_n`: empty, but this column needs a value in every row"
    );
    assert!(refused("slip,load_n,drawbar_pull_n\n0.5,3\n").contains("line 2"));
    assert_eq!(refused("# only\n"), "t.csv: no header line (the column names, comma separated)");
    assert!(refused("slip,skid_angle_deg,load_n,drawbar_pull_n\n0.1,90,20,1\n").contains("column `skid_angle_deg`"));
}

#[test]
fn bad_fit_specifications_are_refused() {
    let message = |r: Result<TyreFitSpec, CalibrateError>| r.unwrap_err().to_string();
    assert!(message(TyreFitSpec::new("nope", &[], &[], false)).starts_with("--model: unknown tyre model `nope`"));
    assert!(message(TyreFitSpec::new("lugre", &[], &[], false)).contains("dynamic model"));
    assert!(
        message(TyreFitSpec::new("linear", &[("k".into(), 0.0, 1.0)], &[], false))
            .contains("linear has no settable parameter `k`")
    );
    assert!(
        message(TyreFitSpec::new("pacejka-paper", &[("c".into(), 1.5, 2.5)], &[], false))
            .contains("the bound 2.5 is outside the valid range")
    );
    assert!(message(TyreFitSpec::new("linear", &[("slope".into(), 5.0, 1.0)], &[], false)).contains("LOW < HIGH"));
}
