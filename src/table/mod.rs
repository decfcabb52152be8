//! The table: what a study's rows are made of. Every model describes its columns here
//! ([`InputSpec`], [`Column`], [`Field`], the [`slots!`](crate::slots) macro that gives them
//! named positions), a point's inputs are resolved by the model's rules written with
//! [`Mode::one_of`] and [`Mode::need`], a row is computed into inputs and [`Outputs`] with a [`Status`], and the
//! rows flow in [`Chunk`]s to the sinks, written with a study's [`TableSchema`]. Nothing here
//! knows any model.

mod error;
mod resolve;
mod row;
mod schema;
mod spec;

pub use error::ModelError;
pub use resolve::{Mode, ResolveError, given};
pub use row::{Chunk, FrfRows, MAX_OUTPUTS, OK, Outputs, Status};
pub use schema::{Bounded, ColumnRef, SecondTable, TableSchema};
pub use spec::{Column, Field, InputSpec, Kind, Labels, Slot, Wanted, Written};
