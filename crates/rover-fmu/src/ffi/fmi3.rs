//! FMI 3.0's C API for co-simulation (standard sections 2.2 and 4.2), over the shared
//! pieces of `mod.rs`. Every function of the standard is exported (importers such as FMPy
//! bind all of them, model exchange's too); those the FMU does not offer return
//! `fmi3Error` with the reason.

use std::ffi::{c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use super::{
    Logger, OK, Status, free, instantiate, no_state, no_variables_of_this_type, not_offered, read_strings, slice,
    slice_mut, text, with_component,
};
use crate::{FmuError, TIME_VALUE_REFERENCE};

type Fmi3Instance = *mut c_void;
type Fmi3String = *const c_char;
type Fmi3ValueReference = u32;
type Fmi3FmuState = *mut c_void;

/// `fmi3LogMessageCallback`.
pub(super) type LogMessageCallback =
    unsafe extern "C" fn(environment: *mut c_void, status: Status, category: Fmi3String, message: Fmi3String);

/// The value references and their values, with FMI 3's separate count of values (one per
/// variable here: every variable is a scalar).
///
/// # Safety
/// As [`slice`] for both arrays.
unsafe fn pairs<'a, T>(
    vrs: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    call: &'static str,
) -> Result<(&'a [u32], &'a mut [T]), FmuError> {
    if n_values != nvr {
        return Err(FmuError::Unsupported(format!(
            "{call}: {n_values} values for {nvr} value references; every variable of this FMU is a scalar"
        )));
    }
    // SAFETY: as the function's contract.
    unsafe { Ok((slice(vrs, nvr)?, slice_mut(values, n_values)?)) }
}

/// `fmi3GetVersion`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> Fmi3String {
    c"3.0".as_ptr()
}

/// `fmi3SetDebugLogging`: categories are not told apart; errors are always logged.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: Fmi3Instance,
    logging_on: bool,
    _n_categories: usize,
    _categories: *const Fmi3String,
) -> Status {
    with_component(instance, "fmi3SetDebugLogging", |component| {
        component.logging_on = logging_on;
        Ok(OK)
    })
}

/// `fmi3InstantiateCoSimulation`: null (after a log line) if the resources cannot be read
/// or the instantiation token is another FMU's. The FMU has no event mode and never
/// returns early, so `eventModeUsed` and `earlyReturnAllowed` change nothing.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    resource_path: Fmi3String,
    _visible: bool,
    logging_on: bool,
    _event_mode_used: bool,
    _early_return_allowed: bool,
    _required_intermediate_variables: *const Fmi3ValueReference,
    _n_required_intermediate_variables: usize,
    instance_environment: *mut c_void,
    log_message: Option<LogMessageCallback>,
    _intermediate_update: *const c_void,
) -> Fmi3Instance {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the importer passes NUL-terminated strings.
        let (name, token, resources) = unsafe { (text(instance_name), text(instantiation_token), text(resource_path)) };
        // FMI 3 gives the resource folder as a path (with a trailing separator), not a URI.
        let dir = resources.map(PathBuf::from).ok_or_else(|| {
            "fmi3InstantiateCoSimulation: no resource path was given: this FMU reads its scenario from resources/"
                .to_owned()
        });
        let logger = Logger::Fmi3(log_message);
        instantiate(name, logger, instance_environment, logging_on, dir, token, "fmi3InstantiateCoSimulation")
    }));
    outcome.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange`: not offered (co-simulation only); null after a log line.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instance_name: Fmi3String,
    _instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: bool,
    _logging_on: bool,
    instance_environment: *mut c_void,
    log_message: Option<LogMessageCallback>,
) -> Fmi3Instance {
    refuse_interface(instance_name, instance_environment, log_message, "model exchange")
}

/// `fmi3InstantiateScheduledExecution`: not offered; null after a log line.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instance_name: Fmi3String,
    _instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: bool,
    _logging_on: bool,
    instance_environment: *mut c_void,
    log_message: Option<LogMessageCallback>,
    _clock_update: *const c_void,
    _lock_preemption: *const c_void,
    _unlock_preemption: *const c_void,
) -> Fmi3Instance {
    refuse_interface(instance_name, instance_environment, log_message, "scheduled execution")
}

fn refuse_interface(
    name: Fmi3String,
    environment: *mut c_void,
    log_message: Option<LogMessageCallback>,
    interface: &str,
) -> Fmi3Instance {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the importer passes a NUL-terminated name.
        let name = std::ffi::CString::new(unsafe { text(name) }.unwrap_or("rover")).unwrap_or_default();
        let message = format!("this FMU offers co-simulation only, not {interface}");
        super::log_to(Logger::Fmi3(log_message), environment, &name, super::ERROR, c"logStatusError", &message);
    }));
    let _ = outcome;
    std::ptr::null_mut()
}

/// `fmi3FreeInstance`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: Fmi3Instance) {
    // SAFETY: `instance` came from fmi3InstantiateCoSimulation and is freed once.
    unsafe { free(instance) };
}

/// `fmi3EnterInitializationMode`: the start time (the tolerance and stop time are the
/// scenario's: its integrator settings are parameters).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: Fmi3Instance,
    _tolerance_defined: bool,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: bool,
    _stop_time: f64,
) -> Status {
    with_component(instance, "fmi3EnterInitializationMode", |component| {
        component.instance.setup_experiment(start_time)?;
        component.instance.enter_initialization().map(|()| OK)
    })
}

/// `fmi3ExitInitializationMode`: builds the scenario with the parameters given; the
/// instance is then in step mode (no event mode).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: Fmi3Instance) -> Status {
    with_component(instance, "fmi3ExitInitializationMode", |component| {
        component.instance.exit_initialization().map(|()| OK)
    })
}

/// `fmi3Terminate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: Fmi3Instance) -> Status {
    with_component(instance, "fmi3Terminate", |component| component.instance.terminate().map(|()| OK))
}

