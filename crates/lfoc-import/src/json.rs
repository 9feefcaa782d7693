//! The one module that names `serde_json` inside the importers (STYLE.md 13): plan text becomes
//! our own [`Json`] tree, and a syntax error becomes a [`JsonError`] with its line and column.
//! Objects are ordered maps (`BTreeMap`), so nothing that reaches the output depends on hashing.

use std::collections::BTreeMap;

/// A JSON value, as the importers read it.
#[derive(Clone, Debug, PartialEq)]
pub enum Json {
    Null,
    Bool(bool),
    Number(f64),
    String(String),
    Array(Vec<Json>),
    Object(BTreeMap<String, Json>),
}

/// Where and why a text is not JSON. `line` and `column` are 1-based, as serde_json counts
/// them (the column is in bytes of that line).
#[derive(Clone, Debug, PartialEq)]
pub struct JsonError {
    pub line: usize,
    pub column: usize,
    pub message: String,
}

/// Parse a whole text as one JSON document (strict JSON: no trailing commas, no comments).
pub fn parse(text: &str) -> Result<Json, JsonError> {
    match serde_json::from_str::<serde_json::Value>(text) {
        Ok(v) => Ok(convert(v)),
        Err(e) => Err(JsonError {
            line: e.line(),
            column: e.column(),
            message: strip_position(&e.to_string()),
        }),
    }
}

/// serde_json appends " at line L column C"; the diagnostic shows the position itself.
fn strip_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(i) => message[..i].to_owned(),
        None => message.to_owned(),
    }
}

fn convert(v: serde_json::Value) -> Json {
    match v {
        serde_json::Value::Null => Json::Null,
        serde_json::Value::Bool(b) => Json::Bool(b),
        serde_json::Value::Number(n) => Json::Number(n.as_f64().unwrap_or(f64::NAN)),
        serde_json::Value::String(s) => Json::String(s),
        serde_json::Value::Array(items) => Json::Array(items.into_iter().map(convert).collect()),
        serde_json::Value::Object(map) => {
            Json::Object(map.into_iter().map(|(k, v)| (k, convert(v))).collect())
        }
    }
}

impl Json {
    pub fn get(&self, key: &str) -> Option<&Json> {
        match self {
            Json::Object(map) => map.get(key),
            _ => None,
        }
    }

    pub fn as_str(&self) -> Option<&str> {
        match self {
            Json::String(s) => Some(s),
            _ => None,
        }
    }

    pub fn as_array(&self) -> Option<&[Json]> {
        match self {
            Json::Array(items) => Some(items),
            _ => None,
        }
    }

    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Json::Number(x) if x.is_finite() => Some(*x),
            _ => None,
        }
    }

    /// `[x, y, z]` with three finite numbers.
    pub fn as_vec3(&self) -> Option<[f64; 3]> {
        match self.as_array()? {
            [x, y, z] => Some([x.as_f64()?, y.as_f64()?, z.as_f64()?]),
            _ => None,
        }
    }

    pub fn is_null(&self) -> bool {
        matches!(self, Json::Null)
    }

    /// A short name of the value's kind, for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Json::Null => "null",
            Json::Bool(_) => "a boolean",
            Json::Number(_) => "a number",
            Json::String(_) => "a string",
            Json::Array(_) => "an array",
            Json::Object(_) => "an object",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trailing_comma_is_reported_at_its_line_and_column() {
        let e = parse("{\n  \"a\": [1, 2,]\n}").unwrap_err();
        // serde_json stops at the `]` after the comma.
        assert_eq!((e.line, e.column), (2, 14));
        assert!(!e.message.contains("at line"), "{}", e.message);
    }

    #[test]
    fn objects_and_vectors_read_back() {
        let j = parse(r#"{"p": [0.5, -1, 2e-1], "s": "x"}"#).unwrap();
        assert_eq!(j.get("p").and_then(Json::as_vec3), Some([0.5, -1.0, 0.2]));
        assert_eq!(j.get("s").and_then(Json::as_str), Some("x"));
    }
}
