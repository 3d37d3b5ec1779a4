//! Reading what people type (numbers, JSON parameter files) and echoing it back in messages.
//!
//! - Numbers on the command line and in the page's links follow JSON's number syntax:
//!   [`parse_number`]. No hex, no `inf`/`Infinity`/`NaN`, no empty text, no trailing junk.
//! - JSON texts are read strictly ([`JsonText::parse`]): a leading UTF-8 byte-order mark is
//!   skipped, a key given twice in one object is an error, and every error names the line and column
//!   of the user's own text (counted in characters, from 1).
//! - [`JsonText::locate`] finds where a key path (e.g. `damping.model`) sits in that text, so that an
//!   error found later (a wrong type, a value out of range) points at the user's line.
//! - Values echoed in messages are short: [`display_number`] writes about 6 significant digits and
//!   [`cut`] shortens long text to 80 characters.

use crate::params::ParamError;
use serde::de::{self, DeserializeSeed, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value};
use std::cell::RefCell;
use std::fmt;

/// Longest echo of user text in a message (characters).
pub const MAX_ECHO: usize = 80;

/// A number as a person reads it: about 6 significant digits, plain from 1e-4 to below 1e7,
/// otherwise with an exponent (`1e300`, `2.1e11`, `1.23457e-7`). `NaN`, `inf` and `-inf` as such.
pub fn display_number(v: f64) -> String {
    if !v.is_finite() {
        return if v.is_nan() {
            "NaN".into()
        } else if v > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    if v == 0.0 {
        return "0".into();
    }
    // Round to 6 significant digits, then print the shortest text of the rounded value.
    let r: f64 = format!("{v:.5e}").parse().unwrap_or(v);
    if (1e-4..1e7).contains(&r.abs()) {
        format!("{r}")
    } else {
        format!("{r:e}")
    }
}

/// `s` if it has at most [`MAX_ECHO`] characters, else its start and "…".
pub fn cut(s: &str) -> String {
    if s.chars().count() <= MAX_ECHO {
        s.to_string()
    } else {
        let mut out: String = s.chars().take(MAX_ECHO - 1).collect();
        out.push('…');
        out
    }
}

/// A message with every long quoted part (`"…"` or `` `…` ``, as serde writes echoed values) cut to
/// [`MAX_ECHO`] characters, and at most 1000 characters in all.
pub fn cut_quoted(message: &str) -> String {
    let chars: Vec<char> = message.chars().collect();
    let mut out = String::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c == '"' || c == '`' {
            // Find the closing quote (a backslash escapes in "…").
            let mut j = i + 1;
            while j < chars.len() && chars[j] != c {
                j += if c == '"' && chars[j] == '\\' { 2 } else { 1 };
            }
            let end = j.min(chars.len());
            let inner: String = chars[i + 1..end].iter().collect();
            out.push(c);
            out.push_str(&cut(&inner));
            if j < chars.len() {
                out.push(c);
            }
            i = j + 1;
        } else {
            out.push(c);
            i += 1;
        }
    }
    if out.chars().count() > 1000 {
        out = out.chars().take(999).collect::<String>() + "…";
    }
    out
}

/// Whether `s` is a number in JSON's syntax: `-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?`.
pub fn is_json_number(s: &str) -> bool {
    let b = s.as_bytes();
    let mut i = 0;
    let digits = |i: &mut usize| {
        let start = *i;
        while *i < b.len() && b[*i].is_ascii_digit() {
            *i += 1;
        }
        *i > start
    };
    if b.get(i) == Some(&b'-') {
        i += 1;
    }
    match b.get(i) {
        Some(b'0') => i += 1,
        Some(b'1'..=b'9') => {
            digits(&mut i);
        }
        _ => return false,
    }
    if b.get(i) == Some(&b'.') {
        i += 1;
        if !digits(&mut i) {
            return false;
        }
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(b.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        if !digits(&mut i) {
            return false;
        }
    }
    i == b.len()
}

/// A finite number written as in JSON (`20`, `-1`, `0.5`, `2.1e11`; surrounding spaces allowed).
///
/// # Errors
/// A message for a person: empty text, hex, `inf`, `NaN`, `.5`, `1,5`, trailing junk, or a number
/// beyond ±1.8e308.
pub fn parse_number(s: &str) -> Result<f64, String> {
    let t = s.trim();
    if t.is_empty() {
        return Err("empty: expected a number".into());
    }
    if !is_json_number(t) {
        return Err(format!("'{}' is not a number (write it as 20, -1, 0.5 or 2.1e11)", cut(t)));
    }
    match t.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(format!("{} is beyond the largest number (about 1.8e308)", cut(t))),
    }
}

