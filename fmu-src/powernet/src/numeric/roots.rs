//! Roots and minima in one variable: the real roots of a quadratic, the
//! bisection of a sign change (and of the end of a feasible interval),
//! Brent's root of an increasing function and Brent's minimisation.

/// Real roots of `a x² + b x + c = 0` (a linear or constant equation when
/// `a` is negligible).
pub(crate) fn quadratic_roots(a: f64, b: f64, c: f64) -> [Option<f64>; 2] {
    let scale = b.abs().max(c.abs()).max(1e-300);
    if a.abs() <= 1e-14 * scale {
        if b.abs() > 0.0 {
            return [Some(-c / b), None];
        }
        return [None, None];
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return [None, None];
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q == 0.0 {
        return [Some(0.0), None];
    }
    [Some(q / a), Some(c / q)]
}

/// Bisection of a sign change of `g` in `[a, b]`, where `neg_a` tells
/// whether `g(a) < 0` (and `g(b) < 0` is the other way): the bracket is
/// halved, the end where `g < 0` is as at `a` moving to the midpoint, until
/// it is at most `rel_tol·b` wide. Returns the final bracket `(a, b)`.
pub(crate) fn bisect(
    mut g: impl FnMut(f64) -> f64,
    (mut a, mut b): (f64, f64),
    neg_a: bool,
    rel_tol: f64,
) -> (f64, f64) {
    while b - a > rel_tol * b {
        let m = 0.5 * (a + b);
        if (g(m) < 0.0) == neg_a {
            a = m;
        } else {
            b = m;
        }
    }
    (a, b)
}

/// The largest `x` in `[lo, hi]` with `g(x) ≤ 0` for increasing `g`
/// (`lo` when none), by bisection.
pub(crate) fn largest_feasible(lo: f64, hi: f64, g: impl Fn(f64) -> f64) -> f64 {
    if g(hi) <= 0.0 {
        return hi;
    }
    if g(lo) > 0.0 {
        return lo;
    }
    let (mut a, mut b) = (lo, hi);
    for _ in 0..80 {
        let m = 0.5 * (a + b);
        if g(m) <= 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    a
}

/// [`largest_feasible`] by Brent's method (Brent 1973, ch. 4: inverse
/// quadratic interpolation and secants where `g` is smooth, bisection where
/// they do not gain): the largest `x` found in `[lo, hi]` with `g(x) ≤ 0`
/// for increasing `g`, the end of a bracket of the sign change a few
/// rounding units of `x` wide; `lo` when `g(lo) > 0`, `hi` when
/// `g(hi) ≤ 0`. It takes the ends' values `g_lo = g(lo)`, `g_hi = g(hi)`
/// known. A smooth `g` needs some 5 to 10 evaluations where the bisection
/// takes 80.
pub(crate) fn root_increasing(
    (lo, g_lo): (f64, f64),
    (hi, g_hi): (f64, f64),
    mut g: impl FnMut(f64) -> f64,
) -> f64 {
    if g_hi <= 0.0 {
        return hi;
    }
    if g_lo > 0.0 {
        return lo;
    }
    let (mut a, mut fa, mut b, mut fb) = (lo, g_lo, hi, g_hi);
    let (mut c, mut fc) = (a, fa);
    let (mut d, mut e) = (b - a, b - a);
    // At a root at 0, the bisection's resolution (2⁻⁸⁰ of the bracket).
    let t = 1e-24 * (hi - lo);
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            (c, fc) = (a, fa);
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            (a, fa) = (b, fb);
            (b, fb) = (c, fc);
            (c, fc) = (a, fa);
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + t;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 || !fb.is_finite() {
            break;
        }
        if e.abs() < tol || fa.abs() <= fb.abs() {
            d = m;
            e = m;
        } else {
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * m * s, 1.0 - s)
            } else {
                let (q, r) = (fa / fc, fb / fc);
                (
                    s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < 3.0 * m * q - (tol * q).abs() && p < (0.5 * e * q).abs() {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        }
        (a, fa) = (b, fb);
        b += if d.abs() > tol {
            d
        } else if m > 0.0 {
            tol
        } else {
            -tol
        };
        fb = g(b);
    }
    // b and c bracket the sign change: the end where g ≤ 0.
    if fb <= 0.0 {
        b
    } else {
        c
    }
}

/// Brent's minimisation of `f` over `[a, b]` from `x` (with `fx = f(x)`
/// no worse than at `a` and `b`): parabolic steps through the three best
/// points where `f` is smooth, golden sections elsewhere (Brent 1973,
/// ch. 5), until the bracket is about `tol` wide. Returns the best point
/// and its value.
pub(crate) fn brent_min(
    mut f: impl FnMut(f64) -> f64,
    (mut a, mut b): (f64, f64),
    (x, fx): (f64, f64),
    tol: f64,
) -> (f64, f64) {
    const C: f64 = 0.381_966_011_250_105_1; // 2 − φ
    let tol1 = 0.25 * tol;
    let tol2 = 2.0 * tol1;
    let (mut x, mut w, mut v) = (x, x, x);
    let (mut fx, mut fw, mut fv) = (fx, fx, fx);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    for _ in 0..200 {
        let xm = 0.5 * (a + b);
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut parabolic = false;
        if e.abs() > tol1 && fx.is_finite() && fw.is_finite() && fv.is_finite() {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let e_old = e;
            e = d;
            if p.abs() < (0.5 * q * e_old).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                parabolic = d.is_finite();
            }
        }
        if !parabolic {
            e = if x >= xm { a - x } else { b - x };
            d = C * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = f(u);
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, fx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bisection_brackets_the_sign_change() {
        // x² − 2 from below and from above its root √2.
        for (g, neg_a) in [
            (&(|x: f64| x * x - 2.0) as &dyn Fn(f64) -> f64, true),
            (&|x: f64| 2.0 - x * x, false),
        ] {
            let (a, b) = bisect(g, (1.0, 2.0), neg_a, 1e-12);
            assert!(a <= std::f64::consts::SQRT_2 && std::f64::consts::SQRT_2 <= b);
            assert!(b - a <= 1e-12 * b && (g(a) < 0.0) == neg_a);
        }
    }

    #[test]
    fn brents_root_meets_the_bisection_in_few_evaluations() {
        // Smooth ones in a dozen evaluations, a jump in the bisection's.
        for (g, lo, hi, most) in [
            (
                &(|x: f64| x * x * x - 2.0) as &dyn Fn(f64) -> f64,
                0.0,
                3.0,
                12,
            ),
            (&|x: f64| (x - 0.3).exp() - 1.0, -5.0, 40.0, 20),
            (&|x: f64| x, -1.0, 1.0, 2),
            (&|x: f64| x.signum() + 1e-3 * x, -1.0, 1.0, 100),
        ] {
            let mut n = 0;
            let x = root_increasing((lo, g(lo)), (hi, g(hi)), |x| {
                n += 1;
                g(x)
            });
            let want = largest_feasible(lo, hi, g);
            assert!(
                (x - want).abs() <= 1e-15 * (1.0 + want.abs()),
                "{x} vs {want}"
            );
            assert!(g(x) <= 0.0, "{x} is not feasible");
            assert!(n <= most, "{n} evaluations");
        }
        // Ends: the bracket's ends when no sign change lies inside.
        assert_eq!(root_increasing((1.0, 1.0), (2.0, 2.0), |x| x), 1.0);
        assert_eq!(root_increasing((1.0, -2.0), (2.0, -1.0), |x| x), 2.0);
    }
}
