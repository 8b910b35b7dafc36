//! The numerics at the bottom of the crate, which import nothing of it:
//! the one tolerance of the crate's comparisons ([`SMALL`]), the rules for
//! NaN arguments and bounds ([`nan0`], [`Clampf`]), roots and minima in one
//! variable ([`roots`]: the real roots of a quadratic, bisection, Brent's
//! root and minimisation), interpolation in one variable ([`interp`]) and the
//! least-squares fits ([`fit`]).

pub(crate) mod fit;
pub(crate) mod interp;
pub(crate) mod roots;

pub(crate) use interp::{interpolate_uniform, lerp, locate, walk_to};
pub(crate) use roots::{bisect, brent_min, largest_feasible, quadratic_roots, root_increasing};

/// The tolerance of the crate's comparisons of powers \[W\], speeds
/// \[rad/s\] and torques \[N·m\] that come out of maps and sums: an absolute
/// 1e-9, far below any physical resolution and far above the rounding of
/// the quantities' magnitudes (≤ 1e6).
pub(crate) const SMALL: f64 = 1e-9;

/// NaN counts as 0: the rule of the component modules for NaN arguments
/// (a defined result instead of a panic or a NaN that spreads).
#[inline]
pub(crate) fn nan0(x: f64) -> f64 {
    if x.is_nan() {
        0.0
    } else {
        x
    }
}

/// `clamp` that never panics: for ordered bounds it is `f64::clamp`; bounds
/// in the wrong order are swapped, and a NaN bound is ignored. Physics fed
/// nonsense (a parameter at 1e300, a NaN that slipped through) then gives a
/// defined value instead of a panic inside an FMU.
pub trait Clampf {
    fn clampf(self, lo: f64, hi: f64) -> f64;
}

impl Clampf for f64 {
    fn clampf(self, lo: f64, hi: f64) -> f64 {
        if lo <= hi {
            self.clamp(lo, hi)
        } else if lo > hi {
            self.clamp(hi, lo)
        } else {
            self.max(lo).min(hi)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Clampf;

    #[test]
    fn clampf_is_clamp_for_ordered_bounds_and_never_panics() {
        for x in [-5.0, 0.0, 0.5, 1.0, 7.0, f64::INFINITY] {
            assert_eq!(x.clampf(0.0, 1.0), x.clamp(0.0, 1.0));
        }
        assert!(f64::NAN.clampf(0.0, 1.0).is_nan());
        assert_eq!(5.0.clampf(1.0, 0.0), 1.0, "swapped bounds");
        assert_eq!(5.0.clampf(f64::NAN, 2.0), 2.0, "a NaN bound is ignored");
        assert_eq!(5.0.clampf(f64::NAN, f64::NAN), 5.0);
        assert_eq!((-5.0).clampf(0.0, f64::NAN), 0.0);
    }
}
