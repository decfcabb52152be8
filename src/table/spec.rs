//! The descriptions of a model's columns: its inputs ([`InputSpec`]), outputs ([`Column`]) and
//! frequency-response fields ([`Field`]), built by `const fn`s so that each model states its
//! table in one place, and the [`slots!`](crate::slots) macro that turns such a table into
//! named positions, so that no index is ever written by hand.

use std::sync::Arc;

/// How a column's values are stored. `L` holds a label column's texts: a model declares its
/// columns with fixed lists (`&'static [&'static str]`, the default), and a study's table,
/// whose label columns may hold the study's own texts, with [`Labels`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind<L = &'static [&'static str]> {
    /// 64-bit float.
    F64,
    /// Boolean (stored as 0/1 while computing).
    Bool,
    /// Unsigned integer (mode numbers).
    U32,
    /// A label from a list (stored as its index while computing, written as a string).
    Label(L),
    /// A text of the model's own label input (the quarter car's suspension layouts), which
    /// the model parses: the study keeps the list of its texts, and its table's column is a
    /// [`Kind::Label`] of them.
    OwnLabel,
    /// The name of an entry of a table of the study, which the model's hook for its named
    /// inputs says (`models::NamedInput`), stored as its index; the study's table writes it
    /// as a [`Kind::Label`] of the entries' names.
    Named,
}

impl Kind {
    /// The kind as a study's table stores it, the texts of a label column being the
    /// model's fixed list, or `texts` (the study's own) for a [`Kind::OwnLabel`] or a
    /// [`Kind::Named`] when given.
    pub fn stored(self, texts: Option<&Arc<[String]>>) -> Kind<Labels> {
        match (self, texts) {
            (Kind::F64, _) => Kind::F64,
            (Kind::Bool, _) => Kind::Bool,
            (Kind::U32, _) => Kind::U32,
            (Kind::Label(fixed), _) => Kind::Label(Labels::Fixed(fixed)),
            (Kind::OwnLabel | Kind::Named, Some(texts)) => Kind::Label(Labels::Owned(Arc::clone(texts))),
            (Kind::OwnLabel, None) => Kind::OwnLabel,
            (Kind::Named, None) => Kind::Named,
        }
    }
}

/// The texts of a label column, which its values index: a list the model fixes (the ISO
/// road classes, the comfort bands) or one the study owns (its layouts, the names of a table's
/// entries, its sample's blocks), dropped with the study.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Labels {
    /// A model's list.
    Fixed(&'static [&'static str]),
    /// A study's own.
    Owned(Arc<[String]>),
}

impl Labels {
    /// The text at position `i`, if there is one.
    pub fn get(&self, i: usize) -> Option<&str> {
        match self {
            Labels::Fixed(texts) => texts.get(i).copied(),
            Labels::Owned(texts) => texts.get(i).map(String::as_str),
        }
    }

    /// The position of `text`, if it is one of them.
    pub fn position(&self, text: &str) -> Option<usize> {
        (0..self.len()).find(|&i| self.get(i) == Some(text))
    }

    /// How many texts there are.
    pub fn len(&self) -> usize {
        match self {
            Labels::Fixed(texts) => texts.len(),
            Labels::Owned(texts) => texts.len(),
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl std::ops::Index<usize> for Labels {
    type Output = str;

    /// # Panics
    /// If `i` is not a position of the list.
    fn index(&self, i: usize) -> &str {
        self.get(i).expect("a label's index is a position of its list")
    }
}

/// When an input is written as a column of the results.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Written {
    /// Always (every resolved input of the model).
    Always,
    /// Only when the study gives it (the optional elements of a suspension layout).
    WhenGiven,
    /// Only when the study has a road (u, B, w).
    WithRoad,
    /// Only when the study has a road and gives it (an ISO class).
    WithRoadWhenGiven,
}

/// An input parameter of a model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InputSpec {
    /// Key in study files and column name in the results.
    pub name: &'static str,
    /// SI unit (Parquet field metadata).
    pub unit: &'static str,
    /// What it is, with the chapter's equation.
    pub doc: &'static str,
    /// Storage.
    pub kind: Kind,
    /// A road input, which lives in `[road]` when fixed.
    pub road: bool,
    /// When it is a column of the results.
    pub written: Written,
}

impl InputSpec {
    /// A float input, always written.
    pub const fn new(unit: &'static str, doc: &'static str) -> Self {
        Self { name: "", unit, doc, kind: Kind::F64, road: false, written: Written::Always }
    }

