//! The FMI 2.0 C API (standard section 2.1 and 4.2): each `fmi2…` function checks its
//! pointers, turns them into Rust values, calls the [`Instance`], and turns the result into
//! a status, with a line through the importer's logger for every error.
//!
//! The only unsafe code of the workspace is here: a C interface takes raw pointers, and
//! nothing else can read them. Every function body runs under `catch_unwind`, so that a
//! Rust panic never unwinds into the importer: it becomes `fmi2Error` and a log line, and
//! the instance is marked failed.
//!
//! The types are those of the standard's `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h`
//! (FMI 2.0.4), written out here: the `fmi-sys` crate has them too, but generates them with
//! bindgen (libclang) at build time and is made for importers.
#![allow(unsafe_code, non_snake_case, clippy::missing_safety_doc)]

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use crate::{FRICTION_RESOURCE, FmuError, Instance, SCENARIO_RESOURCE, guid};

type Fmi2Component = *mut c_void;
type Fmi2Status = c_int;
type Fmi2Boolean = c_int;
type Fmi2String = *const c_char;
type Fmi2ValueReference = u32;

const OK: Fmi2Status = 0;
const DISCARD: Fmi2Status = 2;
const ERROR: Fmi2Status = 3;
/// `fmi2Type`: only co-simulation.
const CO_SIMULATION: c_int = 1;
/// `fmi2StatusKind` values the status getters answer.
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

/// `fmi2CallbackLogger`: variadic, printf-style.
type Logger = Option<
    unsafe extern "C" fn(
        environment: *mut c_void,
        instance_name: Fmi2String,
        status: Fmi2Status,
        category: Fmi2String,
        message: Fmi2String,
        ...
    ),
>;

/// `fmi2CallbackFunctions`. The memory functions are not used
/// (`canNotUseMemoryManagementFunctions="true"`).
#[repr(C)]
pub struct CallbackFunctions {
    logger: Logger,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Fmi2Status)>,
    component_environment: *mut c_void,
}

/// What an `fmi2Component` points to.
struct Component {
    instance: Instance,
    name: CString,
    logger: Logger,
    environment: *mut c_void,
    logging_on: bool,
    /// Keeps the strings `fmi2GetString` returned alive until its next call.
    strings: Vec<CString>,
}

impl Component {
    fn log(&self, status: Fmi2Status, category: &CStr, message: &str) {
        if status < ERROR && !self.logging_on {
            return;
        }
        log_to(self.logger, self.environment, &self.name, status, category, message);
    }
}

fn log_to(logger: Logger, environment: *mut c_void, name: &CStr, status: Fmi2Status, category: &CStr, message: &str) {
    let Some(logger) = logger else { return };
    let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
    // SAFETY: the importer's logger, called as the standard defines it; the message goes as
    // a `%s` argument, so that a `%` in it is not read as a format.
    unsafe { logger(environment, name.as_ptr(), status, category.as_ptr(), c"%s".as_ptr(), message.as_ptr()) };
}

/// Runs `body` on the component behind `c`: a null component, an error and a panic all
/// become `fmi2Error`, with a log line for the last two.
fn with_component(
    c: Fmi2Component,
    call: &'static str,
    body: impl FnOnce(&mut Component) -> Result<Fmi2Status, FmuError>,
) -> Fmi2Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-null component is one `fmi2Instantiate` returned and `fmi2FreeInstance`
    // has not freed (the importer's side of the standard); an instance is used from one
    // thread at a time (standard section 2.1.5).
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

/// A C string, or `None` for a null pointer.
///
/// # Safety
/// A non-null `s` is a NUL-terminated string.
unsafe fn text<'a>(s: Fmi2String) -> Option<&'a str> {
    if s.is_null() {
        return None;
    }
    // SAFETY: as the function's contract.
    unsafe { CStr::from_ptr(s) }.to_str().ok()
}

/// The folder of a `file:` URI (`file:///tmp/x/resources/`, `file:/tmp/x/resources`),
/// percent-decoded.
fn uri_to_path(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = match rest.strip_prefix("//") {
        // An authority (`localhost`, or empty) before the path.
        Some(after) => &after[after.find('/')?..],
        None => rest,
    };
    let bytes = path.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?;
            decoded.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            decoded.push(bytes[i]);
            i += 1;
        }
    }
    Some(PathBuf::from(String::from_utf8(decoded).ok()?))
}

