//! Strict JSON (RFC 8259) with a byte span on every value and every key, so that a scene
//! file's diagnostics point at the field they are about. Bad input never panics: nesting is
//! bounded ([`MAX_DEPTH`]), a number out of the `f64` range is an error (JSON has no infinity),
//! and every error says where and why.

use lfoc_core::span::Span;

/// How deeply arrays and objects may nest (a scene needs four levels).
pub const MAX_DEPTH: usize = 64;

#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    Null,
    Bool(bool),
    Number(f64),
    String(String),
    Array(Vec<Value>),
    /// Members in the order written, each with the span of its key.
    Object(Vec<Member>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Member {
    pub key: String,
    pub key_span: Span,
    pub value: Value,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Value {
    pub kind: Kind,
    pub span: Span,
}

impl Value {
    /// What a value is, in words, for "expected …, found …".
    pub fn describe(&self) -> &'static str {
        match self.kind {
            Kind::Null => "null",
            Kind::Bool(_) => "a boolean",
            Kind::Number(_) => "a number",
            Kind::String(_) => "a string",
            Kind::Array(_) => "an array",
            Kind::Object(_) => "an object",
        }
    }
}

/// Where and why the text is not JSON.
#[derive(Clone, Debug, PartialEq)]
pub struct JsonError {
    pub span: Span,
    pub message: String,
}

/// Parse one JSON document (whitespace around it allowed; a byte-order mark is not JSON and
/// must be dropped by the reader).
pub fn parse(text: &str) -> Result<Value, JsonError> {
    let mut p = Parser {
        text,
        bytes: text.as_bytes(),
        at: 0,
    };
    p.space();
    let value = p.value(0)?;
    p.space();
    if p.at < p.bytes.len() {
        return Err(p.error(p.at, "text after the JSON value"));
    }
    Ok(value)
}

struct Parser<'a> {
    text: &'a str,
    bytes: &'a [u8],
    at: usize,
}