/// A JSON value as a message names it: `the number 0`, `the string "abc"`, `an array`, ….
pub fn describe(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => format!("{b}"),
        Value::Number(n) => match (n.as_u64(), n.as_i64(), n.as_f64()) {
            (Some(u), _, _) => format!("the number {}", cut(&u.to_string())),
            (_, Some(i), _) => format!("the number {}", cut(&i.to_string())),
            // A float with a whole value as written in JSON (5.0), so "expected a whole number" reads right.
            (_, _, Some(x)) if x.fract() == 0.0 && x.abs() < 1e7 => format!("the number {x:.1}"),
            (_, _, Some(x)) => format!("the number {}", display_number(x)),
            _ => "a number".into(),
        },
        Value::String(s) => format!("the string \"{}\"", cut(s)),
        Value::Array(_) => "an array [ … ]".into(),
        Value::Object(_) => "an object { … }".into(),
    }
}

/// One step of a key path: an object key or an array index.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Seg {
    Key(String),
    Index(usize),
}

/// A key path as messages write it: `roughness.custom_levels_db[3]`.
pub fn path_string(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// The path of a dotted key as messages write it (`a.b[2].c`).
pub fn parse_path(dotted: &str) -> Vec<Seg> {
    let mut out = Vec::new();
    for part in dotted.split('.') {
        let (key, mut rest) = part.split_once('[').map_or((part, ""), |(k, r)| (k, r));
        if !key.is_empty() {
            out.push(Seg::Key(key.to_string()));
        }
        while let Some((n, r)) = rest.split_once(']') {
            if let Ok(i) = n.parse() {
                out.push(Seg::Index(i));
            }
            rest = r.strip_prefix('[').unwrap_or(r);
        }
    }
    out
}

/// What [`JsonText::locate`] points at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// The key (its opening quote): for unknown keys.
    Key,
    /// The value's first character: for wrong types and values out of range.
    Value,
}

/// A JSON text read strictly, kept to locate key paths in it.
pub struct JsonText<'a> {
    /// The text without its byte-order mark: positions count from here.
    body: &'a str,
}

impl<'a> JsonText<'a> {
    /// Parse `text` strictly into a value.
    ///
    /// # Errors
    /// [`ParamError::At`] around [`ParamError::Syntax`] for invalid JSON, or around
    /// [`ParamError::Invalid`] naming a key given twice in one object.
    pub fn parse(text: &'a str) -> Result<(JsonText<'a>, Value), ParamError> {
        let doc = JsonText { body: text.strip_prefix('\u{feff}').unwrap_or(text) };
        if doc.body.trim().is_empty() {
            return Err(ParamError::Syntax { message: "the text is empty: expected a JSON object { … }".into() });
        }
        let dup = RefCell::new(None);
        let mut de = serde_json::Deserializer::from_str(doc.body);
        let result = StrictSeed { path: Vec::new(), dup: &dup }.deserialize(&mut de).and_then(|v| de.end().map(|_| v));
        match result {
            Ok(v) => Ok((doc, v)),
            Err(e) => Err(match dup.into_inner() {
                Some((path, key)) => {
                    let first = doc
                        .locate(&path, Target::Key)
                        .map(|(l, c)| format!(" (first on line {l}, column {c})"))
                        .unwrap_or_default();
                    let error = ParamError::Invalid {
                        field: path_string(&path),
                        message: format!("given twice in the same object{first}: give each key once"),
                    };
                    match doc.key_before(e.line(), e.column(), &key) {
                        Some((line, column)) => ParamError::At { line, column, error: Box::new(error) },
                        None => doc.at_error(&e, error),
                    }
                }
                None => doc.at_error(&e, ParamError::Syntax { message: syntax_message(&e) }),
            }),
        }
    }

    /// Line and column (from 1, in characters) of the first character that is not white space.
    pub fn start(&self) -> (usize, usize) {
        let off = self.body.len() - self.body.trim_start().len();
        self.position(off)
    }

    /// Where `path` is in the text: its key or its value, as line and column (from 1, in
    /// characters). `None` if the text does not have that path.
    pub fn locate(&self, path: &[Seg], target: Target) -> Option<(usize, usize)> {
        let found = RefCell::new(false);
        let mut de = serde_json::Deserializer::from_str(self.body);
        let e = LocateSeed { path, target, found: &found }.deserialize(&mut de).err()?;
        if !*found.borrow() {
            return None;
        }
        match (target, path.last()) {
            (Target::Key, Some(Seg::Key(k))) => self.key_before(e.line(), e.column(), k),
            _ => Some(self.position(self.offset(e.line(), e.column()))),
        }
    }

