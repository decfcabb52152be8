//! Space-filling samples of the unit cube, each coordinate a pure function of (seed, sample
//! index, dimension), so that any point of a sample is computed alone: the basis of sampled
//! studies (`[sample]`, issue 19), whose parts, shards and resumes must give the same values
//! bit for bit wherever they start.
//!
//! - **Sobol'** (Joe and Kuo's D6 direction numbers, from the `sobol` crate), point i taken
//!   directly as the XOR of the direction numbers of the bits of its Gray code (the crate
//!   walks the same order one point at a time), then Owen-scrambled: a nested uniform
//!   scramble of the leading 32 bits by the Laine–Karras hash on the reversed bits (Burley
//!   2020, "Practical hash-based Owen scrambling"), seeded per dimension, which keeps every
//!   elementary interval's one point per interval; the bits below are random.
//! - **Latin hypercube**: in each dimension a seeded permutation of the n strata (Kensler
//!   2013, "Correlated multi-jittered sampling": a hash permutation of [0, n) by cycle
//!   walking, any n), jittered within its stratum.
//! - **Random**: a seeded hash of (index, dimension).

use std::sync::OnceLock;

/// How a sample fills the cube.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Scrambled Sobol' (n a power of two for its balance).
    Sobol,
    /// Latin hypercube: exactly one point per stratum 1/n in every dimension.
    Lhs,
    /// Independent uniform points.
    Random,
}

/// Dimensions with direction numbers (more than a study has inputs).
pub const MAX_DIMS: usize = 64;
/// Bits of the Sobol' construction (up to 2³² points).
const BITS: usize = 32;

/// The direction numbers of the first [`MAX_DIMS`] dimensions, in the top 32 bits.
fn directions() -> &'static [Vec<u64>] {
    static DIRECTIONS: OnceLock<Vec<Vec<u64>>> = OnceLock::new();
    DIRECTIONS.get_or_init(|| {
        let params = sobol::params::JoeKuoD6::minimal();
        sobol::Sobol::<f64>::init_direction_vals::<u32>(MAX_DIMS, BITS, &params)
    })
}

/// Coordinate `dim` of point `index` of an `n`-point sample, in [0, 1).
///
/// # Panics
/// If `dim >= MAX_DIMS`, or for Sobol' if `index >= 2³²`, or for LHS if `index >= n`.
pub fn unit(method: Method, seed: u64, n: u64, index: u64, dim: usize) -> f64 {
    assert!(dim < MAX_DIMS, "dimension {dim} beyond the {MAX_DIMS} a sample has");
    let key = key(seed, dim);
    match method {
        Method::Sobol => scrambled(sobol_bits(index, dim), key, index),
        Method::Lhs => {
            assert!(index < n, "sample {index} of {n}");
            let stratum = permute(index, n, key as u32);
            // below 1 even where the division rounds up
            ((stratum as f64 + to_unit(mix(key ^ mix(index ^ 0x5bd1_e995)))) / n as f64).min(1.0 - f64::EPSILON / 2.0)
        }
        Method::Random => to_unit(mix(key ^ mix(index))),
    }
}

/// The points of a sample in index order, each computed from the last: for Sobol' the next
/// point's bits are the last's with one direction number XORed in per dimension (Gray-code
/// order), and the scrambling keys are kept, so that a point costs a scramble per coordinate
/// instead of a sum over its index's bits. Bit for bit the values of [`unit()`].
#[derive(Clone, Debug)]
pub struct Walker {
    method: Method,
    seed: u64,
    n: u64,
    index: u64,
    /// Unscrambled Sobol' bits of the current point, per dimension.
    bits: Vec<u64>,
    /// The scrambling key of each dimension.
    keys: Vec<u64>,
}

impl Walker {
    /// A walk over the first `dims` coordinates of an `n`-point sample, at point `index`.
    ///
    /// # Panics
    /// As [`unit()`].
    pub fn new(method: Method, seed: u64, n: u64, dims: usize, index: u64) -> Self {
        assert!(dims <= MAX_DIMS, "{dims} dimensions beyond the {MAX_DIMS} a sample has");
        let keys = (0..dims).map(|d| key(seed, d)).collect();
        let bits = match method {
            Method::Sobol => (0..dims).map(|d| sobol_bits(index, d)).collect(),
            _ => Vec::new(),
        };
        Self { method, seed, n, index, bits, keys }
    }