/// Reads the resources and builds the instance.
fn instantiate(resources: Option<&str>, expected_guid: Option<&str>) -> Result<Instance, String> {
    let uri = resources.ok_or("fmi2Instantiate: no resource location was given")?;
    let dir =
        uri_to_path(uri).ok_or_else(|| format!("fmi2Instantiate: the resource location {uri} is not a file: URI"))?;
    let scenario_file = dir.join(SCENARIO_RESOURCE);
    let scenario = std::fs::read_to_string(&scenario_file)
        .map_err(|e| format!("fmi2Instantiate: cannot read {}: {e}", scenario_file.display()))?;
    let friction_file = dir.join(FRICTION_RESOURCE);
    let friction = std::fs::read_to_string(&friction_file)
        .map_err(|e| format!("fmi2Instantiate: cannot read {}: {e}", friction_file.display()))?;
    let friction = friction.trim();
    let own = guid(&scenario, friction);
    if expected_guid != Some(own.as_str()) {
        return Err(format!(
            "fmi2Instantiate: the GUID {} is not this FMU's {own}: the model description and the resources come from different `rover fmu` runs",
            expected_guid.unwrap_or("(none)")
        ));
    }
    Instance::new(&scenario, &scenario_file.display().to_string(), friction).map_err(|e| e.to_string())
}

/// `fmi2GetTypesPlatform`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> Fmi2String {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> Fmi2String {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: null (after a log line) if the resources cannot be read, the GUID is
/// another FMU's, or the type is not co-simulation.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    functions: *const CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the importer passes NUL-terminated strings and a callback structure.
        let (name, guid, resources) = unsafe { (text(instance_name), text(fmu_guid), text(fmu_resource_location)) };
        let (logger, environment) = if functions.is_null() {
            (None, std::ptr::null_mut())
        } else {
            // SAFETY: a non-null pointer to the importer's callback structure.
            let functions = unsafe { &*functions };
            (functions.logger, functions.component_environment)
        };
        let name = CString::new(name.unwrap_or("rover")).unwrap_or_default();
        let fail = |message: &str| {
            log_to(logger, environment, &name, ERROR, c"logStatusError", message);
            std::ptr::null_mut()
        };
        if fmu_type != CO_SIMULATION {
            return fail("fmi2Instantiate: this FMU is for co-simulation only (fmi2CoSimulation)");
        }
        match instantiate(resources, guid) {
            Ok(instance) => {
                let component =
                    Component { instance, name, logger, environment, logging_on: logging_on != 0, strings: Vec::new() };
                Box::into_raw(Box::new(component)).cast::<c_void>()
            }
            Err(message) => fail(&message),
        }
    }));
    outcome.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    if !c.is_null() {
        // SAFETY: `c` came from `Box::into_raw` in `fmi2Instantiate` and is freed once.
        drop(unsafe { Box::from_raw(c.cast::<Component>()) });
    }
}

/// `fmi2SetDebugLogging`: categories are not told apart; errors are always logged.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    _n_categories: usize,
    _categories: *const Fmi2String,
) -> Fmi2Status {
    with_component(c, "fmi2SetDebugLogging", |component| {
        component.logging_on = logging_on != 0;
        Ok(OK)
    })
}

/// `fmi2SetupExperiment`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: Fmi2Boolean,
    _stop_time: f64,
) -> Fmi2Status {
    with_component(c, "fmi2SetupExperiment", |component| component.instance.setup_experiment(start_time).map(|()| OK))
}

/// `fmi2EnterInitializationMode`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    with_component(c, "fmi2EnterInitializationMode", |component| component.instance.enter_initialization().map(|()| OK))
}

/// `fmi2ExitInitializationMode`: builds the scenario with the parameters given.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    with_component(c, "fmi2ExitInitializationMode", |component| component.instance.exit_initialization().map(|()| OK))
}

/// `fmi2Terminate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    with_component(c, "fmi2Terminate", |component| component.instance.terminate().map(|()| OK))
}

/// `fmi2Reset`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    with_component(c, "fmi2Reset", |component| {
        component.instance.reset();
        Ok(OK)
    })
}

/// `fmi2GetReal`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut f64,
) -> Fmi2Status {
    with_component(c, "fmi2GetReal", |component| {
        // SAFETY: the importer passes `nvr` value references and room for `nvr` values.
        let (vr, value) = unsafe { (slice(vr, nvr)?, slice_mut(value, nvr)?) };
        for (r, v) in vr.iter().zip(value) {
            *v = component.instance.get_real(*r)?;
        }
        Ok(OK)
    })
}

/// `fmi2GetInteger`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut c_int,
) -> Fmi2Status {
    with_component(c, "fmi2GetInteger", |component| {
        // SAFETY: as fmi2GetReal.
        let (vr, value) = unsafe { (slice(vr, nvr)?, slice_mut(value, nvr)?) };
        for (r, v) in vr.iter().zip(value) {
            *v = component.instance.get_integer(*r)?;
        }
        Ok(OK)
    })
}

