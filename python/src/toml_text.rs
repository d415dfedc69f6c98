//! A dict of a parameter set or a scenario (as JSON) written as the TOML text its file would
//! hold, so that it goes through the file's own checks.

use pyo3::prelude::*;

use crate::errors::{raise, GangwayError};

/// The TOML text of a JSON object (a Python dict through `json.dumps`), for a scenario or
/// parameters given as a dict: its plain values first, then each table as `[name]` with its own
/// tables and lists of tables written inline, the way the shipped files write them.
#[pyfunction]
pub fn json_to_toml(json: &str) -> PyResult<String> {
    let value: serde_json::Value = serde_json::from_str(json).map_err(raise::<GangwayError>)?;
    let serde_json::Value::Object(top) = value else {
        return Err(raise::<GangwayError>("a scenario or parameter set is a mapping of keys to values"));
    };
    let mut text = String::new();
    for (key, value) in top.iter().filter(|(_, v)| !v.is_object()) {
        text += &format!("{} = {}\n", toml_key(key), inline(key, value)?);
    }
    for (key, value) in top.iter().filter(|(_, v)| v.is_object()) {
        text += &format!("\n[{}]\n", toml_key(key));
        for (inner, value) in value.as_object().expect("an object") {
            text += &format!("{} = {}\n", toml_key(inner), inline(inner, value)?);
        }
    }
    Ok(text)
}

/// `key` bare when TOML allows, quoted otherwise.
fn toml_key(key: &str) -> String {
    if !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
        key.to_owned()
    } else {
        toml::Value::String(key.to_owned()).to_string()
    }
}

/// `value` as an inline TOML value; `key` names it when it has none (null).
fn inline(key: &str, value: &serde_json::Value) -> PyResult<String> {
    use serde_json::Value;
    Ok(match value {
        Value::Null => return Err(raise::<GangwayError>(format!("`{key}` is None: TOML has no None; leave the key out"))),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) if n.is_i64() || n.is_u64() => n.to_string(),
        Value::Number(n) => format!("{:?}", n.as_f64().expect("a JSON number")),
        // The Python side's non-finite numbers (JSON has none), as TOML writes them.
        Value::String(s) if s == "\u{0}inf" => "inf".to_owned(),
        Value::String(s) if s == "\u{0}-inf" => "-inf".to_owned(),
        Value::String(s) if s == "\u{0}nan" => "nan".to_owned(),
        Value::String(s) => toml::Value::String(s.clone()).to_string(),
        Value::Array(items) => format!("[{}]", items.iter().map(|v| inline(key, v)).collect::<PyResult<Vec<_>>>()?.join(", ")),
        Value::Object(entries) => {
            let fields = entries.iter().map(|(k, v)| Ok(format!("{} = {}", toml_key(k), inline(k, v)?))).collect::<PyResult<Vec<_>>>()?;
            format!("{{ {} }}", fields.join(", "))
        }
    })
}
