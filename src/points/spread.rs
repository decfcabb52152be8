//! A few points spread over a larger source, for a preview of what a study will give
//! (`ridestudy check`): point `i` of the sample is point `(i·P) mod N` of the source, with
//! `P` the integer nearest `N/φ` that is coprime with `N`. The map is a permutation of the
//! source's indices, so a sample never repeats a point and a sample of every point is the
//! whole source, and successive indices land far apart (a Fibonacci lattice of the index),
//! which mixes the digits of every axis instead of aliasing with one of them as a plain
//! stride would.

use super::{PointSource, PointWalk};
use crate::models::Values;

/// The golden ratio.
const PHI: f64 = 1.618_033_988_749_895;

/// The first `n` points of the spread permutation of `source`.
pub struct Spread<'a> {
    source: &'a dyn PointSource,
    n: u64,
    step: u64,
}

impl<'a> Spread<'a> {
    /// `n` points (at most the source's) spread over `source`.
    pub fn new(source: &'a dyn PointSource, n: u64) -> Self {
        let total = source.len();
        let n = n.min(total);
        let step = if n == total { 1 } else { coprime_near(total, total as f64 / PHI) };
        Self { source, n, step }
    }

    /// The source index of sample point `i`.
    pub fn index(&self, i: u64) -> u64 {
        ((i as u128 * self.step as u128) % self.source.len().max(1) as u128) as u64
    }

    /// Whether the sample is every point of the source.
    pub fn is_whole(&self) -> bool {
        self.n == self.source.len()
    }
}

fn gcd(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// The integer nearest `x` in 1..n that is coprime with `n` (1 when n ≤ 2).
fn coprime_near(n: u64, x: f64) -> u64 {
    let x = (x.round() as u64).clamp(1, n.saturating_sub(1).max(1));
    (0..n)
        .flat_map(|d| [x.saturating_add(d), x.saturating_sub(d)])
        .find(|&p| p >= 1 && p < n.max(2) && gcd(p, n) == 1)
        .unwrap_or(1)
}

impl PointSource for Spread<'_> {
    fn len(&self) -> u64 {
        self.n
    }

    fn fill(&self, index: u64, values: &mut Values) {
        self.source.fill(self.index(index), values);
    }

    fn walk(&self, start: u64) -> Box<dyn PointWalk + '_> {
        let mut walk = SpreadWalk { spread: self, i: start, values: [f64::NAN; crate::models::MAX_INPUTS] };
        walk.load();
        Box::new(walk)
    }
}

struct SpreadWalk<'a> {
    spread: &'a Spread<'a>,
    i: u64,
    values: Values,
}

impl SpreadWalk<'_> {
    fn load(&mut self) {
        self.values.fill(f64::NAN);
        if self.i < self.spread.n {
            self.spread.fill(self.i, &mut self.values);
        }
    }
}

impl PointWalk for SpreadWalk<'_> {
    fn point(&self) -> u64 {
        self.i
    }

    fn values(&self) -> &Values {
        &self.values
    }

    fn advance(&mut self) {
        self.i += 1;
        self.load();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::quarter_car::spec::In;

    fn grid(axes: &str) -> super::super::Grid {
        let text = format!(
            "name = \"s\"\nmodel = \"quarter_car\"\ndescription = \"d\"\n[fixed]\nm_s = 400.0\nmn_ms = 0.1\np_k = 8.0\n[axes]\n{axes}\n"
        );
        super::super::Grid::new(&crate::study::from_text(std::path::Path::new("s.toml"), &text).unwrap())
    }

    #[test]
    fn a_spread_is_a_permutation_and_covers_every_axis() {
        // 40 values of k (the inner axis) by 25 of c: 1000 points
        let g = grid("c = { linspace = [100.0, 2500.0, 25] }\nk = { linspace = [10000.0, 49000.0, 40] }");
        let whole = Spread::new(&g, 5000);
        assert!(whole.is_whole() && whole.len() == 1000);
        let mut seen: Vec<u64> = (0..1000).map(|i| whole.index(i)).collect();
        seen.sort_unstable();
        assert_eq!(seen, (0..1000).collect::<Vec<_>>(), "every point exactly once");
        // 100 of them: a plain stride of 10 would give only 4 of the 40 k values
        let sample = Spread::new(&g, 100);
        assert!(!sample.is_whole());
        let mut ks = std::collections::BTreeSet::new();
        let mut cs = std::collections::BTreeSet::new();
        let mut walk = sample.walk(0);
        for i in 0..100 {
            assert_eq!(walk.point(), i);
            let mut v = [f64::NAN; crate::models::MAX_INPUTS];
            g.fill(sample.index(i), &mut v);
            assert!(walk.values().iter().zip(&v).all(|(a, b)| a.to_bits() == b.to_bits()), "point {i}");
            ks.insert(v[In::k].to_bits());
            cs.insert(v[In::c].to_bits());
            walk.advance();
        }
        assert!(ks.len() >= 30 && cs.len() >= 20, "{} k values and {} c values", ks.len(), cs.len());
    }

    #[test]
    fn coprime_steps() {
        for n in [1u64, 2, 3, 4, 10, 1000, 1 << 20, 999_999_937] {
            let p = coprime_near(n, n as f64 / PHI);
            assert!(p >= 1 && (n <= 1 || p < n) && gcd(p, n) == 1, "n = {n}: p = {p}");
        }
    }
}
