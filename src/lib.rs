//! ridestudy: parametric design studies of vehicle ride comfort and road holding, after
//! chapter 10 of Guiggiani, *The Science of Vehicle Dynamics* (equation numbers are the
//! chapter's).
//!
//! The data's journey has a module per stage, each importing only those below it (see
//! `ARCHITECTURE.md`): the numerics ([`numeric`]), the table a study's rows are made of
//! ([`table`]), the road statistics ([`road`]), the ride models, one folder each
//! ([`models`]); a study file ([`study`]) names a model and the values of its inputs, its
//! points come from a point source ([`points`]), they are evaluated in parallel ([`eval`])
//! into rows that stream into Parquet tables ([`sink`]); [`run`] plans and drives a run,
//! [`plot`] draws the results, [`report`] writes the page of a study's folder and
//! [`slurm`] writes job arrays.
#![deny(clippy::float_cmp)]

pub mod eval;
pub mod models;
pub mod numeric;
pub mod plot;
pub mod points;
pub mod report;
pub mod road;
pub mod run;
pub mod sink;
pub mod slurm;
pub mod study;
pub mod table;
