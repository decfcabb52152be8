//! Variance-based (Sobol') sensitivity indices from a Saltelli design: for each of n
//! samples the outputs at A_i, B_i and AB_i⁽ʲ⁾ (A_i with input j taken from B_i), j = 1 … d,
//! stored consecutively as a sampled study writes its rows.
//!
//! - First order (Saltelli et al. 2010, "Variance based sensitivity analysis of model
//!   output", table 2 (b)): S1_j = mean(f_B (f_ABj − f_A)) / V.
//! - Total (Jansen 1999, same table (f)): ST_j = mean((f_A − f_ABj)²) / (2V).
//!
//! Both on outputs centred by their mean over A ∪ B, V the variance over A ∪ B. The 95 %
//! half-widths are 1.96 × the standard deviation of each estimate over bootstrap resamples
//! of the n samples (drawn with replacement, seeded: the same seed gives the same widths).

/// The indices of one input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Index {
    /// First-order index.
    pub s1: f64,
    /// Its 95 % confidence half-width.
    pub s1_conf: f64,
    /// Total index.
    pub st: f64,
    /// Its 95 % confidence half-width.
    pub st_conf: f64,
}

/// The indices of every input of one output.
#[derive(Clone, Debug, PartialEq)]
pub struct Indices {
    /// One per input, in the design's order.
    pub inputs: Vec<Index>,
    /// The samples used: those whose d + 2 values are all finite.
    pub samples: usize,
}

/// The indices of the `d` inputs from `rows`, the Saltelli design's outputs (per sample
/// A, B, AB⁽¹⁾ … AB⁽ᵈ⁾), with `bootstrap` resamples seeded by `seed`. A sample with a value
/// that is not finite (a failed row) is left out whole; with fewer than two samples left
/// every index is NaN.
///
/// # Panics
/// If `rows.len()` is not a multiple of d + 2.
pub fn indices(rows: &[f64], d: usize, bootstrap: u64, seed: u64) -> Indices {
    indices_until(rows, d, bootstrap, seed, &|| false).expect("never stopped")
}

/// [`indices`], giving up (`None`) as soon as `stop` says so, which it is asked every 32
/// bootstrap resamples (a few milliseconds of a large design).
pub fn indices_until(rows: &[f64], d: usize, bootstrap: u64, seed: u64, stop: &dyn Fn() -> bool) -> Option<Indices> {
    let per = d + 2;
    assert!(rows.len().is_multiple_of(per), "{} values are not whole samples of {per}", rows.len());
    let samples: Vec<&[f64]> = rows.chunks_exact(per).filter(|s| s.iter().all(|v| v.is_finite())).collect();
    let n = samples.len();
    let nan = Index { s1: f64::NAN, s1_conf: f64::NAN, st: f64::NAN, st_conf: f64::NAN };
    if n < 2 {
        return Some(Indices { inputs: vec![nan; d], samples: n });
    }
    let mut s1 = vec![0.0; d];
    let mut st = vec![0.0; d];
    estimate(samples.iter().copied(), &mut s1, &mut st);
    // bootstrap: the spread of the estimates over resamples of the samples
    let mut stats = vec![Welford::default(); 2 * d];
    let (mut b1, mut bt) = (vec![0.0; d], vec![0.0; d]);
    let mut picks = vec![0usize; n];
    for r in 0..bootstrap {
        if r % 32 == 0 && stop() {
            return None;
        }
        let mut rng = super::sample::SplitMix::new(seed ^ super::sample::mix(r.wrapping_add(0x5eed)));
        for p in picks.iter_mut() {
            *p = rng.below(n as u64) as usize;
        }
        estimate(picks.iter().map(|&p| samples[p]), &mut b1, &mut bt);
        // a resample of one repeated sample has no variance: it tells nothing of the spread
        for j in 0..d {
            if b1[j].is_finite() && bt[j].is_finite() {
                stats[j].push(b1[j]);
                stats[d + j].push(bt[j]);
            }
        }
    }
    let inputs = (0..d)
        .map(|j| Index { s1: s1[j], s1_conf: 1.96 * stats[j].std(), st: st[j], st_conf: 1.96 * stats[d + j].std() })
        .collect();
    Some(Indices { inputs, samples: n })
}

/// S1 and ST of `samples` (each A, B, AB⁽¹⁾ … AB⁽ᵈ⁾), in two passes: the mean over A ∪ B,
/// then the centred sums, so that an output whose spread is small against its mean keeps
/// its digits.
fn estimate<'a>(samples: impl Iterator<Item = &'a [f64]> + Clone, s1: &mut [f64], st: &mut [f64]) {
    let (mut n, mut sum) = (0.0, 0.0);
    for s in samples.clone() {
        n += 1.0;
        sum += s[0] + s[1];
    }
    let mean = sum / (2.0 * n);
    let mut var = 0.0;
    s1.fill(0.0);
    st.fill(0.0);
    for s in samples {
        let (a, b) = (s[0] - mean, s[1] - mean);
        var += a * a + b * b;
        for (j, &ab) in s[2..].iter().enumerate() {
            let ab = ab - mean;
            s1[j] += b * (ab - a);
            st[j] += (a - ab) * (a - ab);
        }
    }
    let var = var / (2.0 * n);
    for j in 0..s1.len() {
        s1[j] /= n * var;
        st[j] /= 2.0 * n * var;
    }
}

/// Welford's running mean and variance.
#[derive(Clone, Copy, Debug, Default)]
struct Welford {
    n: f64,
    mean: f64,
    m2: f64,
}

impl Welford {
    fn push(&mut self, x: f64) {
        self.n += 1.0;
        let delta = x - self.mean;
        self.mean += delta / self.n;
        self.m2 += delta * (x - self.mean);
    }

    /// The sample standard deviation (n − 1), NaN below two values (never a false 0).
    fn std(&self) -> f64 {
        if self.n < 2.0 { f64::NAN } else { (self.m2 / (self.n - 1.0)).sqrt() }
    }
}
