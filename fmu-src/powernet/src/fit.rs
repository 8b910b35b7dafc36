//! Least-squares fits shared by the reduced models: the alternator's
//! quadratic (6.17) and the e-horizon's fuel curves (5.6).

/// The least-squares quadratic `y ≈ c₂x² + c₁x + c₀` through `points`
/// (normal equations, Cramer's rule): `[c₂, c₁, c₀]`, or `None` when the
/// points do not determine one (fewer than three distinct `x`). Scale `x`
/// to order one for a well-conditioned system. No allocation.
pub fn quadratic(points: impl IntoIterator<Item = (f64, f64)>) -> Option<[f64; 3]> {
    let mut s = [0.0; 5]; // Σ x^k
    let mut r = [0.0; 3]; // Σ x^k y
    for (x, y) in points {
        let mut xk = 1.0;
        for (k, sk) in s.iter_mut().enumerate() {
            *sk += xk;
            if k < 3 {
                r[k] += xk * y;
            }
            xk *= x;
        }
    }
    // [[s4 s3 s2], [s3 s2 s1], [s2 s1 s0]]·[c2 c1 c0] = [r2 r1 r0].
    let m = [[s[4], s[3], s[2]], [s[3], s[2], s[1]], [s[2], s[1], s[0]]];
    let rhs = [r[2], r[1], r[0]];
    let det3 = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det3(&m);
    if !d.is_finite() || d.abs() <= 1e-12 * s[0].powi(3).max(f64::MIN_POSITIVE) {
        return None;
    }
    let mut c = [0.0; 3];
    for (col, out) in c.iter_mut().enumerate() {
        let mut mc = m;
        for row in 0..3 {
            mc[row][col] = rhs[row];
        }
        *out = det3(&mc) / d;
    }
    Some(c)
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_quadratic_is_recovered_and_two_points_are_not_enough() {
        let pts = (0..11).map(|k| {
            let x = k as f64 / 10.0;
            (x, 3.0 * x * x - 2.0 * x + 0.5)
        });
        let c = super::quadratic(pts).unwrap();
        for (a, b) in c.iter().zip([3.0, -2.0, 0.5]) {
            assert!((a - b).abs() < 1e-12, "{c:?}");
        }
        assert!(super::quadratic([(0.0, 1.0), (1.0, 2.0), (1.0, 3.0)]).is_none());
    }
}
