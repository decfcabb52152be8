//! Reading a study file entry by entry, so that every structural mistake (an unknown table or
//! key, a value of the wrong type, a missing key) is found, not only the first: each
//! top-level entry is read on its own, and an entry of a table that cannot be read is left
//! out (and named in [`RawStudy::refused`]) while the rest of its table is read again.

use super::{RawGrid, RawOptimize, RawOutput, RawRoad, RawSample, RawSensitivity, RawStudy, RawTable, RawTime};
use serde::Deserialize;
use serde::de::DeserializeOwned;
use toml::Spanned;
use toml::de::{DeTable, DeValue, Error, ValueDeserializer};

/// One entry of a TOML table.
type Entry<'i> = (Spanned<toml::de::DeString<'i>>, Spanned<DeValue<'i>>);

/// Reads `text`: the study without what could not be read (`None` when its name or model
/// could not be), and every structural mistake, each rendering its line and a snippet.
pub(super) fn read(text: &str) -> (Option<RawStudy>, Vec<Error>) {
    let root = match DeTable::parse(text) {
        Ok(root) => root,
        Err(mut e) => {
            e.set_input(Some(text));
            return (None, vec![e]);
        }
    };
    let mut reader = Reader { text, errors: Vec::new(), refused: Vec::new() };
    let mut parts = Parts::default();
    for entry in root.into_inner() {
        reader.top(&mut parts, entry);
    }
    let study = parts.finish(&mut reader);
    (study, reader.errors)
}

/// The top-level entries read so far.
#[derive(Default)]
struct Parts {
    name: Option<Spanned<String>>,
    model: Option<Spanned<String>>,
    study: Option<RawStudy>,
}

impl Parts {
    /// The study, with its name and model; a name that could not be read is replaced (the
    /// rest of the file is still checked), a model that could not be read stops the reading.
    fn finish(self, reader: &mut Reader) -> Option<RawStudy> {
        let refused = |r: &Reader, key: &str| r.refused.iter().any(|p| p == key);
        let name = match self.name {
            Some(name) => name,
            None if refused(reader, "name") => Spanned::new(0..0, "study".to_string()),
            None => return reader.missing("name"),
        };
        let Some(model) = self.model else {
            return if refused(reader, "model") { None } else { reader.missing("model") };
        };
        let mut study = self.study.unwrap_or_else(empty);
        study.name = name;
        study.model = model;
        study.refused = std::mem::take(&mut reader.refused);
        Some(study)
    }
}

/// A study of nothing but its name and model, whose entries are filled in as they are read.
fn empty() -> RawStudy {
    RawStudy {
        name: Spanned::new(0..0, String::new()),
        model: Spanned::new(0..0, String::new()),
        description: None,
        manual: None,
        fixed: None,
        axes: None,
        grid: None,
        road: None,
        output: None,
        optimize: None,
        sample: None,
        sensitivity: None,
        time: None,
        dampers: None,
        refused: Vec::new(),
    }
}

struct Reader<'t> {
    text: &'t str,
    errors: Vec<Error>,
    refused: Vec<String>,
}

