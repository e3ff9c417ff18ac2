//! Reading scenario files, with errors that name the full key path of the value they are
//! about: `rover.wheels[2].motor.resistance: invalid type: string "x", expected f64 (line
//! 105, column 14)`.
//!
//! `serde_path_to_error` follows the path down to the value that failed, except inside
//! tagged tables (`input`, `environment.terrain`, `rover.wheels[k].tyre`, the
//! integrators, the caster, the guidance law, and the motor, whose table may name a
//! registered actuator): serde reads such a table whole before it knows the variant, and
//! errors from that buffer carry no path, so the path stops at the table. `tagged` then
//! reads the table's tag and its variant's own type through `serde_path_to_error`, which
//! gives the rest of the path.

use std::fmt::Write as _;
use std::ops::Range;

use toml::de::{DeTable, DeValue};
use toml::{Table, Value};

use crate::Scenario;

mod tagged;

/// One step of a key path: a key of a table or an index into an array.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Segment {
    Key(String),
    Index(usize),
}

/// `rover.wheels[2].tyre.c`.
fn display(path: &[Segment]) -> String {
    let mut out = String::new();
    for segment in path {
        match segment {
            Segment::Key(key) => {
                if !out.is_empty() {
                    out.push('.');
                }
                let bare = !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
                if bare {
                    out.push_str(key);
                } else {
                    let _ = write!(out, "{key:?}");
                }
            }
            Segment::Index(index) => {
                let _ = write!(out, "[{index}]");
            }
        }
    }
    out
}

/// Reads a scenario; the error is one line: key path, message, suggestion, line and column.
pub(crate) fn scenario(text: &str) -> Result<Scenario, String> {
    let deserializer = toml::Deserializer::parse(text).map_err(|e| compose(text, &[], &e, e.span()))?;
    let scenario: Scenario = serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let path: Vec<Segment> = e
            .path()
            .iter()
            .filter_map(|segment| match segment {
                serde_path_to_error::Segment::Map { key } => Some(Segment::Key(key.clone())),
                serde_path_to_error::Segment::Seq { index } => Some(Segment::Index(*index)),
                _ => None,
            })
            .collect();
        let error = e.into_inner();
        let message = clean(error.message());
        let refined = text.parse::<Table>().ok().and_then(|doc| tagged::locate(&doc, &path));
        match refined {
            // Inside a buffered table toml's span is the table's; point at the value found.
            Some(found) => {
                let span = span_of(text, &found, message.starts_with("unknown field")).or(error.span());
                compose(text, &found, &error, span)
            }
            None => compose(text, &path, &error, error.span()),
        }
    })?;
    if let Ok(doc) = text.parse::<Table>()
        && let Some(message) = ignored_key(text, &doc, &scenario)
    {
        return Err(message);
    }
    Ok(scenario)
}

/// An error for a key of `doc` that reading it accepted but did not read, if any. serde
/// ignores the other keys of a table whose tag names a variant without fields (`kind =
/// "flat"` with a `slope_deg` beside it) even with `deny_unknown_fields`; every key that is
/// read is written back, so a key of the file missing from the scenario printed again was
/// ignored.
fn ignored_key(text: &str, doc: &Table, scenario: &Scenario) -> Option<String> {
    fn first_missing(file: &Value, read: &Value, path: &mut Vec<Segment>) -> bool {
        match (file, read) {
            (Value::Table(file), Value::Table(read)) => file.iter().any(|(key, value)| {
                path.push(Segment::Key(key.clone()));
                let missing = read.get(key).is_none_or(|r| first_missing(value, r, path));
                if !missing {
                    path.pop();
                }
                missing
            }),
            (Value::Array(file), Value::Array(read)) => file.iter().zip(read).enumerate().any(|(index, (f, r))| {
                path.push(Segment::Index(index));
                let missing = first_missing(f, r, path);
                if !missing {
                    path.pop();
                }
                missing
            }),
            _ => false,
        }
    }
    let read = Value::try_from(scenario).ok()?;
    let mut path = Vec::new();
    if !first_missing(&Value::Table(doc.clone()), &read, &mut path) {
        return None;
    }
    let (Some(Segment::Key(key)), parent) = (path.last().cloned(), &path[..path.len() - 1]) else { return None };
    let siblings = if parent.is_empty() { Some(doc) } else { get(doc, parent).and_then(Value::as_table) };
    let tag = siblings.and_then(|t| {
        ["kind", "model", "method"].into_iter().find_map(|k| t.get(k).and_then(Value::as_str).map(|v| (k, v)))
    });
    let why = match tag {
        Some((tag, variant)) => format!("`{tag} = \"{variant}\"` takes no such key"),
        None => "it is not read".into(),
    };
    let location = span_of(text, &path, true).map(|span| location(text, &span)).unwrap_or_default();
    Some(format!("{}: unknown field `{key}`: {why}{location}", display(&path)))
}

/// `path: message; did you mean `x`? (line L, column C)`.
fn compose(text: &str, path: &[Segment], error: &toml::de::Error, span: Option<Range<usize>>) -> String {
    let message = clean(error.message());
    let location = span.map(|span| location(text, &span)).unwrap_or_default();
    let hint = suggestion(&message).map(|s| format!("; did you mean `{s}`?")).unwrap_or_default();
    if path.is_empty() {
        format!("{message}{hint}{location}")
    } else {
        format!("{}: {message}{hint}{location}", display(path))
    }
}

/// ` (line L, column C)` of the start of `span`.
fn location(text: &str, span: &Range<usize>) -> String {
    let before = text.get(..span.start.min(text.len())).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
    format!(" (line {line}, column {column})")
}