/// `fmi2GetBoolean`: the FMU has no Boolean variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_component(c, "fmi2GetBoolean", |_| {
        // SAFETY: as fmi2GetReal.
        let vr = unsafe { slice(vr, nvr)? };
        match vr.first() {
            Some(&vr) => Err(FmuError::ValueReference { vr, call: "fmi2GetBoolean" }),
            None => Ok(OK),
        }
    })
}

/// `fmi2GetString`: the strings stay valid until the next call on this instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    with_component(c, "fmi2GetString", |component| {
        // SAFETY: as fmi2GetReal.
        let (vr, value) = unsafe { (slice(vr, nvr)?, slice_mut(value, nvr)?) };
        component.strings.clear();
        for r in vr {
            let s = component.instance.get_string(*r)?;
            component.strings.push(CString::new(s).unwrap_or_default());
        }
        for (v, s) in value.iter_mut().zip(&component.strings) {
            *v = s.as_ptr();
        }
        Ok(OK)
    })
}

/// `fmi2SetReal`: inputs at any time, parameters before the end of initialisation.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const f64,
) -> Fmi2Status {
    with_component(c, "fmi2SetReal", |component| {
        // SAFETY: the importer passes `nvr` value references and `nvr` values.
        let (vr, value) = unsafe { (slice(vr, nvr)?, slice(value, nvr)?) };
        for (r, v) in vr.iter().zip(value) {
            component.instance.set_real(*r, *v)?;
        }
        Ok(OK)
    })
}

/// `fmi2SetInteger`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const c_int,
) -> Fmi2Status {
    with_component(c, "fmi2SetInteger", |component| {
        // SAFETY: as fmi2SetReal.
        let (vr, value) = unsafe { (slice(vr, nvr)?, slice(value, nvr)?) };
        for (r, v) in vr.iter().zip(value) {
            component.instance.set_integer(*r, *v)?;
        }
        Ok(OK)
    })
}

/// `fmi2SetBoolean`: the FMU has no Boolean variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *const Fmi2Boolean,
) -> Fmi2Status {
    with_component(c, "fmi2SetBoolean", |_| {
        // SAFETY: as fmi2SetReal.
        let vr = unsafe { slice(vr, nvr)? };
        match vr.first() {
            Some(&vr) => Err(FmuError::ValueReference { vr, call: "fmi2SetBoolean" }),
            None => Ok(OK),
        }
    })
}

/// `fmi2SetString`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    with_component(c, "fmi2SetString", |component| {
        // SAFETY: as fmi2SetReal.
        let (vr, value) = unsafe { (slice(vr, nvr)?, slice(value, nvr)?) };
        for (r, v) in vr.iter().zip(value) {
            // SAFETY: each value is a NUL-terminated string.
            let s =
                unsafe { text(*v) }.ok_or(FmuError::Unsupported("fmi2SetString: a null or non-UTF-8 string".into()))?;
            component.instance.set_string(*r, s)?;
        }
        Ok(OK)
    })
}

/// `fmi2DoStep`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    with_component(c, "fmi2DoStep", |component| {
        component.instance.do_step(current_communication_point, communication_step_size).map(|()| OK)
    })
}

/// `fmi2CancelStep`: steps are never asynchronous.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    with_component(c, "fmi2CancelStep", |_| {
        Err(FmuError::Unsupported("fmi2CancelStep: fmi2DoStep never returns fmi2Pending".into()))
    })
}

/// `fmi2GetStatus`: nothing is pending.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(c: Fmi2Component, _kind: c_int, _value: *mut Fmi2Status) -> Fmi2Status {
    with_component(c, "fmi2GetStatus", |_| Ok(DISCARD))
}

/// `fmi2GetRealStatus`: the last successful time.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: Fmi2Component, kind: c_int, value: *mut f64) -> Fmi2Status {
    with_component(c, "fmi2GetRealStatus", |component| {
        if kind != LAST_SUCCESSFUL_TIME || value.is_null() {
            return Ok(DISCARD);
        }
        let time = component.instance.time();
        // SAFETY: a non-null pointer to one real.
        unsafe { *value = time };
        Ok(OK)
    })
}

/// `fmi2GetIntegerStatus`: none.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: Fmi2Component, _kind: c_int, _value: *mut c_int) -> Fmi2Status {
    with_component(c, "fmi2GetIntegerStatus", |_| Ok(DISCARD))
}

/// `fmi2GetBooleanStatus`: the FMU never asks to terminate.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2Boolean) -> Fmi2Status {
    with_component(c, "fmi2GetBooleanStatus", |_| {
        if kind != TERMINATED || value.is_null() {
            return Ok(DISCARD);
        }
        // SAFETY: a non-null pointer to one Boolean.
        unsafe { *value = 0 };
        Ok(OK)
    })
}

