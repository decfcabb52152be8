//! `[sample]` and `[sensitivity]`, validated: the distribution axes that form a study's
//! sample group, how they are sampled, and the Saltelli design whose rows give Sobol'
//! sensitivity indices. The group is one factor of the study's points, at the place of its
//! first member among the axes, and the same samples meet every value of the other axes.

use crate::models::ModelKind;
use crate::numeric::sample::{self, Method};
use crate::table::{Field, Kind, Labels};
use std::sync::Arc;

/// What a sampled input is drawn from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Distribution {
    /// Uniform on [lo, hi].
    Uniform {
        /// Lower end.
        lo: f64,
        /// Upper end (> lo).
        hi: f64,
    },
    /// Uniform in log on [lo, hi], lo > 0.
    LogUniform {
        /// Lower end (> 0).
        lo: f64,
        /// Upper end (> lo).
        hi: f64,
    },
}

impl Distribution {
    /// The value at the fraction `u` ∈ [0, 1) of the distribution (its quantile), never
    /// outside [lo, hi] by rounding.
    pub fn at(&self, u: f64) -> f64 {
        match *self {
            Distribution::Uniform { lo, hi } => (lo + (hi - lo) * u).clamp(lo, hi),
            Distribution::LogUniform { lo, hi } => (lo.ln() + (hi.ln() - lo.ln()) * u).exp().clamp(lo, hi),
        }
    }

    /// The ends [lo, hi].
    pub fn bounds(&self) -> (f64, f64) {
        match *self {
            Distribution::Uniform { lo, hi } | Distribution::LogUniform { lo, hi } => (lo, hi),
        }
    }

    /// Whether it is uniform in log.
    pub fn is_log(&self) -> bool {
        matches!(self, Distribution::LogUniform { .. })
    }
}

/// One input of the sample group.
#[derive(Clone, Debug, PartialEq)]
pub struct Sampled {
    /// The input's position in the model's input list.
    pub input: usize,
    /// Its name.
    pub name: &'static str,
    /// What it is drawn from.
    pub distribution: Distribution,
}

/// `[sensitivity]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sensitivity {
    /// The outputs whose indices are estimated, as positions in the model's output list.
    pub outputs: Vec<usize>,
    /// Bootstrap resamples of the confidence half-widths.
    pub bootstrap: u64,
}

/// Default of `[sensitivity] bootstrap`.
pub const DEFAULT_BOOTSTRAP: u64 = 1000;

/// The name of a Saltelli block that is not an input's: `A` and `B`.
pub const BLOCKS: [&str; 2] = ["A", "B"];

/// The columns a sampled study adds after the model's outputs, in slot order (after an
/// optimisation's, which a sampled study never has).
pub const EXTRA: [&str; 2] = ["sample", "block"];

/// A study's sample group.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// How the unit cube is filled.
    pub method: Method,
    /// Samples (for Sobol', a power of two).
    pub n: u64,
    /// The seed: every value is a pure function of (seed, sample index).
    pub seed: u64,
    /// The sampled inputs, in file order.
    pub inputs: Vec<Sampled>,
    /// The group's place among the study's dimensions: it comes before `dims[place]`.
    pub place: usize,
    /// The Saltelli design, when sensitivity indices are wanted.
    pub sensitivity: Option<Sensitivity>,
    /// The `block` column's labels: `A`, `B`, then the sampled inputs' names.
    pub blocks: Arc<[String]>,
}

impl Sample {
    /// The output slot of extra column `k` of [`EXTRA`] for `model` (after the three of an
    /// optimisation).
    pub fn extra_slot(model: ModelKind, k: usize) -> usize {
        model.outputs().len() + crate::study::optimize::EXTRA.len() + k
    }

    /// The extra columns written (slot, field): `sample`, and `block` for the Saltelli
    /// design.
    pub fn extra_fields(&self, model: ModelKind) -> Vec<(usize, Field)> {
        let mut fields = vec![(Self::extra_slot(model, 0), Field { name: EXTRA[0], unit: "1", kind: Kind::U32 })];
        if self.sensitivity.is_some() {
            let kind = Kind::Label(Labels::Owned(Arc::clone(&self.blocks)));
            fields.push((Self::extra_slot(model, 1), Field { name: EXTRA[1], unit: "", kind }));
        }
        fields
    }

    /// Rows of the group: n, or n·(d + 2) for the Saltelli design.
    pub fn rows(&self) -> u64 {
        self.n * self.rows_per_sample()
    }

    /// Rows per sample: 1, or d + 2 (A, B, AB⁽¹⁾ … AB⁽ᵈ⁾).
    pub fn rows_per_sample(&self) -> u64 {
        match self.sensitivity {
            Some(_) => self.inputs.len() as u64 + 2,
            None => 1,
        }
    }

    /// The sample index and block (0 A, 1 B, 2 + j AB⁽ʲ⁾) of row `row` of the group.
    pub fn row(&self, row: u64) -> (u64, usize) {
        let per = self.rows_per_sample();
        (row / per, (row % per) as usize)
    }

    /// Coordinate j of the unit point of sample `i` in matrix A (`b = false`) or B: the
    /// Saltelli design's A and B are the first and the second d coordinates of one
    /// 2d-dimensional sequence.
    pub fn unit(&self, i: u64, j: usize, b: bool) -> f64 {
        let d = self.inputs.len();
        sample::unit(self.method, self.seed, self.n, i, j + if b { d } else { 0 })
    }

    /// The value of sampled input j in row `row` of the group.
    pub fn value(&self, row: u64, j: usize) -> f64 {
        let (i, block) = self.row(row);
        self.inputs[j].distribution.at(self.unit(i, j, Self::from_b(block, j)))
    }

    /// Whether input j of a row of `block` is B's (the B row, and the AB row of input j).
    fn from_b(block: usize, j: usize) -> bool {
        block == 1 || block == j + 2
    }

    /// A walk over the samples from sample `i` (the coordinates of A, and of B for the
    /// Saltelli design).
    pub fn walker(&self, i: u64) -> sample::Walker {
        let dims = if self.sensitivity.is_some() { 2 } else { 1 } * self.inputs.len();
        sample::Walker::new(self.method, self.seed, self.n, dims, i)
    }

    /// The values of the walker's sample in matrices A and B (B only for the Saltelli
    /// design): `design[j]` and `design[d + j]` for input j. The same as [`Self::value`]
    /// bit for bit.
    pub fn design(&self, walker: &sample::Walker, design: &mut [f64]) {
        let d = self.inputs.len();
        let matrices = if self.sensitivity.is_some() { 2 } else { 1 };
        for m in 0..matrices {
            for (j, s) in self.inputs.iter().enumerate() {
                design[m * d + j] = s.distribution.at(walker.coordinate(m * d + j));
            }
        }
    }

    /// The value of input j in a row of `block`, from its sample's [`Self::design`].
    pub fn design_value(&self, design: &[f64], block: usize, j: usize) -> f64 {
        design[if Self::from_b(block, j) { self.inputs.len() + j } else { j }]
    }
}