    /// The current point's index.
    pub fn index(&self) -> u64 {
        self.index
    }

    /// Moves to the next point.
    pub fn advance(&mut self) {
        self.index += 1;
        if self.method == Method::Sobol {
            assert!(self.index < 1 << BITS, "Sobol' point {} beyond 2^32", self.index);
            let bit = self.index.trailing_zeros() as usize;
            let dirs = directions();
            for (d, b) in self.bits.iter_mut().enumerate() {
                *b ^= dirs[d][bit] >> 32;
            }
        }
    }

    /// Moves to point `index`: one step when it is the next, else computed afresh.
    pub fn seek(&mut self, index: u64) {
        if index == self.index + 1 {
            self.advance();
        } else if index != self.index {
            *self = Self::new(self.method, self.seed, self.n, self.keys.len(), index);
        }
    }

    /// Coordinate `dim` of the current point, in [0, 1).
    pub fn coordinate(&self, dim: usize) -> f64 {
        match self.method {
            Method::Sobol => scrambled(self.bits[dim], self.keys[dim], self.index),
            method => unit(method, self.seed, self.n, self.index, dim),
        }
    }
}

/// The scrambling key of dimension `dim` of a sample seeded `seed`.
fn key(seed: u64, dim: usize) -> u64 {
    mix(seed ^ mix(dim as u64 + 1))
}

/// A Sobol' coordinate from its unscrambled 32 bits: the top bits Owen-scrambled by `key`,
/// the bits below random (a hash of the key and the point's index).
fn scrambled(bits: u64, key: u64, index: u64) -> f64 {
    let v = owen(bits as u32, key as u32);
    let low = mix(key ^ mix(index)) >> 32;
    to_unit((u64::from(v) << 32) | low)
}

/// The unscrambled Sobol' coordinate as the top 32 bits of a u64 (the `sobol` crate's
/// point `index` at 32-bit resolution).
pub fn sobol_bits(index: u64, dim: usize) -> u64 {
    assert!(index < 1 << BITS, "Sobol' point {index} beyond 2^32");
    let dirs = &directions()[dim];
    let (mut gray, mut x) = (index ^ (index >> 1), 0);
    while gray != 0 {
        x ^= dirs[gray.trailing_zeros() as usize];
        gray &= gray - 1;
    }
    x >> 32
}