    /// Wrap `error` in the position of a serde_json error (the character it points at).
    fn at_error(&self, e: &serde_json::Error, error: ParamError) -> ParamError {
        if e.line() == 0 {
            return error;
        }
        let off = self.offset(e.line(), e.column()).saturating_sub(1);
        let (line, column) = self.position(off);
        ParamError::At { line, column, error: Box::new(error) }
    }

    /// Byte offset just after the `column` bytes of line `line` (serde_json's count).
    fn offset(&self, line: usize, column: usize) -> usize {
        let start: usize = if line <= 1 {
            0
        } else {
            self.body.match_indices('\n').nth(line - 2).map_or(self.body.len(), |(i, _)| i + 1)
        };
        (start + column).min(self.body.len())
    }

    /// Line and column (from 1, in characters) of the character that starts at, or contains, byte `off`.
    fn position(&self, off: usize) -> (usize, usize) {
        let bytes = self.body.as_bytes();
        let off = off.min(bytes.len());
        let line_start = bytes[..off].iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let line = 1 + bytes[..off].iter().filter(|&&b| b == b'\n').count();
        let end = (off + 1).min(bytes.len());
        let column = bytes[line_start..end].iter().filter(|&&b| b & 0xC0 != 0x80).count().max(1);
        (line, column)
    }

    /// The opening quote of key `key` written just before serde_json's position (line, column).
    fn key_before(&self, line: usize, column: usize, key: &str) -> Option<(usize, usize)> {
        let end = self.offset(line, column);
        let before = self.body[..end].trim_end();
        let literal = serde_json::to_string(key).ok()?;
        before.ends_with(&literal).then(|| self.position(before.len() - literal.len()))
    }
}

/// serde_json's message without its " at line … column …" and with plainer words.
fn syntax_message(e: &serde_json::Error) -> String {
    let text = e.to_string();
    let text = match text.rfind(" at line ") {
        Some(i) if e.line() > 0 => text[..i].to_string(),
        _ => text,
    };
    cut_quoted(&text.replace("EOF while parsing", "the text ends in the middle of"))
}

/// Builds a [`Value`], refusing a key given twice in one object (the path goes to `dup`).
struct StrictSeed<'c> {
    path: Vec<Seg>,
    dup: &'c RefCell<Option<(Vec<Seg>, String)>>,
}

impl<'de> DeserializeSeed<'de> for StrictSeed<'_> {
    type Value = Value;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for StrictSeed<'_> {
    type Value = Value;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }
    fn visit_unit<E: de::Error>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut out = Vec::new();
        loop {
            let mut path = self.path.clone();
            path.push(Seg::Index(out.len()));
            match seq.next_element_seed(StrictSeed { path, dup: self.dup })? {
                Some(v) => out.push(v),
                None => return Ok(Value::Array(out)),
            }
        }
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            let mut path = self.path.clone();
            path.push(Seg::Key(key.clone()));
            if out.contains_key(&key) {
                *self.dup.borrow_mut() = Some((path, key));
                return Err(de::Error::custom("duplicate key"));
            }
            let v = map.next_value_seed(StrictSeed { path, dup: self.dup })?;
            out.insert(key, v);
        }
        Ok(Value::Object(out))
    }
}

/// Walks to `path` and stops there with an error (whose position serde_json records).
struct LocateSeed<'p, 'c> {
    path: &'p [Seg],
    target: Target,
    found: &'c RefCell<bool>,
}

/// Fails at once, before reading the value: serde_json's position is then the value's start.
struct StopHere<'c>(&'c RefCell<bool>);

impl<'de> DeserializeSeed<'de> for StopHere<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, _: D) -> Result<(), D::Error> {
        *self.0.borrow_mut() = true;
        Err(de::Error::custom("found"))
    }
}

