//! How the accumulator's 128-bit sums travel through MPI, which has no 128-bit integer type.
//!
//! Each sum is cut into limbs of `bits` bits (least significant first), each in a `u64` word,
//! so that MPI's built-in integer sum adds them element-wise without a user-defined operation.
//! A limb is below 2^bits, so the sum of one limb over k ranks stays below k 2^bits, which must
//! not exceed 2^64: with `bits = 64 - ceil(log2 k)` it cannot overflow. The limbs' totals are
//! recombined as sum_j total_j 2^(bits j), modulo 2^(bits x limbs) (or 2^128 if that is less):
//! that is the true sum modulo the same power, because each rank's limbs are its sum modulo it,
//! and integer addition commutes with the reduction.
//!
//! - [`Limbs::wide`]: four 32-bit limbs, 32 bytes a sum, any 128-bit sum (the modulus is 2^128),
//!   below 2^32 ranks.
//! - [`Limbs::narrow`]: as few words as the data allows. A sample's value on the fixed-point
//!   grid is below 2^63 in magnitude (the accumulator checks it), so the sum of N samples is
//!   below N 2^63 < 2^(63 + bitlen N): a signed integer of 64 + bitlen N bits. Limbs covering
//!   that many bits, with `bits = 64 - ceil(log2 k)` so that the word sums cannot carry out,
//!   give the sum modulo 2^(bits x limbs), from which the sign extension recovers it exactly.
//!   For the MNIST-shaped workload (60,000 samples, bitlen 16: 80 bits) that is two words, 16
//!   bytes a sum, for up to 2^16 ranks.

/// A limb encoding of 128-bit sums in 64-bit words.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limbs {
    /// Bits per limb, 1 to 64.
    bits: u32,
    /// Limbs per sum.
    count: u32,
}

/// The number of bits of `n`: the least b with n < 2^b.
fn bit_length(n: u64) -> u32 {
    u64::BITS - n.leading_zeros()
}

impl Limbs {
    /// Four 32-bit limbs: any 128-bit sum, below 2^32 ranks.
    pub fn wide() -> Self {
        Self { bits: 32, count: 4 }
    }

    /// The fewest words that carry exactly, over `ranks` ranks, the sums of at most `samples`
    /// samples whose values on the grid are below 2^63 in magnitude.
    ///
    /// # Errors
    ///
    /// If `ranks` is 0 or above 2^32 (the wide encoding's bound, kept as this one's too).
    pub fn narrow(samples: u64, ranks: u64) -> Result<Self, String> {
        if ranks == 0 || ranks > 1 << 32 {
            return Err(format!(
                "{ranks} ranks: between 1 and 2^32 ranks are supported"
            ));
        }
        // ceil(log2 ranks) carry bits: ranks x (2^bits - 1) < 2^64.
        let bits = 64 - bit_length(ranks - 1);
        // A signed sum of N values below 2^63: |sum| < 2^(63 + bitlen N), at most 128 bits.
        let needed = (64 + bit_length(samples)).min(128);
        Ok(Self {
            bits,
            count: needed.div_ceil(bits),
        })
    }

    /// Words per sum.
    pub fn words(&self) -> usize {
        self.count as usize
    }

    /// The bits the recombined sums are exact modulo: bits x limbs, at most 128.
    fn modulus_bits(&self) -> u32 {
        (self.bits * self.count).min(128)
    }

    /// Appends each sum's limbs, least significant first, to `out`.
    pub fn encode(&self, sums: &[i128], out: &mut Vec<u64>) {
        let mask = if self.bits == 64 {
            u128::from(u64::MAX)
        } else {
            (1u128 << self.bits) - 1
        };
        out.reserve(sums.len() * self.words());
        for s in sums {
            // Two's complement: the sum modulo 2^128; its low limbs are it modulo 2^(bits j).
            let u = *s as u128;
            out.extend((0..self.count).map(|j| {
                let shift = self.bits * j;
                if shift >= 128 {
                    0
                } else {
                    ((u >> shift) & mask) as u64
                }
            }));
        }
    }