/// A u64 as a number in [0, 1): its top 53 bits.
fn to_unit(x: u64) -> f64 {
    (x >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A seeded stream of random numbers (SplitMix64), for the bootstrap of the sensitivity
/// indices.
#[derive(Clone, Debug)]
pub struct SplitMix(u64);

impl SplitMix {
    /// The stream of `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        mix(self.0)
    }

    /// A number in [0, n) (the multiply-shift map of 64 random bits; a bias below n / 2⁶⁴).
    pub fn below(&mut self, n: u64) -> u64 {
        ((u128::from(self.next_u64()) * u128::from(n)) >> 64) as u64
    }
}

/// SplitMix64's finaliser: a bijective mix of 64 bits.
pub fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Owen's nested uniform scramble of a 32-bit fraction (Burley 2020): each bit flipped by a
/// hash of the bits above it, seeded.
fn owen(x: u32, seed: u32) -> u32 {
    let mut v = x.reverse_bits();
    v ^= v.wrapping_mul(0x3d20_adea);
    v = v.wrapping_add(seed);
    v = v.wrapping_mul((seed >> 16) | 1);
    v ^= v.wrapping_mul(0x0552_6c56);
    v ^= v.wrapping_mul(0x53a2_2864);
    v.reverse_bits()
}

/// Kensler's hash permutation of [0, n): element i's image, seeded (cycle walking keeps it a
/// bijection for any n).
fn permute(i: u64, n: u64, seed: u32) -> u64 {
    assert!(n < 1 << 32, "a Latin hypercube of {n} points");
    let (l, p) = (n as u32, seed);
    let mut w = l.wrapping_sub(1);
    for shift in [1, 2, 4, 8, 16] {
        w |= w >> shift;
    }
    let mut i = i as u32;
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170_893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | p >> 27);
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < l {
            break;
        }
    }
    u64::from(i.wrapping_add(p) % l)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The direct evaluation is the `sobol` crate's sequence, bit for bit.
    #[test]
    fn sobol_points_are_the_reference_sequence() {
        let params = sobol::params::JoeKuoD6::minimal();
        let reference = sobol::Sobol::<f64>::new_with_resolution(8, &params, Some(BITS));
        for (i, point) in reference.take(4096).enumerate() {
            for (d, &x) in point.iter().enumerate() {
                let ours = (sobol_bits(i as u64, d) << 32) as f64 / 18_446_744_073_709_551_616_f64;
                assert_eq!(ours.to_bits(), x.to_bits(), "point {i}, dimension {d}");
            }
        }
    }

    /// Every elementary interval of width 1/n in each dimension holds one point of a
    /// scrambled Sobol' sample of n = 2^m, and exactly one point of an LHS of any n.
    /// The walker gives the values of `unit` bit for bit, stepping and seeking.
    #[test]
    fn the_walker_is_unit() {
        for method in [Method::Sobol, Method::Lhs, Method::Random] {
            let n = 300;
            let mut w = Walker::new(method, 5, n, 7, 3);
            for i in 3..n {
                for d in 0..7 {
                    assert_eq!(w.coordinate(d).to_bits(), unit(method, 5, n, i, d).to_bits(), "{method:?} {i} {d}");
                }
                w.advance();
            }
            w.seek(17);
            assert_eq!(w.coordinate(2).to_bits(), unit(method, 5, n, 17, 2).to_bits());
            w.seek(18);
            assert_eq!(w.coordinate(6).to_bits(), unit(method, 5, n, 18, 6).to_bits());
        }
    }

    #[test]
    fn samples_are_stratified() {
        for (method, n) in [(Method::Sobol, 1024), (Method::Lhs, 1000), (Method::Lhs, 7)] {
            for seed in [1, 2] {
                for d in 0..6 {
                    let mut count = vec![0; n as usize];
                    for i in 0..n {
                        let u = unit(method, seed, n, i, d);
                        assert!((0.0..1.0).contains(&u));
                        count[(u * n as f64) as usize] += 1;
                    }
                    assert!(count.iter().all(|&c| c == 1), "{method:?}, n {n}, seed {seed}, dimension {d}");
                }
            }
        }
        // Sobol' pairs of dimensions: 2^m points in the 2^m cells of 2^a × 2^(m−a)
        let n = 256u64;
        for (a, b) in [(0, 1), (2, 5)] {
            let mut cells = vec![0; 256];
            for i in 0..n {
                let (u, v) = (unit(Method::Sobol, 9, n, i, a), unit(Method::Sobol, 9, n, i, b));
                cells[(u * 16.0) as usize * 16 + (v * 16.0) as usize] += 1;
            }
            assert!(cells.iter().all(|&c| c == 1), "dimensions {a}, {b}");
        }
    }

    /// The seed reproduces a sample and changes it; Sobol' integrates a smooth function
    /// better than random points.
    #[test]
    fn seeds_and_discrepancy() {
        for method in [Method::Sobol, Method::Lhs, Method::Random] {
            let a: Vec<f64> = (0..64).map(|i| unit(method, 3, 64, i, 2)).collect();
            let b: Vec<f64> = (0..64).map(|i| unit(method, 3, 64, i, 2)).collect();
            let c: Vec<f64> = (0..64).map(|i| unit(method, 4, 64, i, 2)).collect();
            assert_eq!(a, b);
            assert_ne!(a, c, "{method:?}: another seed, another sample");
        }
        // ∫ Π (½ + x_d) over [0, 1]^4 = 1: the mean absolute error over 20 seeds
        let error = |method: Method| {
            let n = 1024;
            let estimate = |seed| {
                (0..n).map(|i| (0..4).map(|d| 0.5 + unit(method, seed, n, i, d)).product::<f64>()).sum::<f64>()
                    / n as f64
            };
            (0..20u64).map(|seed| (estimate(seed) - 1.0).abs()).sum::<f64>() / 20.0
        };
        let (sobol, random) = (error(Method::Sobol), error(Method::Random));
        assert!(sobol < random / 10.0, "Sobol' error {sobol}, random {random}");
    }
}