impl<'de> DeserializeSeed<'de> for LocateSeed<'_, '_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        if self.path.is_empty() {
            return StopHere(self.found).deserialize(d);
        }
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for LocateSeed<'_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E: de::Error>(self, _: bool) -> Result<(), E> {
        Ok(())
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> Result<(), E> {
        Ok(())
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> Result<(), E> {
        Ok(())
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> Result<(), E> {
        Ok(())
    }
    fn visit_str<E: de::Error>(self, _: &str) -> Result<(), E> {
        Ok(())
    }
    fn visit_unit<E: de::Error>(self) -> Result<(), E> {
        Ok(())
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let mut i = 0;
        loop {
            let next = if self.path[0] == Seg::Index(i) {
                seq.next_element_seed(LocateSeed { path: &self.path[1..], target: self.target, found: self.found })?
            } else {
                seq.next_element::<IgnoredAny>()?.map(|_| ())
            };
            if next.is_none() {
                return Ok(());
            }
            i += 1;
        }
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        while let Some(key) = map.next_key::<String>()? {
            if self.path[0] == Seg::Key(key) {
                if self.path.len() == 1 && self.target == Target::Key {
                    *self.found.borrow_mut() = true;
                    return Err(de::Error::custom("found"));
                }
                map.next_value_seed(LocateSeed { path: &self.path[1..], target: self.target, found: self.found })?;
            } else {
                map.next_value::<IgnoredAny>()?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_as_people_write_them() {
        assert_eq!(display_number(1e300), "1e300");
        assert_eq!(display_number(-1e6), "-1000000");
        assert_eq!(display_number(-5.0), "-5");
        assert_eq!(display_number(2.1e11), "2.1e11");
        assert_eq!(display_number(83.33333333333333), "83.3333");
        assert_eq!(display_number(1.23456789e-7), "1.23457e-7");
        assert_eq!(display_number(0.05), "0.05");
        assert_eq!(display_number(f64::NAN), "NaN");
    }

    #[test]
    fn only_json_numbers_parse() {
        for ok in ["0", "-1", "20", "0.5", "2.1e11", "1E-3", "1e+2", " 7 "] {
            assert!(parse_number(ok).is_ok(), "{ok}");
        }
        for bad in
            ["", " ", "0x10", "Infinity", "inf", "NaN", "+1", ".5", "5.", "1e", "12abc", "1,5", "01", "--1", "1e400"]
        {
            assert!(parse_number(bad).is_err(), "{bad}");
        }
        assert!(parse_number("1e400").unwrap_err().contains("largest"));
    }

    #[test]
    fn long_echoes_are_cut() {
        let long = "a".repeat(5000);
        assert_eq!(cut(&long).chars().count(), MAX_ECHO);
        assert!(cut(&long).ends_with('…'));
        let m = cut_quoted(&format!("invalid type: string \"{long}\", expected f64"));
        assert!(m.len() < 200 && m.ends_with("\", expected f64"), "{m}");
        assert_eq!(cut_quoted("unknown variant `x`, expected `a` or `b`"), "unknown variant `x`, expected `a` or `b`");
    }

    #[test]
    fn paths_print_and_parse() {
        let p = vec![Seg::Key("roughness".into()), Seg::Key("custom_levels_db".into()), Seg::Index(3)];
        assert_eq!(path_string(&p), "roughness.custom_levels_db[3]");
        assert_eq!(parse_path("roughness.custom_levels_db[3]"), p);
    }

    #[test]
    fn strict_text_positions_are_the_users() {
        let text = "\u{feff}{\n  \"a\": 1,\n  \"é\": {\"b\": [1, 2,\n    3]},\n  \"c\": \"x\"\n}";
        let (doc, v) = JsonText::parse(text).unwrap();
        assert_eq!(v["é"]["b"][2], 3);
        assert_eq!(doc.locate(&parse_path("c"), Target::Key), Some((5, 3)));
        assert_eq!(doc.locate(&parse_path("c"), Target::Value), Some((5, 8)));
        assert_eq!(doc.locate(&parse_path("é.b"), Target::Key), Some((3, 9)));
        assert_eq!(doc.locate(&parse_path("é.b[2]"), Target::Value), Some((4, 5)));
        assert_eq!(doc.locate(&parse_path("é.b[1]"), Target::Value), Some((3, 18)));
        assert_eq!(doc.locate(&parse_path("nope"), Target::Key), None);

        let e = JsonText::parse("{\"a\": 1,\n \"b\": {\"x\": 1,\n  \"x\": 2}}").err().unwrap().to_string();
        assert!(e.starts_with("line 3, column 3: b.x: given twice"), "{e}");
        assert!(e.contains("first on line 2, column 8"), "{e}");
        let e = JsonText::parse("{\"a\":\n  0x}").err().unwrap().to_string();
        assert_eq!(e, "line 2, column 4: not valid JSON: expected `,` or `}`");
        assert!(JsonText::parse("{\"a\": 1} x").is_err());
        assert!(JsonText::parse("  ").err().unwrap().to_string().contains("empty"));
    }
}