impl Reader<'_> {
    /// Reads one top-level entry into `parts`.
    fn top(&mut self, parts: &mut Parts, (key, value): Entry<'_>) {
        let name = key.get_ref().to_string();
        let study = parts.study.get_or_insert_with(empty);
        match name.as_str() {
            "name" => parts.name = self.entry(&name, value),
            "model" => parts.model = self.entry(&name, value),
            "description" => study.description = self.entry(&name, value),
            "manual" => study.manual = self.entry(&name, value),
            "fixed" => study.fixed = self.entry::<Spanned<RawTable>>(&name, value),
            "axes" => study.axes = self.entry::<Spanned<RawTable>>(&name, value),
            "grid" => study.grid = self.entry::<Spanned<RawGrid>>(&name, value),
            "road" => study.road = self.entry::<Spanned<RawRoad>>(&name, value),
            "output" => study.output = self.entry::<Spanned<RawOutput>>(&name, value),
            "optimize" => study.optimize = self.entry::<Spanned<RawOptimize>>(&name, value),
            "sample" => study.sample = self.entry::<Spanned<RawSample>>(&name, value),
            "sensitivity" => study.sensitivity = self.entry::<Spanned<RawSensitivity>>(&name, value),
            "time" => study.time = self.entry::<Spanned<RawTime>>(&name, value),
            "dampers" => study.dampers = self.entry(&name, value),
            _ => self.unknown(key, value),
        }
    }

    /// An unknown top-level key: serde's own error for it (the keys it expects), and the
    /// table it may have meant counts as refused (`[raod]` holds what `[road]` lacks).
    fn unknown(&mut self, key: Spanned<toml::de::DeString<'_>>, value: Spanned<DeValue<'_>>) {
        let name = key.get_ref().to_string();
        let mut alone = DeTable::new();
        alone.insert(key, value);
        if let Err(e) = RawStudy::deserialize(toml::de::Deserializer::from(Spanned::new(0..0, alone))) {
            self.keep(e);
        }
        let known: Vec<&str> = crate::study::keys::TOP.iter().map(|k| k.key).collect();
        if let Some(close) = crate::study::validate::did_you_mean(&name, &known) {
            self.refused.push(close.to_string());
        }
        self.refused.push(name);
    }

    /// Reads the entry `path` as a `T`; when it cannot be, leaves out the entry of its table
    /// where the mistake is and reads it again, until it can be read or nothing is left to
    /// leave out (`None`: the entry is refused as a whole).
    fn entry<T: DeserializeOwned>(&mut self, path: &str, mut value: Spanned<DeValue<'_>>) -> Option<T> {
        loop {
            let e = match T::deserialize(ValueDeserializer::from(value.clone())) {
                Ok(v) => return Some(v),
                Err(e) => e,
            };
            let culprit = match (value.get_mut(), e.span()) {
                (DeValue::Table(table), Some(span)) => leave_out(table, span.start),
                _ => None,
            };
            if !self.is_consequence(path, &e) {
                self.keep(e);
            }
            match culprit {
                Some(key) => self.refused.push(format!("{path}.{key}")),
                None => {
                    self.refused.push(path.to_string());
                    return None;
                }
            }
        }
    }

    /// Whether `e` says a key is missing that was left out for a mistake already reported.
    fn is_consequence(&self, path: &str, e: &Error) -> bool {
        let missing = e.message().strip_prefix("missing field `").and_then(|m| m.split('`').next());
        missing.is_some_and(|key| self.refused.iter().any(|p| *p == format!("{path}.{key}")))
    }

    /// serde's error for a missing top-level key.
    fn missing<T>(&mut self, key: &str) -> Option<T> {
        let mut table = DeTable::new();
        let other = if key == "name" { "model" } else { "name" };
        table.insert(Spanned::new(0..0, other.into()), Spanned::new(0..0, DeValue::String("x".into())));
        if let Err(e) = RawStudy::deserialize(toml::de::Deserializer::from(Spanned::new(0..0, table))) {
            self.keep(e);
        }
        None
    }

    fn keep(&mut self, mut e: Error) {
        e.set_input(Some(self.text));
        self.errors.push(e);
    }
}

/// Removes from `table` the entry at or before byte `at` (the one whose key comes last
/// before it), and returns its key; `None` when `at` is before every key (the mistake is
/// the table's own, such as a missing key).
fn leave_out(table: &mut DeTable<'_>, at: usize) -> Option<String> {
    let culprit = table.iter().filter(|(k, _)| k.span().start <= at).max_by_key(|(k, _)| k.span().start)?.0.clone();
    let key = culprit.get_ref().to_string();
    let kept: DeTable<'_> = std::mem::take(table).into_iter().filter(|(k, _)| k.span() != culprit.span()).collect();
    *table = kept;
    Some(key)
}
