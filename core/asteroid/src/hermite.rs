//! A 32-parameter cubic Hermite element on the unit cube: values and first derivatives at the
//! 8 corners determine one polynomial in the span of 32 monomials, all of degree <= 3 (20) and
//! `x^3 y, x y^3, x^3 z, x z^3, y^3 z, y z^3, x^2 y z, x y^2 z, x y z^2, x^3 y z, x y^3 z, x y z^3`
//! (a serendipity-type space: the 3D counterpart of Adini's rectangle). It contains every cubic,
//! so the interpolation error is `O(h^4)` in the value without the mixed derivatives a
//! tensor-product tricubic needs. The map from corner data to coefficients is the inverse of the
//! 32 x 32 matrix of the monomials' values and derivatives at the corners (unisolvent; condition
//! number 357), computed by Gauss-Jordan elimination with partial pivoting: same bits everywhere.

/// Number of monomials and of corner data (8 corners x value and 3 derivatives).
pub(crate) const N: usize = 32;

/// Exponents `(a, b, c)` of `x^a y^b z^c`.
const MONOMIALS: [[u8; 3]; N] = {
    let mut m = [[0u8; 3]; N];
    let mut n = 0;
    let mut a = 0;
    while a < 4 {
        let mut b = 0;
        while b < 4 {
            let mut c = 0;
            while c < 4 {
                if a + b + c <= 3 {
                    m[n] = [a, b, c];
                    n += 1;
                }
                c += 1;
            }
            b += 1;
        }
        a += 1;
    }
    let extra: [[u8; 3]; 12] = [
        [3, 1, 0],
        [1, 3, 0],
        [3, 0, 1],
        [1, 0, 3],
        [0, 3, 1],
        [0, 1, 3],
        [2, 1, 1],
        [1, 2, 1],
        [1, 1, 2],
        [3, 1, 1],
        [1, 3, 1],
        [1, 1, 3],
    ];
    let mut k = 0;
    while k < 12 {
        m[n] = extra[k];
        n += 1;
        k += 1;
    }
    m
};

/// The 32 monomials at `t` (unit-cube coordinates).
#[inline(always)]
pub(crate) fn monomials(t: [f64; 3]) -> [f64; N] {
    let pw = t.map(|x| [1.0, x, x * x, x * x * x]);
    let mut out = [0.0; N];
    for (o, e) in out.iter_mut().zip(MONOMIALS.iter()) {
        *o = pw[0][e[0] as usize] * pw[1][e[1] as usize] * pw[2][e[2] as usize];
    }
    out
}

/// Corner `k` (0..8) of the unit cube: bit 2 is x, bit 1 is y, bit 0 is z.
pub(crate) fn corner(k: usize) -> [usize; 3] {
    [(k >> 2) & 1, (k >> 1) & 1, k & 1]
}

/// The matrix taking corner data `[f, df/dx, df/dy, df/dz]` for corners 0..8 (in that order, 32
/// entries, derivatives in unit-cube coordinates) to the coefficients of [`monomials`].
pub(crate) fn inverse() -> Box<[[f64; N]; N]> {
    let mut a = Box::new([[0.0; 2 * N]; N]);
    for k in 0..8 {
        let t = corner(k).map(|x| x as f64);
        for (j, e) in MONOMIALS.iter().enumerate() {
            let v = |d: Option<usize>| {
                let mut prod = 1.0;
                for axis in 0..3 {
                    let p = e[axis] as i32;
                    let factor = if d == Some(axis) {
                        if p == 0 {
                            0.0
                        } else {
                            p as f64 * t[axis].powi(p - 1)
                        }
                    } else {
                        t[axis].powi(p)
                    };
                    prod *= factor;
                }
                prod
            };
            a[4 * k][j] = v(None);
            for d in 0..3 {
                a[4 * k + 1 + d][j] = v(Some(d));
            }
        }
    }
    for i in 0..N {
        a[i][N + i] = 1.0;
    }
    for col in 0..N {
        let pivot = (col..N).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs())).unwrap_or(col);
        a.swap(col, pivot);
        let d = a[col][col];
        assert!(d.abs() > 1e-9, "the Hermite element is unisolvent");
        for j in 0..2 * N {
            a[col][j] /= d;
        }
        for i in 0..N {
            if i != col {
                let f = a[i][col];
                if f != 0.0 {
                    for j in 0..2 * N {
                        a[i][j] -= f * a[col][j];
                    }
                }
            }
        }
    }
    let mut inv = Box::new([[0.0; N]; N]);
    for i in 0..N {
        inv[i].copy_from_slice(&a[i][N..]);
    }
    inv
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The element reproduces a cubic exactly from its corner values and derivatives.
    #[test]
    fn reproduces_cubics() {
        let f = |t: [f64; 3]| {
            let [x, y, z] = t;
            1.0 + 2.0 * x - y + 0.5 * z + x * y * z - 3.0 * x * x * y + z * z * z + 0.25 * y * y
        };
        let g = |t: [f64; 3]| {
            let [x, y, z] = t;
            [2.0 + y * z - 6.0 * x * y, -1.0 + x * z - 3.0 * x * x + 0.5 * y, 0.5 + x * y + 3.0 * z * z]
        };
        let inv = inverse();
        let mut dof = [0.0; N];
        for k in 0..8 {
            let t = corner(k).map(|x| x as f64);
            dof[4 * k] = f(t);
            dof[4 * k + 1..4 * k + 4].copy_from_slice(&g(t));
        }
        let coef: Vec<f64> = (0..N).map(|i| (0..N).map(|j| inv[i][j] * dof[j]).sum()).collect();
        for t in [[0.3, 0.7, 0.1], [0.5, 0.5, 0.5], [1.0, 0.0, 0.25], [0.9, 0.05, 0.8]] {
            let m = monomials(t);
            let got: f64 = m.iter().zip(&coef).map(|(a, b)| a * b).sum();
            assert!((got - f(t)).abs() < 1e-12, "{t:?}: {got} vs {}", f(t));
        }
    }
}
