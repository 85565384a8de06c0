//! Binary genotypes: fixed-length bit strings, single-point or uniform crossover, bit-flip
//! mutation.

use crate::{EvolveError, Genetics};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// A bit string, most significant bit of each field first.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Bits(pub Vec<bool>);

impl Bits {
    /// The unsigned value of bits `start..start + len` (most significant first).
    pub fn field(&self, start: usize, len: usize) -> u64 {
        self.0[start..start + len].iter().fold(0u64, |acc, &b| (acc << 1) | u64::from(b))
    }

    /// A bit string from fields `(value, len)`, most significant bit first; values wider than
    /// their field keep their low bits.
    pub fn from_fields(fields: &[(u64, usize)]) -> Bits {
        let mut bits = Vec::new();
        for &(value, len) in fields {
            bits.extend((0..len).rev().map(|k| (value >> k) & 1 == 1));
        }
        Bits(bits)
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// Serialised as its string of `0` and `1`, most significant bit first.
impl serde::Serialize for Bits {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

impl<'de> serde::Deserialize<'de> for Bits {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Bits, D::Error> {
        let text = <String as serde::Deserialize>::deserialize(d)?;
        text.chars()
            .map(|c| match c {
                '0' => Ok(false),
                '1' => Ok(true),
                _ => Err(serde::de::Error::custom(format!("{text:?} is not a bit string (0 and 1 only)"))),
            })
            .collect::<Result<Vec<bool>, _>>()
            .map(Bits)
    }
}

impl std::fmt::Display for Bits {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for &b in &self.0 {
            f.write_str(if b { "1" } else { "0" })?;
        }
        Ok(())
    }
}

/// How two bit strings are crossed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinaryCrossover {
    /// One cut point, uniform over the `len - 1` inner positions; the children swap tails.
    SinglePoint,
    /// Every bit swapped between the children with probability 1/2.
    Uniform,
}

/// How a child is mutated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BitMutation {
    /// With this probability per child, flip one uniformly chosen bit (the paper's "mutation
    /// probability 0.2", read per individual).
    OneBitPerIndividual(f64),
    /// Flip every bit independently with this probability.
    PerBit(f64),
}

/// Operators on bit strings of a fixed length.
#[derive(Clone, Debug, PartialEq)]
pub struct BinaryGenetics {
    pub bits: usize,
    pub crossover: BinaryCrossover,
    /// Probability that a pair of parents is crossed (else the children are copies).
    pub crossover_prob: f64,
    pub mutation: BitMutation,
}

impl BinaryGenetics {
    /// Operators for `bits`-long strings; rates must be probabilities.
    pub fn new(
        bits: usize,
        crossover: BinaryCrossover,
        crossover_prob: f64,
        mutation: BitMutation,
    ) -> Result<Self, EvolveError> {
        if bits == 0 {
            return Err(EvolveError::EmptyGenome("bit"));
        }
        check_probability("crossover probability", crossover_prob)?;
        match mutation {
            BitMutation::OneBitPerIndividual(p) | BitMutation::PerBit(p) => {
                check_probability("mutation probability", p)?
            }
        }
        Ok(BinaryGenetics { bits, crossover, crossover_prob, mutation })
    }

    fn mutate(&self, g: &mut Bits, rng: &mut ChaCha8Rng) {
        match self.mutation {
            BitMutation::OneBitPerIndividual(p) => {
                if rng.random_bool(p) {
                    let k = rng.random_range(0..self.bits);
                    g.0[k] = !g.0[k];
                }
            }
            BitMutation::PerBit(p) => {
                for b in &mut g.0 {
                    if rng.random_bool(p) {
                        *b = !*b;
                    }
                }
            }
        }
    }
}

pub(crate) fn check_probability(name: &'static str, value: f64) -> Result<(), EvolveError> {
    if (0.0..=1.0).contains(&value) {
        Ok(())
    } else {
        Err(EvolveError::Probability { name, value })
    }
}

impl Genetics for BinaryGenetics {
    type Genome = Bits;

    fn random(&self, rng: &mut ChaCha8Rng) -> Bits {
        Bits((0..self.bits).map(|_| rng.random_bool(0.5)).collect())
    }

    fn mate(&self, a: &Bits, b: &Bits, rng: &mut ChaCha8Rng) -> [Bits; 2] {
        let (mut x, mut y) = (a.clone(), b.clone());
        if rng.random_bool(self.crossover_prob) && self.bits > 1 {
            match self.crossover {
                BinaryCrossover::SinglePoint => {
                    let cut = rng.random_range(1..self.bits);
                    for k in cut..self.bits {
                        std::mem::swap(&mut x.0[k], &mut y.0[k]);
                    }
                }
                BinaryCrossover::Uniform => {
                    for k in 0..self.bits {
                        if rng.random_bool(0.5) {
                            std::mem::swap(&mut x.0[k], &mut y.0[k]);
                        }
                    }
                }
            }
        }
        self.mutate(&mut x, rng);
        self.mutate(&mut y, rng);
        [x, y]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn fields_round_trip() {
        let g = Bits::from_fields(&[(65, 7), (4, 3), (9, 4), (17, 5)]);
        assert_eq!(g.len(), 19);
        assert_eq!(g.to_string(), "1000001100100110001");
        assert_eq!((g.field(0, 7), g.field(7, 3), g.field(10, 4), g.field(14, 5)), (65, 4, 9, 17));
    }

    #[test]
    fn single_point_children_keep_every_bit_of_the_parents() {
        let ops = BinaryGenetics::new(19, BinaryCrossover::SinglePoint, 1.0, BitMutation::PerBit(0.0)).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let a = Bits(vec![false; 19]);
        let b = Bits(vec![true; 19]);
        for _ in 0..100 {
            let [x, y] = ops.mate(&a, &b, &mut rng);
            let cut = x.0.iter().position(|&v| v).expect("a cut inside the string");
            assert!(cut >= 1 && x.0[cut..].iter().all(|&v| v) && x.0[..cut].iter().all(|&v| !v));
            assert!(x.0.iter().zip(&y.0).all(|(p, q)| p != q));
        }
    }

    #[test]
    fn one_bit_mutation_flips_one_bit_at_its_rate() {
        let ops =
            BinaryGenetics::new(19, BinaryCrossover::Uniform, 0.0, BitMutation::OneBitPerIndividual(0.2)).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let a = Bits(vec![false; 19]);
        let mut flipped = 0;
        for _ in 0..5000 {
            for child in ops.mate(&a, &a, &mut rng) {
                let ones = child.0.iter().filter(|&&v| v).count();
                assert!(ones <= 1);
                flipped += ones;
            }
        }
        let rate = flipped as f64 / 10_000.0;
        assert!((rate - 0.2).abs() < 0.02, "{rate}");
    }

    #[test]
    fn rates_outside_zero_one_are_refused() {
        let e = BinaryGenetics::new(19, BinaryCrossover::Uniform, 1.5, BitMutation::PerBit(0.1)).unwrap_err();
        assert_eq!(e.to_string(), "crossover probability must be a probability in [0, 1] (got 1.5)");
        assert!(BinaryGenetics::new(19, BinaryCrossover::Uniform, 0.5, BitMutation::PerBit(-0.1)).is_err());
        assert!(BinaryGenetics::new(0, BinaryCrossover::Uniform, 0.5, BitMutation::PerBit(0.1)).is_err());
    }
}