    /// A road input (`[road]` or an axis), written when the study has a road.
    pub const fn road(unit: &'static str, doc: &'static str) -> Self {
        Self { road: true, written: Written::WithRoad, ..Self::new(unit, doc) }
    }

    /// The same with another storage.
    pub const fn kind(self, kind: Kind) -> Self {
        Self { kind, ..self }
    }

    /// The same, written only under `written`.
    pub const fn written(self, written: Written) -> Self {
        Self { written, ..self }
    }

    /// The same under its name (set by [`slots!`](crate::slots) from the slot's name).
    pub const fn named(self, name: &'static str) -> Self {
        Self { name, ..self }
    }
}

/// An output column of a model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Column {
    /// Column name.
    pub name: &'static str,
    /// SI unit (Parquet field metadata).
    pub unit: &'static str,
    /// What it is.
    pub doc: &'static str,
    /// Storage.
    pub kind: Kind,
    /// Needs a `[road]` table.
    pub needs_road: bool,
    /// Computed only when named in `[output] columns` (costly optimisations).
    pub on_request: bool,
}

impl Column {
    /// A float output without a road.
    pub const fn new(unit: &'static str, doc: &'static str) -> Self {
        Self { name: "", unit, doc, kind: Kind::F64, needs_road: false, on_request: false }
    }

    /// A float output of the road statistics.
    pub const fn road(unit: &'static str, doc: &'static str) -> Self {
        Self { needs_road: true, ..Self::new(unit, doc) }
    }

    /// The same with another storage.
    pub const fn kind(self, kind: Kind) -> Self {
        Self { kind, ..self }
    }

    /// The same, computed only on request.
    pub const fn on_request(self) -> Self {
        Self { on_request: true, ..self }
    }

    /// The same, needing a road (an optimiser over road statistics).
    pub const fn with_road(self) -> Self {
        Self { needs_road: true, ..self }
    }

    /// The same under its name (set by [`slots!`](crate::slots) from the slot's name).
    pub const fn named(self, name: &'static str) -> Self {
        Self { name, ..self }
    }
}

/// One column of an output table as written: name, unit, storage (a label column with its
/// texts).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Field {
    /// Column name.
    pub name: &'static str,
    /// Unit for the Parquet field metadata.
    pub unit: &'static str,
    /// Storage.
    pub kind: Kind<Labels>,
}

impl Field {
    /// A float field.
    pub const fn new(unit: &'static str) -> Self {
        Self { name: "", unit, kind: Kind::F64 }
    }

    /// The same under its name (set by [`slots!`](crate::slots) from the slot's name).
    pub const fn named(mut self, name: &'static str) -> Self {
        // an assignment, not `..self`: a field holding texts cannot be dropped in a const
        self.name = name;
        self
    }
}

/// Declares a table of columns and the enum of its positions together, so that the names,
/// the order and the indices cannot disagree:
///
/// ```ignore
/// slots! {
///     /// The quarter car's inputs.
///     pub enum In: InputSpec = INPUTS {
///         m_s = InputSpec::new("kg", "sprung mass"),
///         k = InputSpec::new("N/m", "suspension stiffness"),
///     }
/// }
/// ```
///
/// gives `pub enum In { m_s, k }` (with `In::ALL`, `In::index`, `In::name`, `In::bit` and
/// the [`Slot`] trait),
/// `pub const INPUTS: &[InputSpec]` whose entries are named
/// after the variants, and indexing of a row's `[f64; N]` by slot (`values[In::k]`).
/// A slot of a table generated by [`slots!`](crate::slots): its bit in a set of slots.
pub trait Slot: Copy {
    /// The slot as one bit of a set of slots.
    fn bit(self) -> u64;
}

/// The columns a study asked of a model, as a set of output slots: what every model's adapter
/// checks before computing a group of outputs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Wanted(pub u64);

