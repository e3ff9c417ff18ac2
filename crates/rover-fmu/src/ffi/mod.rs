//! The C APIs of FMI 2.0 (`fmi2.rs`, standard sections 2.1 and 4.2) and FMI 3.0
//! (`fmi3.rs`, sections 2.2 and 4.2): each `fmi…` function checks its pointers, turns them
//! into Rust values, calls the [`Instance`], and turns the result into a status, with a
//! line through the importer's logger for every error. What both share is here.
//!
//! The only unsafe code of the workspace is in this module: a C interface takes raw
//! pointers, and nothing else can read them. Every function body runs under
//! `catch_unwind`, so that a Rust panic never unwinds into the importer: it becomes an
//! error status and a log line, and the instance is marked failed.
//!
//! The types are those of the standards' headers (`fmi2TypesPlatform.h`,
//! `fmi2FunctionTypes.h` of FMI 2.0.4; `fmi3PlatformTypes.h`, `fmi3FunctionTypes.h` of FMI
//! 3.0), written out in each file: the `fmi-sys` crate has them too, but generates them
//! with bindgen (libclang) at build time and is made for importers.
#![allow(unsafe_code, non_snake_case, clippy::missing_safety_doc)]

mod fmi2;
mod fmi3;

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use crate::{FRICTION_RESOURCE, FmuError, Instance, SCENARIO_RESOURCE, guid};

/// A status, the same numbers in FMI 2 (`fmi2Status`) and FMI 3 (`fmi3Status`).
type Status = c_int;
const OK: Status = 0;
const DISCARD: Status = 2;
const ERROR: Status = 3;

/// The importer's logger, as each standard defines it.
#[derive(Clone, Copy)]
enum Logger {
    /// `fmi2CallbackLogger`: variadic, printf-style, with the instance's name.
    Fmi2(Option<fmi2::CallbackLogger>),
    /// `fmi3LogMessageCallback`: the message as it is.
    Fmi3(Option<fmi3::LogMessageCallback>),
}

/// What an instance pointer points to, in either version.
struct Component {
    instance: Instance,
    name: CString,
    logger: Logger,
    environment: *mut c_void,
    logging_on: bool,
    /// Keeps the strings a string getter returned alive until its next call.
    strings: Vec<CString>,
}

impl Component {
    fn log(&self, status: Status, category: &CStr, message: &str) {
        if status < ERROR && !self.logging_on {
            return;
        }
        log_to(self.logger, self.environment, &self.name, status, category, message);
    }
}

fn log_to(logger: Logger, environment: *mut c_void, name: &CStr, status: Status, category: &CStr, message: &str) {
    let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
    match logger {
        // SAFETY: the importer's logger, called as FMI 2 defines it; the message goes as a
        // `%s` argument, so that a `%` in it is not read as a format.
        Logger::Fmi2(Some(logger)) => unsafe {
            logger(environment, name.as_ptr(), status, category.as_ptr(), c"%s".as_ptr(), message.as_ptr());
        },
        // SAFETY: the importer's logger, called as FMI 3 defines it.
        Logger::Fmi3(Some(logger)) => unsafe { logger(environment, status, category.as_ptr(), message.as_ptr()) },
        Logger::Fmi2(None) | Logger::Fmi3(None) => {}
    }
}

/// Runs `body` on the component behind `c`: a null component, an error and a panic all
/// become `fmi2Error`/`fmi3Error`, with a log line for the last two.
fn with_component(
    c: *mut c_void,
    call: &'static str,
    body: impl FnOnce(&mut Component) -> Result<Status, FmuError>,
) -> Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-null instance is one the instantiate function returned and the free
    // function has not freed (the importer's side of the standard); an instance is used
    // from one thread at a time (FMI 2.0 section 2.1.5, FMI 3.0 section 2.2.2).
    let component = unsafe { &mut *c.cast::<Component>() };
    match catch_unwind(AssertUnwindSafe(|| body(component))) {
        Ok(Ok(status)) => status,
        Ok(Err(error)) => {
            component.log(ERROR, c"logStatusError", &error.to_string());
            ERROR
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            component.instance.fail();
            component.log(ERROR, c"logStatusError", &format!("{call}: internal error (a Rust panic): {what}"));
            ERROR
        }
    }
}

/// A new component, as the raw instance pointer handed to the importer.
fn into_raw(component: Component) -> *mut c_void {
    Box::into_raw(Box::new(component)).cast::<c_void>()
}

/// Frees what [`into_raw`] made.
///
/// # Safety
/// `c` is null or came from [`into_raw`] and is freed once.
unsafe fn free(c: *mut c_void) {
    if !c.is_null() {
        // SAFETY: as the function's contract.
        drop(unsafe { Box::from_raw(c.cast::<Component>()) });
    }
}

/// The `n` elements at `pointer`, or an empty slice for `n = 0`.
///
/// # Safety
/// For `n > 0`, `pointer` points to `n` initialised elements (the importer's side).
unsafe fn slice<'a, T>(pointer: *const T, n: usize) -> Result<&'a [T], FmuError> {
    if n == 0 {
        return Ok(&[]);
    }
    if pointer.is_null() {
        return Err(FmuError::Unsupported("a null array was given with a non-zero length".into()));
    }
    // SAFETY: as the function's contract.
    Ok(unsafe { std::slice::from_raw_parts(pointer, n) })
}