fn clean(message: &str) -> String {
    message.trim().replace('\n', " ")
}

/// For serde's "unknown field `X`, expected one of `a`, `b`" the expected name nearest to X.
fn suggestion(message: &str) -> Option<String> {
    let rest = message.strip_prefix("unknown field `").or_else(|| message.strip_prefix("unknown variant `"))?;
    let (unknown, expected) = rest.split_once('`')?;
    let candidates: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
    nearest(unknown, &candidates).map(str::to_string)
}

/// The candidate nearest to `unknown` by edit distance, if it is within half its length.
pub(crate) fn nearest<'a>(unknown: &str, candidates: &[&'a str]) -> Option<&'a str> {
    candidates
        .iter()
        .map(|&c| (edit_distance(unknown, c), c))
        .filter(|(d, c)| *d <= (c.len().max(unknown.len()) / 2).max(1))
        .min()
        .map(|(_, c)| c)
}

/// The line (from 1) in `text` of the value at the displayed key path `path`
/// (`rover.wheels[2].tyre.c`), if the file has it.
pub(crate) fn line_of(text: &str, path: &str) -> Option<usize> {
    let segments = segments_of(path)?;
    let span = span_of(text, &segments, false)?;
    let before = text.get(..span.start.min(text.len())).unwrap_or(text);
    Some(before.matches('\n').count() + 1)
}

/// The segments of a displayed key path: bare or quoted keys joined by dots, `[k]` indices.
fn segments_of(path: &str) -> Option<Vec<Segment>> {
    let mut segments = Vec::new();
    let mut rest = path;
    while !rest.is_empty() {
        rest = rest.strip_prefix('.').unwrap_or(rest);
        if let Some(after) = rest.strip_prefix('[') {
            let (index, tail) = after.split_once(']')?;
            segments.push(Segment::Index(index.parse().ok()?));
            rest = tail;
        } else if rest.starts_with('"') {
            // A quoted key as `display` writes it (Rust's string escapes, which cover TOML's).
            let end = rest[1..].find('"')? + 2;
            segments.push(Segment::Key(rest[1..end - 1].to_string()));
            rest = &rest[end..];
        } else {
            let end = rest.find(['.', '[']).unwrap_or(rest.len());
            segments.push(Segment::Key(rest[..end].to_string()));
            rest = &rest[end..];
        }
    }
    Some(segments)
}

/// Levenshtein distance between two short strings.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut previous = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let substitution = previous + usize::from(ca != cb);
            previous = row[j + 1];
            row[j + 1] = substitution.min(row[j] + 1).min(row[j + 1] + 1);
        }
    }
    row[b.len()]
}

/// The value at `path`.
fn get<'a>(doc: &'a Table, path: &[Segment]) -> Option<&'a Value> {
    let (first, rest) = path.split_first()?;
    let Segment::Key(key) = first else { return None };
    let mut value = doc.get(key)?;
    for segment in rest {
        value = match (segment, value) {
            (Segment::Key(key), Value::Table(table)) => table.get(key)?,
            (Segment::Index(index), Value::Array(array)) => array.get(*index)?,
            _ => return None,
        };
    }
    Some(value)
}

/// The value at `path` in `doc`, to change.
fn get_mut<'a>(doc: &'a mut Table, path: &[Segment]) -> Option<&'a mut Value> {
    let (first, rest) = path.split_first()?;
    let Segment::Key(key) = first else { return None };
    let mut value = doc.get_mut(key)?;
    for segment in rest {
        value = match (segment, value) {
            (Segment::Key(key), Value::Table(table)) => table.get_mut(key)?,
            (Segment::Index(index), Value::Array(array)) => array.get_mut(*index)?,
            _ => return None,
        };
    }
    Some(value)
}

/// The key path `path` (`rover.wheels[0].tyre.mu_max`, as errors print them), or why it is not one.
fn parsed(path: &str) -> Result<Vec<Segment>, String> {
    segments_of(path).ok_or_else(|| format!("{path}: not a key path (keys joined by dots, [k] for an index)"))
}

/// The value at the key path `path` of a scenario document (`rover.wheels[0].tyre.mu_max`,
/// written as errors print paths): `Ok(None)` when the document has no such key.
///
/// # Errors
/// When `path` is not a key path.
pub fn value_at<'a>(doc: &'a Table, path: &str) -> Result<Option<&'a Value>, String> {
    Ok(get(doc, &parsed(path)?))
}

/// [`value_at`], to change.
///
/// # Errors
/// When `path` is not a key path.
pub fn value_at_mut<'a>(doc: &'a mut Table, path: &str) -> Result<Option<&'a mut Value>, String> {
    Ok(get_mut(doc, &parsed(path)?))
}

/// Where `path` is in `text`: its key (for `key`) or its value.
fn span_of(text: &str, path: &[Segment], key: bool) -> Option<Range<usize>> {
    let root = DeTable::parse(text).ok()?;
    let mut table: &DeTable<'_> = root.get_ref();
    let mut span = None;
    let mut current: Option<&DeValue<'_>> = None;
    for segment in path {
        match segment {
            Segment::Key(name) => {
                if let Some(value) = current {
                    let DeValue::Table(t) = value else { return None };
                    table = t;
                }
                let (k, v) = table.get_key_value(name.as_str())?;
                span = Some(if key { k.span() } else { v.span() });
                current = Some(v.get_ref());
            }
            Segment::Index(index) => {
                let Some(DeValue::Array(array)) = current else { return None };
                let v = array.get(*index)?;
                span = Some(v.span());
                current = Some(v.get_ref());
            }
        }
    }
    span
}