/// `fmi3Reset`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: Fmi3Instance) -> Status {
    with_component(instance, "fmi3Reset", |component| {
        component.instance.reset();
        Ok(OK)
    })
}

/// `fmi3GetFloat64`: the outputs, inputs and parameters, and `time` (value reference 0).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: Fmi3Instance,
    vrs: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut f64,
    n_values: usize,
) -> Status {
    with_component(instance, "fmi3GetFloat64", |component| {
        // SAFETY: the importer passes `nvr` value references and room for `n_values` values.
        let (vrs, values) = unsafe { pairs(vrs, nvr, values, n_values, "fmi3GetFloat64")? };
        for (&vr, value) in vrs.iter().zip(values) {
            *value =
                if vr == TIME_VALUE_REFERENCE { component.instance.time() } else { component.instance.get_real(vr)? };
        }
        Ok(OK)
    })
}

/// `fmi3GetInt32`: the integer parameters.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: Fmi3Instance,
    vrs: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut i32,
    n_values: usize,
) -> Status {
    with_component(instance, "fmi3GetInt32", |component| {
        // SAFETY: as fmi3GetFloat64.
        let (vrs, values) = unsafe { pairs(vrs, nvr, values, n_values, "fmi3GetInt32")? };
        for (&vr, value) in vrs.iter().zip(values) {
            *value = component.instance.get_integer(vr)?;
        }
        Ok(OK)
    })
}

/// `fmi3GetString`: the strings stay valid until the next call on this instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetString(
    instance: Fmi3Instance,
    vrs: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut Fmi3String,
    n_values: usize,
) -> Status {
    with_component(instance, "fmi3GetString", |component| {
        // SAFETY: as fmi3GetFloat64.
        let (vrs, values) = unsafe { pairs(vrs, nvr, values, n_values, "fmi3GetString")? };
        read_strings(component, vrs, values)
    })
}

/// `fmi3SetFloat64`: inputs at any time, parameters before the end of initialisation.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: Fmi3Instance,
    vrs: *const Fmi3ValueReference,
    nvr: usize,
    values: *const f64,
    n_values: usize,
) -> Status {
    with_component(instance, "fmi3SetFloat64", |component| {
        // SAFETY: the importer passes `nvr` value references and `n_values` values.
        let (vrs, values) = unsafe { pairs(vrs, nvr, values.cast_mut(), n_values, "fmi3SetFloat64")? };
        for (&vr, &value) in vrs.iter().zip(values.iter()) {
            if vr == TIME_VALUE_REFERENCE {
                return Err(FmuError::NotSettable { name: "time".into(), why: "it is the independent variable" });
            }
            component.instance.set_real(vr, value)?;
        }
        Ok(OK)
    })
}

/// `fmi3SetInt32`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: Fmi3Instance,
    vrs: *const Fmi3ValueReference,
    nvr: usize,
    values: *const i32,
    n_values: usize,
) -> Status {
    with_component(instance, "fmi3SetInt32", |component| {
        // SAFETY: as fmi3SetFloat64.
        let (vrs, values) = unsafe { pairs(vrs, nvr, values.cast_mut(), n_values, "fmi3SetInt32")? };
        for (&vr, &value) in vrs.iter().zip(values.iter()) {
            component.instance.set_integer(vr, value)?;
        }
        Ok(OK)
    })
}

