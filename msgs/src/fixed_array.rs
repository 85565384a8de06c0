//! Fixed-size arrays longer than serde's built-in limit of 32 elements.

use std::fmt;
use std::marker::PhantomData;
use std::ops::{Deref, DerefMut};

use serde::de::{Deserialize, Deserializer, Error as _, SeqAccess, Visitor};
use serde::ser::{Serialize, SerializeTuple, Serializer};

/// A ROS fixed-size array `T[N]` of any length.
///
/// Serializes as a tuple of `N` elements, i.e. in CDR without a length
/// prefix, exactly like `[T; N]` for `N <= 32`.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct FixedArray<T, const N: usize>(pub [T; N]);

/// `float64[36]`: a row-major 6x6 covariance matrix.
pub type Covariance36 = FixedArray<f64, 36>;

impl<T: Default, const N: usize> Default for FixedArray<T, N> {
    fn default() -> Self {
        Self(std::array::from_fn(|_| T::default()))
    }
}

impl<T: fmt::Debug, const N: usize> fmt::Debug for FixedArray<T, N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

impl<T, const N: usize> From<[T; N]> for FixedArray<T, N> {
    fn from(a: [T; N]) -> Self {
        Self(a)
    }
}

impl<T, const N: usize> From<FixedArray<T, N>> for [T; N] {
    fn from(a: FixedArray<T, N>) -> Self {
        a.0
    }
}

impl<T, const N: usize> Deref for FixedArray<T, N> {
    type Target = [T; N];
    fn deref(&self) -> &[T; N] {
        &self.0
    }
}

impl<T, const N: usize> DerefMut for FixedArray<T, N> {
    fn deref_mut(&mut self) -> &mut [T; N] {
        &mut self.0
    }
}

impl<T: Serialize, const N: usize> Serialize for FixedArray<T, N> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut tuple = serializer.serialize_tuple(N)?;
        for element in &self.0 {
            tuple.serialize_element(element)?;
        }
        tuple.end()
    }
}

impl<'de, T: Deserialize<'de>, const N: usize> Deserialize<'de> for FixedArray<T, N> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ArrayVisitor<T, const N: usize>(PhantomData<T>);

        impl<'de, T: Deserialize<'de>, const N: usize> Visitor<'de> for ArrayVisitor<T, N> {
            type Value = FixedArray<T, N>;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "an array of {N} elements")
            }

            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut elements = Vec::with_capacity(N);
                while elements.len() < N {
                    match seq.next_element()? {
                        Some(e) => elements.push(e),
                        None => return Err(A::Error::invalid_length(elements.len(), &self)),
                    }
                }
                match elements.try_into() {
                    Ok(array) => Ok(FixedArray(array)),
                    Err(_) => Err(A::Error::invalid_length(N, &self)),
                }
            }
        }

        deserializer.deserialize_tuple(N, ArrayVisitor::<T, N>(PhantomData))
    }
}