impl Parser<'_> {
    fn error(&self, at: usize, message: impl Into<String>) -> JsonError {
        let end = (at + 1).min(self.bytes.len()).max(at);
        JsonError {
            span: Span::new(at, end),
            message: message.into(),
        }
    }

    fn space(&mut self) {
        while let Some(b' ' | b'\t' | b'\n' | b'\r') = self.bytes.get(self.at) {
            self.at += 1;
        }
    }

    fn value(&mut self, depth: usize) -> Result<Value, JsonError> {
        if depth > MAX_DEPTH {
            return Err(self.error(
                self.at,
                format!("arrays and objects nest more than {MAX_DEPTH} deep"),
            ));
        }
        let start = self.at;
        let kind = match self.bytes.get(self.at) {
            None => return Err(self.error(start, "the text ends where a value should be")),
            Some(b'{') => self.object(depth)?,
            Some(b'[') => self.array(depth)?,
            Some(b'"') => Kind::String(self.string()?),
            Some(b'-' | b'0'..=b'9') => Kind::Number(self.number()?),
            Some(_) => {
                let rest = &self.bytes[start..];
                let word = |w: &str| rest.starts_with(w.as_bytes());
                if word("true") {
                    self.at += 4;
                    Kind::Bool(true)
                } else if word("false") {
                    self.at += 5;
                    Kind::Bool(false)
                } else if word("null") {
                    self.at += 4;
                    Kind::Null
                } else {
                    return Err(self.error(
                        start,
                        "expected a value (an object, array, string, number, true, false or null)",
                    ));
                }
            }
        };
        Ok(Value {
            kind,
            span: Span::new(start, self.at),
        })
    }

    fn object(&mut self, depth: usize) -> Result<Kind, JsonError> {
        self.at += 1;
        let mut members = Vec::new();
        self.space();
        if self.bytes.get(self.at) == Some(&b'}') {
            self.at += 1;
            return Ok(Kind::Object(members));
        }
        loop {
            self.space();
            if self.bytes.get(self.at) != Some(&b'"') {
                return Err(self.error(self.at, "expected a key in double quotes"));
            }
            let key_start = self.at;
            let key = self.string()?;
            let key_span = Span::new(key_start, self.at);
            self.space();
            if self.bytes.get(self.at) != Some(&b':') {
                return Err(self.error(self.at, "expected `:` after the key"));
            }
            self.at += 1;
            self.space();
            let value = self.value(depth + 1)?;
            members.push(Member {
                key,
                key_span,
                value,
            });
            self.space();
            match self.bytes.get(self.at) {
                Some(b',') => self.at += 1,
                Some(b'}') => {
                    self.at += 1;
                    return Ok(Kind::Object(members));
                }
                _ => return Err(self.error(self.at, "expected `,` or `}` after the member")),
            }
        }
    }

    fn array(&mut self, depth: usize) -> Result<Kind, JsonError> {
        self.at += 1;
        let mut items = Vec::new();
        self.space();
        if self.bytes.get(self.at) == Some(&b']') {
            self.at += 1;
            return Ok(Kind::Array(items));
        }
        loop {
            self.space();
            items.push(self.value(depth + 1)?);
            self.space();
            match self.bytes.get(self.at) {
                Some(b',') => self.at += 1,
                Some(b']') => {
                    self.at += 1;
                    return Ok(Kind::Array(items));
                }
                _ => return Err(self.error(self.at, "expected `,` or `]` after the element")),
            }
        }
    }

    fn string(&mut self) -> Result<String, JsonError> {
        let start = self.at;
        self.at += 1;
        let mut out = String::new();
        loop {
            let Some(&b) = self.bytes.get(self.at) else {
                return Err(self.error(start, "the string is not closed"));
            };
            match b {
                b'"' => {
                    self.at += 1;
                    return Ok(out);
                }
                b'\\' => {
                    let escape = self.at;
                    self.at += 1;
                    let c = match self.bytes.get(self.at) {
                        Some(b'"') => '"',
                        Some(b'\\') => '\\',
                        Some(b'/') => '/',
                        Some(b'b') => '\u{8}',
                        Some(b'f') => '\u{c}',
                        Some(b'n') => '\n',
                        Some(b'r') => '\r',
                        Some(b't') => '\t',
                        Some(b'u') => {
                            self.at += 1;
                            let hi = self.hex4(escape)?;
                            let code = if (0xD800..0xDC00).contains(&hi) {
                                if !self.bytes[self.at..].starts_with(b"\\u") {
                                    return Err(self.error(escape, "a lone surrogate escape"));
                                }
                                self.at += 2;
                                let lo = self.hex4(escape)?;
                                if !(0xDC00..0xE000).contains(&lo) {
                                    return Err(self.error(escape, "a lone surrogate escape"));
                                }
                                0x10000 + ((hi - 0xD800) << 10) + (lo - 0xDC00)
                            } else {
                                hi
                            };
                            let c = char::from_u32(code)
                                .ok_or_else(|| self.error(escape, "a lone surrogate escape"))?;
                            out.push(c);
                            continue;
                        }
                        _ => return Err(self.error(escape, "an unknown escape")),
                    };
                    self.at += 1;
                    out.push(c);
                }
                0..=0x1f => {
                    return Err(self.error(self.at, "a control character inside a string"));
                }
                _ => {
                    // Copy the run of plain bytes up to the next quote or backslash; the text
                    // is UTF-8 and both are ASCII, so the cut falls on a character boundary.
                    let run = self.at;
                    while let Some(&c) = self.bytes.get(self.at) {
                        if c == b'"' || c == b'\\' || c < 0x20 {
                            break;
                        }
                        self.at += 1;
                    }
                    out.push_str(&self.text[run..self.at]);
                }
            }
        }
    }

    fn hex4(&mut self, escape: usize) -> Result<u32, JsonError> {
        let digits = self
            .bytes
            .get(self.at..self.at + 4)
            .and_then(|d| std::str::from_utf8(d).ok())
            .and_then(|d| u32::from_str_radix(d, 16).ok())
            .ok_or_else(|| self.error(escape, "`\\u` needs four hex digits"))?;
        self.at += 4;
        Ok(digits)
    }

    fn number(&mut self) -> Result<f64, JsonError> {
        let start = self.at;
        let digits = |p: &mut Self| {
            let from = p.at;
            while let Some(b'0'..=b'9') = p.bytes.get(p.at) {
                p.at += 1;
            }
            p.at - from
        };
        if self.bytes.get(self.at) == Some(&b'-') {
            self.at += 1;
        }
        let int_start = self.at;
        let n = digits(self);
        if n == 0 || (n > 1 && self.bytes[int_start] == b'0') {
            return Err(self.error(start, "a malformed number"));
        }
        if self.bytes.get(self.at) == Some(&b'.') {
            self.at += 1;
            if digits(self) == 0 {
                return Err(self.error(start, "a malformed number (no digit after `.`)"));
            }
        }
        if let Some(b'e' | b'E') = self.bytes.get(self.at) {
            self.at += 1;
            if let Some(b'+' | b'-') = self.bytes.get(self.at) {
                self.at += 1;
            }
            if digits(self) == 0 {
                return Err(self.error(start, "a malformed number (no digit in the exponent)"));
            }
        }
        let text = &self.text[start..self.at];
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(JsonError {
                span: Span::new(start, self.at),
                message: format!("`{text}` is out of the range of a 64-bit float"),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_keep_their_spans() {
        let text = r#" {"a": [1, -2.5e1, "x\u00e9\ud83d\ude00"], "b": null} "#;
        let v = parse(text).unwrap();
        let Kind::Object(m) = &v.kind else { panic!() };
        assert_eq!(m[0].key, "a");
        assert_eq!(&text[m[0].key_span.start..m[0].key_span.end], "\"a\"");
        let Kind::Array(items) = &m[0].value.kind else {
            panic!()
        };
        assert_eq!(items[1].kind, Kind::Number(-25.0));
        assert_eq!(&text[items[1].span.start..items[1].span.end], "-2.5e1");
        assert_eq!(items[2].kind, Kind::String("xé😀".into()));
        assert_eq!(m[1].value.kind, Kind::Null);
    }

    #[test]
    fn bad_json_is_an_error_with_a_place() {
        for (text, at) in [
            ("{\"a\": 1,}", 8),
            ("[1 2]", 3),
            ("{\"a\" 1}", 5),
            ("[01]", 1),
            ("[1e999]", 1),
            ("[NaN]", 1),
            ("\"abc", 0),
            ("[\"\\ud800\"]", 2),
            ("[1] x", 4),
            ("", 0),
        ] {
            let e = parse(text).unwrap_err();
            assert_eq!(e.span.start, at, "{text}: {e:?}");
        }
        let deep = "[".repeat(100) + &"]".repeat(100);
        assert!(parse(&deep).unwrap_err().message.contains("nest"));
    }
}