/// `fmi2GetStringStatus`: none.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(c: Fmi2Component, _kind: c_int, _value: *mut Fmi2String) -> Fmi2Status {
    with_component(c, "fmi2GetStringStatus", |_| Ok(DISCARD))
}

fn no_state(call: &'static str) -> FmuError {
    FmuError::Unsupported(format!(
        "{call}: this FMU cannot save and restore its state (canGetAndSetFMUstate=\"false\"): its integrator's step history and the weight-transfer solver's warm start would have to be saved too; reset and replay instead"
    ))
}

/// `fmi2GetFMUstate`: not supported (see the capability flags).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, _state: *mut *mut c_void) -> Fmi2Status {
    with_component(c, "fmi2GetFMUstate", |_| Err(no_state("fmi2GetFMUstate")))
}

/// `fmi2SetFMUstate`: not supported.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, _state: *mut c_void) -> Fmi2Status {
    with_component(c, "fmi2SetFMUstate", |_| Err(no_state("fmi2SetFMUstate")))
}

/// `fmi2FreeFMUstate`: not supported.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, _state: *mut *mut c_void) -> Fmi2Status {
    with_component(c, "fmi2FreeFMUstate", |_| Err(no_state("fmi2FreeFMUstate")))
}

/// `fmi2SerializedFMUstateSize`: not supported.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    _state: *mut c_void,
    _size: *mut usize,
) -> Fmi2Status {
    with_component(c, "fmi2SerializedFMUstateSize", |_| Err(no_state("fmi2SerializedFMUstateSize")))
}

/// `fmi2SerializeFMUstate`: not supported.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    _state: *mut c_void,
    _bytes: *mut c_char,
    _size: usize,
) -> Fmi2Status {
    with_component(c, "fmi2SerializeFMUstate", |_| Err(no_state("fmi2SerializeFMUstate")))
}

/// `fmi2DeSerializeFMUstate`: not supported.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    _bytes: *const c_char,
    _size: usize,
    _state: *mut *mut c_void,
) -> Fmi2Status {
    with_component(c, "fmi2DeSerializeFMUstate", |_| Err(no_state("fmi2DeSerializeFMUstate")))
}

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    _unknown: *const Fmi2ValueReference,
    _n_unknown: usize,
    _known: *const Fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> Fmi2Status {
    with_component(c, "fmi2GetDirectionalDerivative", |_| {
        Err(FmuError::Unsupported(
            "fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative=\"false\")".into(),
        ))
    })
}

/// `fmi2SetRealInputDerivatives`: inputs are held, not interpolated (`canInterpolateInputs="false"`).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const c_int,
    _value: *const f64,
) -> Fmi2Status {
    with_component(c, "fmi2SetRealInputDerivatives", |_| {
        Err(FmuError::Unsupported(
            "fmi2SetRealInputDerivatives: the voltages are held over each step (canInterpolateInputs=\"false\")".into(),
        ))
    })
}

/// `fmi2GetRealOutputDerivatives`: not provided (`maxOutputDerivativeOrder="0"`).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> Fmi2Status {
    with_component(c, "fmi2GetRealOutputDerivatives", |_| {
        Err(FmuError::Unsupported("fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder=\"0\")".into()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_fmi2_error_and_fails_the_instance() {
        let scenario = rover_scenarios::builtin("straight-line").unwrap();
        let toml = rover_scenarios::to_toml(&scenario).unwrap();
        let component = Component {
            instance: Instance::new(&toml, "straight-line", "slip").unwrap(),
            name: CString::new("test").unwrap(),
            logger: None,
            environment: std::ptr::null_mut(),
            logging_on: false,
            strings: Vec::new(),
        };
        let c = Box::into_raw(Box::new(component)).cast::<c_void>();
        let status = with_component(c, "fmi2Test", |_| panic!("a bug"));
        assert_eq!(status, ERROR);
        // SAFETY: `c` is the box made above, freed once here.
        let component = unsafe { Box::from_raw(c.cast::<Component>()) };
        assert_eq!(component.instance.phase(), crate::Phase::Error);
        assert_eq!(with_component(std::ptr::null_mut(), "fmi2Test", |_| Ok(OK)), ERROR, "a null instance");
    }

    #[test]
    fn resource_uris_become_paths() {
        assert_eq!(uri_to_path("file:///tmp/a%20b/resources/"), Some(PathBuf::from("/tmp/a b/resources/")));
        assert_eq!(uri_to_path("file://localhost/tmp/x"), Some(PathBuf::from("/tmp/x")));
        assert_eq!(uri_to_path("file:/tmp/x"), Some(PathBuf::from("/tmp/x")));
        assert_eq!(uri_to_path("http://example.invalid/x"), None);
    }
}