/// As [`slice`], to write to.
///
/// # Safety
/// For `n > 0`, `pointer` points to `n` writable elements.
unsafe fn slice_mut<'a, T>(pointer: *mut T, n: usize) -> Result<&'a mut [T], FmuError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if pointer.is_null() {
        return Err(FmuError::Unsupported("a null array was given with a non-zero length".into()));
    }
    // SAFETY: as the function's contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(pointer, n) })
}

/// A C string, or `None` for a null pointer or text that is not UTF-8.
///
/// # Safety
/// A non-null `s` is a NUL-terminated string.
unsafe fn text<'a>(s: *const c_char) -> Option<&'a str> {
    if s.is_null() {
        return None;
    }
    // SAFETY: as the function's contract.
    unsafe { CStr::from_ptr(s) }.to_str().ok()
}

/// Reads the resources in `dir` and builds the instance, if `expected_token` (FMI 2's
/// GUID, FMI 3's instantiation token) is the one of these resources.
fn instance_from_resources(dir: &Path, expected_token: Option<&str>, call: &str) -> Result<Instance, String> {
    let scenario_file = dir.join(SCENARIO_RESOURCE);
    let scenario = std::fs::read_to_string(&scenario_file)
        .map_err(|e| format!("{call}: cannot read {}: {e}", scenario_file.display()))?;
    let friction_file = dir.join(FRICTION_RESOURCE);
    let friction = std::fs::read_to_string(&friction_file)
        .map_err(|e| format!("{call}: cannot read {}: {e}", friction_file.display()))?;
    let friction = friction.trim();
    let own = guid(&scenario, friction);
    if expected_token != Some(own.as_str()) {
        return Err(format!(
            "{call}: the token {} is not this FMU's {own}: the model description and the resources come from different `rover fmu` runs",
            expected_token.unwrap_or("(none)")
        ));
    }
    Instance::new(&scenario, &scenario_file.display().to_string(), friction).map_err(|e| e.to_string())
}

/// The common part of both versions' instantiate functions: the component, or null
/// after a log line.
fn instantiate(
    name: Option<&str>,
    logger: Logger,
    environment: *mut c_void,
    logging_on: bool,
    resources: Result<PathBuf, String>,
    token: Option<&str>,
    call: &str,
) -> *mut c_void {
    let name = CString::new(name.unwrap_or("rover")).unwrap_or_default();
    let instance = resources.and_then(|dir| instance_from_resources(&dir, token, call));
    match instance {
        Ok(instance) => into_raw(Component { instance, name, logger, environment, logging_on, strings: Vec::new() }),
        Err(message) => {
            log_to(logger, environment, &name, ERROR, c"logStatusError", &message);
            std::ptr::null_mut()
        }
    }
}

/// Reads values one by one with `read` into `values`.
fn read_each<T>(
    component: &mut Component,
    vrs: &[u32],
    values: &mut [T],
    mut read: impl FnMut(&mut Instance, u32) -> Result<T, FmuError>,
) -> Result<Status, FmuError> {
    for (vr, value) in vrs.iter().zip(values) {
        *value = read(&mut component.instance, *vr)?;
    }
    Ok(OK)
}

/// The strings of `vrs` into `values`, kept alive in the component until the next call.
fn read_strings(component: &mut Component, vrs: &[u32], values: &mut [*const c_char]) -> Result<Status, FmuError> {
    component.strings.clear();
    for vr in vrs {
        let s = component.instance.get_string(*vr)?;
        component.strings.push(CString::new(s).unwrap_or_default());
    }
    for (v, s) in values.iter_mut().zip(&component.strings) {
        *v = s.as_ptr();
    }
    Ok(OK)
}

/// A getter or setter of a type the FMU has no variable of: fine for no value references.
fn no_variables_of_this_type(vrs: &[u32], call: &'static str) -> Result<Status, FmuError> {
    match vrs.first() {
        Some(&vr) => Err(FmuError::ValueReference { vr, call }),
        None => Ok(OK),
    }
}

fn no_state(call: &'static str) -> FmuError {
    FmuError::Unsupported(format!(
        "{call}: this FMU cannot save and restore its state (canGetAndSetFMUstate is false): its integrator's step history and the rover's last evaluation would have to be saved too; reset and replay instead"
    ))
}

/// An FMI function the FMU does not offer, with the capability flag that says so.
fn not_offered(call: &'static str, why: &str) -> FmuError {
    FmuError::Unsupported(format!("{call}: not offered ({why})"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_an_error_status_and_fails_the_instance() {
        let scenario = rover_scenarios::builtin("straight-line").unwrap();
        let toml = rover_scenarios::to_toml(&scenario).unwrap();
        let c = into_raw(Component {
            instance: Instance::new(&toml, "straight-line", "slip").unwrap(),
            name: CString::new("test").unwrap(),
            logger: Logger::Fmi3(None),
            environment: std::ptr::null_mut(),
            logging_on: false,
            strings: Vec::new(),
        });
        let status = with_component(c, "fmiTest", |_| panic!("a bug"));
        assert_eq!(status, ERROR);
        // SAFETY: `c` is the component made above; it is read, then freed once.
        let phase = unsafe { &*c.cast::<Component>() }.instance.phase();
        assert_eq!(phase, crate::Phase::Error);
        // SAFETY: as above.
        unsafe { free(c) };
        assert_eq!(with_component(std::ptr::null_mut(), "fmiTest", |_| Ok(OK)), ERROR, "a null instance");
    }
}