impl Wanted {
    /// Whether any of `slots` is wanted.
    pub fn any<S: Slot>(self, slots: &[S]) -> bool {
        slots.iter().any(|s| self.0 & s.bit() != 0)
    }

    /// Whether any of the columns at `positions` is wanted.
    pub fn any_in(self, positions: std::ops::Range<usize>) -> bool {
        positions.into_iter().any(|c| self.0 & (1u64 << c) != 0)
    }
}

#[macro_export]
macro_rules! slots {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident : $spec:ty = $table:ident {
            $( $(#[$vmeta:meta])* $slot:ident = $value:expr ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[allow(non_camel_case_types)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[repr(usize)]
        $vis enum $name {
            $( $(#[$vmeta])* $slot ),*
        }

        impl $name {
            /// Every slot, in table order.
            pub const ALL: &'static [$name] = &[ $( $name::$slot ),* ];

            /// The slot's position in its table.
            pub const fn index(self) -> usize {
                self as usize
            }

            /// The slot's name: its key and its column.
            pub const fn name(self) -> &'static str {
                $table[self as usize].name
            }

            /// The slot as one bit of a set of slots.
            pub const fn bit(self) -> u64 {
                1u64 << (self as usize)
            }
        }

        impl $crate::table::Slot for $name {
            fn bit(self) -> u64 {
                $name::bit(self)
            }
        }

        impl<const N: usize> ::core::ops::Index<$name> for [f64; N] {
            type Output = f64;
            fn index(&self, slot: $name) -> &f64 {
                &self[slot as usize]
            }
        }

        impl<const N: usize> ::core::ops::IndexMut<$name> for [f64; N] {
            fn index_mut(&mut self, slot: $name) -> &mut f64 {
                &mut self[slot as usize]
            }
        }

        #[allow(missing_docs)]
        $vis const $table: &[$spec] = &[ $( $value.named(stringify!($slot)) ),* ];
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::slots! {
        /// A table for the test.
        enum T: InputSpec = TABLE {
            first = InputSpec::new("kg", "one"),
            second = InputSpec::new("m", "two").written(Written::WhenGiven),
            third = InputSpec::road("N", "three"),
        }
    }

    /// Every slot, not a sample: its index is its row, its name the row's name, and a row
    /// indexed by slot reads that position.
    #[test]
    fn slots_are_the_table() {
        assert_eq!(T::ALL.len(), TABLE.len());
        let mut row = [0.0; 8];
        for (i, slot) in T::ALL.iter().enumerate() {
            assert_eq!(slot.index(), i);
            assert_eq!(slot.name(), TABLE[i].name);
            assert_eq!(slot.bit(), 1 << i);
            row[*slot] = i as f64 + 1.0;
            assert_eq!(row[i].to_bits(), (i as f64 + 1.0).to_bits());
        }
        assert_eq!([TABLE[0].name, TABLE[1].name, TABLE[2].name], ["first", "second", "third"]);
        assert_eq!((TABLE[1].written, TABLE[2].written, TABLE[2].road), (Written::WhenGiven, Written::WithRoad, true));
    }

    /// A label column holds a model's list or a study's own texts, and reads both alike; a
    /// declared kind whose texts the study supplies becomes a label of them when stored.
    #[test]
    fn labels_are_read_alike() {
        let owned: Arc<[String]> = vec!["k | c".to_string(), "k | c_s".to_string()].into();
        let fixed = Labels::Fixed(&["A", "B"]);
        let study = Labels::Owned(Arc::clone(&owned));
        assert_eq!((fixed.get(1), fixed.position("A"), fixed.get(2), fixed.len()), (Some("B"), Some(0), None, 2));
        assert_eq!(
            (&study[1], study.position("k | c"), study.position("k"), study.is_empty()),
            ("k | c_s", Some(0), None, false)
        );
        assert_eq!(Kind::OwnLabel.stored(Some(&owned)), Kind::Label(study));
        assert_eq!(Kind::Named.stored(None), Kind::Named);
        let classes: Kind = Kind::Label(&["A", "B"]);
        assert_eq!(classes.stored(Some(&owned)), Kind::Label(fixed));
        assert_eq!(Kind::U32.stored(Some(&owned)), Kind::U32);
    }
}
