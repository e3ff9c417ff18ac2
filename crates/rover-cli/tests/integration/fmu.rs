//! `rover fmu`: the FMU's parts, and bad input refused with exit code 2 and nothing written.

use std::process::{Command, Output};

fn rover(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rover")).args(args).output().unwrap()
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rover-cli-fmu-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The names of the files in a zip, from its central directory (each entry's header
/// signature `PK\x01\x02`, its name 46 bytes on, of the length at offset 28).
fn zip_names(bytes: &[u8]) -> Vec<String> {
    let mut names = Vec::new();
    let mut i = 0;
    while i + 46 <= bytes.len() {
        if bytes[i..i + 4] == [0x50, 0x4b, 0x01, 0x02] {
            let len = usize::from(u16::from_le_bytes([bytes[i + 28], bytes[i + 29]]));
            names.push(String::from_utf8_lossy(&bytes[i + 46..i + 46 + len]).into_owned());
            i += 46 + len;
        } else {
            i += 1;
        }
    }
    names
}

#[test]
fn the_fmu_holds_its_description_library_and_scenario() {
    let dir = temp_dir("parts");
    let fmu = dir.join("rover.fmu");
    let out = rover(&["fmu", "serpentine-2d", "--out", fmu.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.starts_with(&format!("wrote {}", fmu.display())), "{stdout}");
    let names = zip_names(&std::fs::read(&fmu).unwrap());
    for part in
        ["modelDescription.xml", "binaries/linux64/rover_fmu.so", "resources/scenario.toml", "resources/friction.txt"]
    {
        assert!(names.iter().any(|n| n == part), "{part} not in {names:?}");
    }
    // A second time: refused without --force, replaced with it.
    let again = rover(&["fmu", "serpentine-2d", "--out", fmu.to_str().unwrap()]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("give --force"));
    assert!(rover(&["fmu", "serpentine-2d", "--out", fmu.to_str().unwrap(), "--force", "--quiet"]).status.success());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_is_refused_with_exit_code_2_and_nothing_written() {
    let dir = temp_dir("refused");
    let fmu = dir.join("rover.fmu");
    let bad_scenario = dir.join("bad.toml");
    std::fs::write(&bad_scenario, "name = \"x\"\nduration = -1.0\n").unwrap();
    for (args, message) in [
        (vec!["no-such-scenario"], "no-such-scenario"),
        (vec!["serpentine-mc"], "an FMU is one rover"),
        (vec!["slope-sweep"], "an FMU is one rover"),
        (vec!["straight-line", "--friction", "ice"], "--friction ice"),
        (vec!["straight-line", "--library", "/nonexistent/librover_fmu.so"], "--library /nonexistent"),
        (vec!["straight-line", "--library", "/dev/null", "--platform", "amiga"], "--platform amiga"),
        (vec![bad_scenario.to_str().unwrap()], "bad.toml"),
    ] {
        let mut all = vec!["fmu"];
        all.extend(&args);
        all.extend(["--out", fmu.to_str().unwrap()]);
        let out = rover(&all);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "{args:?} left a file");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_fmi_3_fmu_has_its_library_under_the_fmi_3_platform_name() {
    let dir = temp_dir("fmi3");
    let fmu = dir.join("rover3.fmu");
    let out = rover(&["fmu", "straight-line", "--fmi", "3", "--out", fmu.to_str().unwrap(), "--quiet"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let names = zip_names(&std::fs::read(&fmu).unwrap());
    assert!(names.iter().any(|n| n == "binaries/x86_64-linux/rover_fmu.so"), "{names:?}");
    assert!(!names.iter().any(|n| n.starts_with("binaries/linux64")), "{names:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}