    /// The sums whose limbs, added over ranks, are `words`: the inverse of [`encode`]
    /// (`Self::encode`) for sums of encodings, exact when the true sums lie within the
    /// encoding's signed range (see the module's documentation).
    pub fn decode(&self, words: &[u64]) -> Vec<i128> {
        let t = self.modulus_bits();
        words
            .chunks_exact(self.words())
            .map(|limbs| {
                let v = limbs
                    .iter()
                    .zip(0..)
                    .filter(|(_, j)| self.bits * j < 128)
                    .fold(0u128, |acc, (w, j)| {
                        acc.wrapping_add(u128::from(*w) << (self.bits * j))
                    });
                if t == 128 {
                    v as i128
                } else {
                    // Modulo 2^t, then the sign of bit t - 1.
                    ((v << (128 - t)) as i128) >> (128 - t)
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng, rngs::StdRng};

    /// Encodes each rank's sums, adds the words as MPI's u64 sum would, decodes; `None` if a
    /// word sum overflowed.
    fn try_reduce(limbs: Limbs, parts: &[Vec<i128>]) -> Option<Vec<i128>> {
        let encoded: Vec<Vec<u64>> = parts
            .iter()
            .map(|p| {
                let mut out = Vec::new();
                limbs.encode(p, &mut out);
                out
            })
            .collect();
        let mut total = vec![0u64; encoded[0].len()];
        for e in &encoded {
            for (t, w) in total.iter_mut().zip(e) {
                *t = t.checked_add(*w)?;
            }
        }
        Some(limbs.decode(&total))
    }

    fn reduce(limbs: Limbs, parts: &[Vec<i128>]) -> Vec<i128> {
        try_reduce(limbs, parts).expect("a word sum overflowed u64")
    }

    #[test]
    fn wide_limbs_add_like_i128() {
        let a = vec![i128::MAX / 3, -7, i128::MIN / 5, 0, 1 << 100];
        let b = vec![12345, -(1 << 90), 99, -1, -(1 << 100)];
        let want: Vec<i128> = a.iter().zip(&b).map(|(x, y)| x + y).collect();
        assert_eq!(reduce(Limbs::wide(), &[a, b]), want);
    }

    #[test]
    fn narrow_sizes() {
        // 60,000 samples: 80 bits; 63-bit limbs on 2 ranks, 48-bit ones on 2^16.
        assert_eq!(Limbs::narrow(60_000, 1).unwrap().words(), 2);
        assert_eq!(Limbs::narrow(60_000, 2).unwrap().words(), 2);
        assert_eq!(Limbs::narrow(60_000, 1 << 16).unwrap().words(), 2);
        // 40-bit limbs still cover 80 bits in two; 39-bit ones need three.
        assert_eq!(Limbs::narrow(60_000, 1 << 24).unwrap().words(), 2);
        assert_eq!(Limbs::narrow(60_000, (1 << 24) + 1).unwrap().words(), 3);
        // A single sample fits one 64-bit word on one rank (65 bits do not).
        assert_eq!(Limbs::narrow(1, 1).unwrap().words(), 2);
        assert_eq!(Limbs::narrow(0, 1).unwrap().words(), 1);
        assert_eq!(Limbs::narrow(u64::MAX, 1 << 32).unwrap().words(), 4);
        assert!(Limbs::narrow(10, 0).is_err());
        assert!(Limbs::narrow(10, (1 << 32) + 1).is_err());
    }

    /// Sums of `n` values of magnitude up to 2^63 - 1 split over `ranks` ranks, at the extremes
    /// of the narrow encoding's range: every value at +max, at -max, and random mixes.
    #[test]
    fn narrow_limbs_are_exact_at_the_bound() {
        let max = i128::from(i64::MAX);
        let mut rng = StdRng::seed_from_u64(7);
        for (n, ranks) in [
            (1u64, 1u64),
            (2, 2),
            (60_000, 2),
            (60_000, 3),
            (5, 5),
            (1000, 64),
        ] {
            let limbs = Limbs::narrow(n, ranks).unwrap();
            for sign in [1i128, -1, 0] {
                // Rank r holds its share of the n samples; 3 sums per rank.
                let parts: Vec<Vec<i128>> = (0..ranks)
                    .map(|r| {
                        let share = i128::from(n * (r + 1) / ranks - n * r / ranks);
                        (0..3)
                            .map(|_| {
                                if sign == 0 {
                                    (0..share).map(|_| rng.random_range(-max..=max)).sum()
                                } else {
                                    sign * share * max
                                }
                            })
                            .collect()
                    })
                    .collect();
                let want: Vec<i128> = (0..3).map(|i| parts.iter().map(|p| p[i]).sum()).collect();
                assert_eq!(reduce(limbs, &parts), want, "n {n}, ranks {ranks}");
                assert_eq!(reduce(Limbs::wide(), &parts), want);
            }
        }
    }

    /// A limb one bit too wide overflows the word sums, and too few limbs lose the top bits:
    /// the checks above would catch either mistake.
    #[test]
    fn too_narrow_an_encoding_is_wrong() {
        let max = i128::from(i64::MAX);
        let tight = Limbs { bits: 63, count: 2 };
        // Two ranks with 63-bit limbs: fine; 64-bit limbs of two ranks' values overflow.
        let parts = vec![vec![-max], vec![-max]];
        assert_eq!(reduce(tight, &parts), vec![-2 * max]);
        assert_eq!(try_reduce(Limbs { bits: 64, count: 2 }, &parts), None);
        let short = Limbs { bits: 63, count: 1 };
        assert_ne!(reduce(short, &parts), vec![-2 * max]);
    }
}
