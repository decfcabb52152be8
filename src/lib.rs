//! ridestudy: parametric design studies of vehicle ride comfort and road holding, after
//! chapter 10 of Guiggiani, *The Science of Vehicle Dynamics* (equation numbers are the
//! chapter's).
//!
//! The data's journey has a module per stage: a study file ([`study`]) is validated into a
//! grid of points ([`grid`]), each point is evaluated by a model ([`models`], with the road
//! statistics of [`road`]) in parallel ([`eval`]), and the rows stream into Parquet tables
//! ([`sink`]) and plots ([`plot`]).
#![deny(clippy::float_cmp)]

pub mod eval;
pub mod grid;
pub mod models;
pub mod numeric;
pub mod params;
pub mod plot;
pub mod road;
pub mod run;
pub mod schema;
pub mod sink;
pub mod slurm;
pub mod study;
