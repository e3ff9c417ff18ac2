//! FMI 2.0's C API (standard sections 2.1 and 4.2), over the shared pieces of `mod.rs`.

use std::ffi::{c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use super::{
    DISCARD, Logger, OK, Status, free, instantiate, no_state, no_variables_of_this_type, not_offered, read_each,
    read_strings, slice, slice_mut, text, with_component,
};
use crate::{FmuError, Instance};

type Fmi2Component = *mut c_void;
type Fmi2Status = Status;
type Fmi2Boolean = c_int;
type Fmi2String = *const c_char;
type Fmi2ValueReference = u32;

/// `fmi2Type`: only co-simulation.
const CO_SIMULATION: c_int = 1;
/// `fmi2StatusKind` values the status getters answer.
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

/// `fmi2CallbackLogger`: variadic, printf-style.
pub(super) type CallbackLogger = unsafe extern "C" fn(
    environment: *mut c_void,
    instance_name: Fmi2String,
    status: Fmi2Status,
    category: Fmi2String,
    message: Fmi2String,
    ...
);

/// `fmi2CallbackFunctions`. The memory functions are not used
/// (`canNotUseMemoryManagementFunctions="true"`).
#[repr(C)]
pub struct CallbackFunctions {
    logger: Option<CallbackLogger>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Fmi2Status)>,
    component_environment: *mut c_void,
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
        let dir = match resources {
            _ if fmu_type != CO_SIMULATION => {
                Err("fmi2Instantiate: this FMU is for co-simulation only (fmi2CoSimulation)".to_owned())
            }
            None => Err("fmi2Instantiate: no resource location was given".to_owned()),
            Some(uri) => uri_to_path(uri)
                .ok_or_else(|| format!("fmi2Instantiate: the resource location {uri} is not a file: URI")),
        };
        let logger = Logger::Fmi2(logger);
        instantiate(name, logger, environment, logging_on != 0, dir, guid, "fmi2Instantiate")
    }));
    outcome.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    // SAFETY: `c` came from fmi2Instantiate and is freed once (the importer's side).
    unsafe { free(c) };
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
        read_each(component, vr, value, Instance::get_real)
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
        read_each(component, vr, value, |instance, r| instance.get_integer(r))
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
        no_variables_of_this_type(vr, "fmi2GetBoolean")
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
        read_strings(component, vr, value)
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
        no_variables_of_this_type(vr, "fmi2SetBoolean")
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
    with_component(c, "fmi2CancelStep", |_| Err(not_offered("fmi2CancelStep", "fmi2DoStep never returns fmi2Pending")))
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
        Err(not_offered("fmi2GetDirectionalDerivative", "providesDirectionalDerivative=\"false\""))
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
        Err(not_offered(
            "fmi2SetRealInputDerivatives",
            "the voltages are held over each step: canInterpolateInputs=\"false\"",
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
        Err(not_offered("fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder=\"0\""))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris_become_paths() {
        assert_eq!(uri_to_path("file:///tmp/a%20b/resources/"), Some(PathBuf::from("/tmp/a b/resources/")));
        assert_eq!(uri_to_path("file://localhost/tmp/x"), Some(PathBuf::from("/tmp/x")));
        assert_eq!(uri_to_path("file:/tmp/x"), Some(PathBuf::from("/tmp/x")));
        assert_eq!(uri_to_path("file:///tmp/trailing%2"), Some(PathBuf::from("/tmp/trailing%2")));
        assert_eq!(uri_to_path("http://example.invalid/x"), None);
    }
}
