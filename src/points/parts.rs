//! Parts and shards. The point range is cut into parts, the unit that is written to one
//! Parquet file, resumed and distributed: a part is either complete at its final name or
//! recomputed. The cut depends only on the number of points and the cost class of the
//! study, never on the number of shards or threads, so every way of running a study writes
//! the same parts. Shard I of N takes the parts j with j mod N = I: deterministic, disjoint,
//! and balanced, because neighbouring parts cost alike.

use std::fmt;
use std::str::FromStr;

/// Points a part holds at least (small studies are one part).
const MIN_PART: u64 = 1024;
/// A study is cut into at least this many parts when it is large enough, so that shards and
/// resumes have something to share.
const TARGET_PARTS: u64 = 64;

/// How the parts of a study are cut.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Parts {
    total: u64,
    size: u64,
}

/// One part: points `start..end`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Part {
    /// Part number (file `part-NNNNN.parquet`).
    pub index: u64,
    /// First point.
    pub start: u64,
    /// One past the last point.
    pub end: u64,
}

impl Part {
    /// Number of points.
    pub fn len(&self) -> u64 {
        self.end - self.start
    }

    /// Whether the part is empty (never).
    pub fn is_empty(&self) -> bool {
        self.end == self.start
    }
}

impl Parts {
    /// The parts of a study of `total` points whose parts should hold at most `max_part`
    /// points (about ten seconds of work on one core, so that a crash loses little).
    pub fn new(total: u64, max_part: u64) -> Self {
        let want = total.div_ceil(TARGET_PARTS).next_multiple_of(MIN_PART);
        Self { total, size: want.clamp(MIN_PART, max_part.max(MIN_PART)) }
    }

    /// Rebuilds the cut recorded in a manifest.
    pub fn with_size(total: u64, size: u64) -> Self {
        Self { total, size: size.max(1) }
    }

    /// Points per part (the last may hold fewer).
    pub fn size(&self) -> u64 {
        self.size
    }

    /// Number of parts.
    pub fn count(&self) -> u64 {
        self.total.div_ceil(self.size)
    }

    /// Part j.
    pub fn part(&self, j: u64) -> Part {
        let start = j * self.size;
        // saturating: the last part of a study of nearly 2^64 points ends at the total
        Part { index: j, start, end: start.saturating_add(self.size).min(self.total) }
    }

    /// The parts of a shard, in order.
    pub fn of_shard(&self, shard: Shard) -> impl Iterator<Item = Part> + '_ {
        (shard.index..self.count()).step_by(shard.count as usize).map(|j| self.part(j))
    }
}

/// Shard I of N (`--shard I/N`, 0-based, as Slurm's array task ids).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    /// I, 0 ≤ I < N.
    pub index: u64,
    /// N ≥ 1.
    pub count: u64,
}

impl Shard {
    /// The whole study.
    pub const ALL: Shard = Shard { index: 0, count: 1 };
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || format!("invalid shard {s:?}: expected I/N with 0 <= I < N, for example 0/4");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (i.trim().parse::<u64>().map_err(|_| bad())?, n.trim().parse::<u64>().map_err(|_| bad())?);
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 200, rng_seed: proptest::test_runner::RngSeed::Fixed(8), ..ProptestConfig::default() })]

        /// The shards of any cut cover every point exactly once.
        #[test]
        fn shards_partition_the_points(total in 1u64..5_000_000, max_part in 1u64..3_000_000, n in 1u64..9) {
            let parts = Parts::new(total, max_part);
            let mut covered = vec![0u8; parts.count() as usize];
            let mut points = 0;
            for i in 0..n {
                for part in parts.of_shard(Shard { index: i, count: n }) {
                    covered[part.index as usize] += 1;
                    points += part.len();
                    prop_assert!(!part.is_empty() && part.end <= total);
                }
            }
            prop_assert!(covered.iter().all(|&c| c == 1));
            prop_assert_eq!(points, total);
        }
    }

    #[test]
    fn parse_shards() {
        assert_eq!("2/4".parse::<Shard>(), Ok(Shard { index: 2, count: 4 }));
        assert!("4/4".parse::<Shard>().is_err());
        assert!("1/0".parse::<Shard>().is_err());
        assert!("x".parse::<Shard>().is_err());
    }

    #[test]
    fn cut_depends_on_size_only() {
        assert_eq!(Parts::new(5, 1 << 20).count(), 1);
        assert_eq!(Parts::new(1 << 20, 1 << 20).count(), 64);
        assert_eq!(Parts::new(100_000_000, 1 << 20).size(), 1 << 20);
    }
}