/// `fmi3SetString`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetString(
    instance: Fmi3Instance,
    vrs: *const Fmi3ValueReference,
    nvr: usize,
    values: *const Fmi3String,
    n_values: usize,
) -> Status {
    with_component(instance, "fmi3SetString", |component| {
        // SAFETY: as fmi3SetFloat64.
        let (vrs, values) = unsafe { pairs(vrs, nvr, values.cast_mut(), n_values, "fmi3SetString")? };
        for (&vr, &value) in vrs.iter().zip(values.iter()) {
            // SAFETY: each value is a NUL-terminated string.
            let s = unsafe { text(value) }
                .ok_or_else(|| FmuError::Unsupported("fmi3SetString: a null or non-UTF-8 string".into()))?;
            component.instance.set_string(vr, s)?;
        }
        Ok(OK)
    })
}

/// `fmi3DoStep`: never an event, never early, never a request to terminate.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: Fmi3Instance,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior_to_current_point: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Status {
    with_component(instance, "fmi3DoStep", |component| {
        let result = component.instance.do_step(current_communication_point, communication_step_size);
        let time = component.instance.time();
        // SAFETY: each non-null pointer is the importer's room for one value.
        unsafe {
            for flag in [event_handling_needed, terminate_simulation, early_return] {
                if !flag.is_null() {
                    *flag = false;
                }
            }
            if !last_successful_time.is_null() {
                *last_successful_time = time;
            }
        }
        result.map(|()| OK)
    })
}

/// Getters (`*mut`) and setters (`*const`) of the types the FMU has no variables of: fine
/// for no value references.
macro_rules! no_variables {
    ($($name:ident: *$access:ident $ty:ty),* $(,)?) => {$(
        #[doc = concat!("`", stringify!($name), "`: the FMU has no variables of this type.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            instance: Fmi3Instance,
            vrs: *const Fmi3ValueReference,
            nvr: usize,
            _values: *$access $ty,
            _n_values: usize,
        ) -> Status {
            with_component(instance, stringify!($name), |_| {
                // SAFETY: the importer passes `nvr` value references.
                let vrs = unsafe { slice(vrs, nvr)? };
                no_variables_of_this_type(vrs, stringify!($name))
            })
        }
    )*};
}

no_variables!(
    fmi3GetFloat32: *mut f32, fmi3GetInt8: *mut i8, fmi3GetUInt8: *mut u8, fmi3GetInt16: *mut i16,
    fmi3GetUInt16: *mut u16, fmi3GetUInt32: *mut u32, fmi3GetInt64: *mut i64, fmi3GetUInt64: *mut u64,
    fmi3GetBoolean: *mut bool,
    fmi3SetFloat32: *const f32, fmi3SetInt8: *const i8, fmi3SetUInt8: *const u8, fmi3SetInt16: *const i16,
    fmi3SetUInt16: *const u16, fmi3SetUInt32: *const u32, fmi3SetInt64: *const i64, fmi3SetUInt64: *const u64,
    fmi3SetBoolean: *const bool,
);

/// Functions the FMU does not offer, each with its exact C signature (after the instance)
/// and the capability flag or reason that says so.
macro_rules! not_offered_fn {
    ($($name:ident($($ty:ty),*) $why:literal;)*) => {$(
        #[doc = concat!("`", stringify!($name), "`: not offered (", $why, ").")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(instance: Fmi3Instance, $(_: $ty),*) -> Status {
            with_component(instance, stringify!($name), |_| Err(not_offered(stringify!($name), $why)))
        }
    )*};
}

