//! `--shard K/N`: the K-th of N contiguous slices of a batch's (map, configuration) list, so
//! that a cluster scheduler can spread one batch over machines and concatenate their CSVs.

use std::ops::Range;

/// The K-th (1-based) of N slices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1 ≤ index ≤ count.
    pub index: usize,
    /// N ≥ 1.
    pub count: usize,
}

impl Shard {
    /// The whole list.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Parses `K/N` with 1 ≤ K ≤ N.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| format!("expected K/N (e.g. 2/8), got {text:?}"))?;
        let parse = |part: &str, what: &str| {
            part.trim()
                .parse::<usize>()
                .map_err(|_| format!("{what} in {text:?} is not a whole number"))
        };
        let (index, count) = (parse(k, "K")?, parse(n, "N")?);
        if count == 0 || index == 0 || index > count {
            return Err(format!("expected 1 <= K <= N in K/N, got {text:?}"));
        }
        Ok(Shard { index, count })
    }

    /// The positions of this slice in a list of `len` items: slice k of N holds
    /// `[⌊(k−1)·len/N⌋, ⌊k·len/N⌋)`, so the slices are contiguous, in order, differ in size by
    /// at most one and together hold every item once.
    pub fn range(&self, len: usize) -> Range<usize> {
        let bound = |k: usize| (k as u128 * len as u128 / self.count as u128) as usize;
        bound(self.index - 1)..bound(self.index)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slices_partition_the_list_in_order() {
        for len in [0, 1, 5, 7, 100, 101] {
            for count in 1..=9 {
                let mut next = 0;
                for index in 1..=count {
                    let range = Shard { index, count }.range(len);
                    assert_eq!(range.start, next, "len {len} shard {index}/{count}");
                    assert!(range.len() <= len / count + 1);
                    next = range.end;
                }
                assert_eq!(next, len);
            }
        }
    }

    #[test]
    fn parses_k_of_n_and_refuses_the_rest() {
        assert_eq!(Shard::parse("2/8").unwrap(), Shard { index: 2, count: 8 });
        assert_eq!(Shard::parse(" 1 / 1 ").unwrap(), Shard::ALL);
        for bad in ["0/3", "4/3", "1/0", "a/2", "3", "", "1/2/3", "-1/2"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }
}
