//! Key paths of varied fields: `rover.mass`, `rover.inertia[2]`, and `[*]` for every element
//! of an array (`rover.wheels[*].tyre.mu_max`), resolved against the scenario written out as
//! TOML (what `rover show` prints: every field present).

use toml::{Table, Value};

use crate::parse::{value_at, value_at_mut};

/// The concrete fields a key path names, and what kind of number they hold.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Target {
    /// One path per field (`[*]` expanded), in array order.
    pub paths: Vec<String>,
    /// Whether the fields hold integers (they then take only whole values).
    pub integer: bool,
}

/// Resolves `pattern` in `doc`.
///
/// # Errors
/// A message (without the path) saying why it names no numeric field.
pub(crate) fn resolve(doc: &Table, pattern: &str) -> Result<Target, String> {
    let mut paths = Vec::new();
    expand(doc, pattern, &mut paths)?;
    let mut integer = None;
    for path in &paths {
        let is_integer = match value_at(doc, path)? {
            Some(Value::Float(_)) => false,
            Some(Value::Integer(_)) => true,
            Some(Value::Array(_)) => {
                return Err(format!("{path} is an array; name one element, as {path}[0], or all with {path}[*]"));
            }
            Some(Value::Table(table)) => {
                let keys: Vec<&str> = table.keys().map(String::as_str).collect();
                return Err(format!("{path} is a table, not a number; its keys: {}", keys.join(", ")));
            }
            Some(other) => return Err(format!("{path} holds {}, not a number", other.type_str())),
            None => return Err(missing(doc, path)),
        };
        if integer.is_some_and(|i| i != is_integer) {
            return Err("the fields it names mix integers and decimals".into());
        }
        integer = Some(is_integer);
    }
    Ok(Target { paths, integer: integer.unwrap_or(false) })
}

/// Writes `value` at the concrete `path` of `doc` (an integer field gets the integer).
pub(crate) fn set(doc: &mut Table, path: &str, value: f64, integer: bool) {
    if let Ok(Some(slot)) = value_at_mut(doc, path) {
        // Whole and in range: checked when the study was planned.
        *slot = if integer { Value::Integer(value as i64) } else { Value::Float(value) };
    }
}

/// Expands every `[*]` of `pattern` against the arrays of `doc`.
fn expand(doc: &Table, pattern: &str, out: &mut Vec<String>) -> Result<(), String> {
    let Some(star) = pattern.find("[*]") else {
        out.push(pattern.to_string());
        return Ok(());
    };
    let (prefix, rest) = (&pattern[..star], &pattern[star + 3..]);
    match value_at(doc, prefix)? {
        Some(Value::Array(items)) if !items.is_empty() => {
            for index in 0..items.len() {
                expand(doc, &format!("{prefix}[{index}]{rest}"), out)?;
            }
            Ok(())
        }
        Some(Value::Array(_)) => Err(format!("{prefix} is an empty array")),
        Some(_) => Err(format!("{prefix} is not an array, so [*] does not apply")),
        None => Err(missing(doc, prefix)),
    }
}

/// Why `path` is not in `doc`: the keys its parent table does have.
fn missing(doc: &Table, path: &str) -> String {
    let parent = path.rfind(['.', '[']).map_or("", |cut| &path[..cut]);
    let keys = if parent.is_empty() {
        Some(doc.keys().map(String::as_str).collect::<Vec<_>>())
    } else {
        match value_at(doc, parent) {
            Ok(Some(Value::Table(table))) => Some(table.keys().map(String::as_str).collect()),
            _ => None,
        }
    };
    match keys {
        Some(keys) => format!(
            "{path}: no such field (the scenario as `rover show` prints it has, under {}: {})",
            if parent.is_empty() { "the top" } else { parent },
            keys.join(", ")
        ),
        None => format!("{path}: no such field (see `rover show` for the key paths)"),
    }
}