not_offered_fn! {
    fmi3GetBinary(*const Fmi3ValueReference, usize, *mut usize, *mut *const u8, usize) "the FMU has no binary variables";
    fmi3SetBinary(*const Fmi3ValueReference, usize, *const usize, *const *const u8, usize) "the FMU has no binary variables";
    fmi3GetClock(*const Fmi3ValueReference, usize, *mut bool) "the FMU has no clocks";
    fmi3SetClock(*const Fmi3ValueReference, usize, *const bool) "the FMU has no clocks";
    fmi3EnterEventMode() "hasEventMode=\"false\"";
    fmi3EnterStepMode() "hasEventMode=\"false\": the instance is in step mode after initialisation";
    fmi3EnterConfigurationMode() "the FMU has no structural parameters";
    fmi3ExitConfigurationMode() "the FMU has no structural parameters";
    fmi3EvaluateDiscreteStates() "co-simulation without event mode";
    fmi3UpdateDiscreteStates(*mut bool, *mut bool, *mut bool, *mut bool, *mut bool, *mut f64) "co-simulation without event mode";
    fmi3GetNumberOfVariableDependencies(Fmi3ValueReference, *mut usize) "the dependencies are in the model description's ModelStructure";
    fmi3GetVariableDependencies(Fmi3ValueReference, *mut usize, *mut Fmi3ValueReference, *mut usize, *mut c_int, usize) "the dependencies are in the model description's ModelStructure";
    fmi3GetDirectionalDerivative(*const Fmi3ValueReference, usize, *const Fmi3ValueReference, usize, *const f64, usize, *mut f64, usize) "providesDirectionalDerivatives=\"false\"";
    fmi3GetAdjointDerivative(*const Fmi3ValueReference, usize, *const Fmi3ValueReference, usize, *const f64, usize, *mut f64, usize) "providesAdjointDerivatives=\"false\"";
    fmi3GetOutputDerivatives(*const Fmi3ValueReference, usize, *const i32, *mut f64, usize) "maxOutputDerivativeOrder=\"0\"";
    fmi3GetIntervalDecimal(*const Fmi3ValueReference, usize, *mut f64, *mut c_int) "the FMU has no clocks";
    fmi3GetIntervalFraction(*const Fmi3ValueReference, usize, *mut u64, *mut u64, *mut c_int) "the FMU has no clocks";
    fmi3GetShiftDecimal(*const Fmi3ValueReference, usize, *mut f64) "the FMU has no clocks";
    fmi3GetShiftFraction(*const Fmi3ValueReference, usize, *mut u64, *mut u64) "the FMU has no clocks";
    fmi3SetIntervalDecimal(*const Fmi3ValueReference, usize, *const f64) "the FMU has no clocks";
    fmi3SetIntervalFraction(*const Fmi3ValueReference, usize, *const u64, *const u64) "the FMU has no clocks";
    fmi3SetShiftDecimal(*const Fmi3ValueReference, usize, *const f64) "the FMU has no clocks";
    fmi3SetShiftFraction(*const Fmi3ValueReference, usize, *const u64, *const u64) "the FMU has no clocks";
    fmi3ActivateModelPartition(Fmi3ValueReference, f64) "co-simulation only, not scheduled execution";
    // Model exchange's functions: exported because importers bind the whole API.
    fmi3EnterContinuousTimeMode() "co-simulation only, not model exchange";
    fmi3CompletedIntegratorStep(bool, *mut bool, *mut bool) "co-simulation only, not model exchange";
    fmi3SetTime(f64) "co-simulation only, not model exchange";
    fmi3SetContinuousStates(*const f64, usize) "co-simulation only, not model exchange";
    fmi3GetContinuousStateDerivatives(*mut f64, usize) "co-simulation only, not model exchange";
    fmi3GetEventIndicators(*mut f64, usize) "co-simulation only, not model exchange";
    fmi3GetContinuousStates(*mut f64, usize) "co-simulation only, not model exchange";
    fmi3GetNominalsOfContinuousStates(*mut f64, usize) "co-simulation only, not model exchange";
    fmi3GetNumberOfEventIndicators(*mut usize) "co-simulation only, not model exchange";
    fmi3GetNumberOfContinuousStates(*mut usize) "co-simulation only, not model exchange";
}

/// FMU state functions: not supported (`canGetAndSetFMUState="false"`).
macro_rules! no_state_fn {
    ($($name:ident($($ty:ty),*);)*) => {$(
        #[doc = concat!("`", stringify!($name), "`: not supported (canGetAndSetFMUState=\"false\").")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(instance: Fmi3Instance, $(_: $ty),*) -> Status {
            with_component(instance, stringify!($name), |_| Err(no_state(stringify!($name))))
        }
    )*};
}

no_state_fn! {
    fmi3GetFMUState(*mut Fmi3FmuState);
    fmi3SetFMUState(Fmi3FmuState);
    fmi3FreeFMUState(*mut Fmi3FmuState);
    fmi3SerializedFMUStateSize(Fmi3FmuState, *mut usize);
    fmi3SerializeFMUState(Fmi3FmuState, *mut u8, usize);
    fmi3DeserializeFMUState(*const u8, usize, *mut Fmi3FmuState);
}
