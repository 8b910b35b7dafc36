//! The least tilted value `y_k − σ·x_k` of a fixed point set over any range
//! of its indices, for any slope `σ`: the lower convex hull of the points
//! of every node of a segment tree over the indices (derived once), each
//! searched for `σ` in `O(log n)`, so a range in `O(log² n)`
//! (the S-HEV's e-line powers, `Controller::series_powers`).

/// Lower convex hulls of the points `(x_k, y_k)` (`x` strictly increasing)
/// over the nodes of a segment tree of their indices.
#[derive(Clone, Debug)]
pub(crate) struct RangeHulls {
    x: Vec<f64>,
    y: Vec<f64>,
    /// The largest `|x_k|` and `|y_k|`.
    x_max: f64,
    y_max: f64,
    /// Leaves of the tree (a power of two, at least the points).
    size: usize,
    /// Node `i`'s hull is `verts[start[i]..start[i + 1]]` (point indices,
    /// `x` increasing); node 1 is the root, node `size + k` leaf `k`.
    start: Vec<u32>,
    verts: Vec<u32>,
}

impl RangeHulls {
    /// The hulls of the points `(x_k, y_k)`; `x` strictly increasing and of
    /// the length of `y`.
    pub(crate) fn new(x: Vec<f64>, y: Vec<f64>) -> RangeHulls {
        assert_eq!(x.len(), y.len());
        let n = x.len();
        let size = n.next_power_of_two().max(1);
        let mut start = Vec::with_capacity(2 * size + 1);
        let mut verts: Vec<u32> = Vec::new();
        start.push(0); // node 0: unused
        start.push(0);
        for node in 1..2 * size {
            // The node's leaves [lo, hi): node at depth d covers size >> d.
            let depth = usize::BITS - 1 - node.leading_zeros();
            let width = size >> depth;
            let lo = (node - (1 << depth)) * width;
            let hi = (lo + width).min(n);
            let first = verts.len();
            for k in lo..hi.max(lo) {
                // Monotone chain: drop the last vertex while it is not
                // strictly below the chord from the one before to k.
                while verts.len() >= first + 2 {
                    let (a, b) = (
                        verts[verts.len() - 2] as usize,
                        verts[verts.len() - 1] as usize,
                    );
                    let cross = (x[b] - x[a]) * (y[k] - y[a]) - (y[b] - y[a]) * (x[k] - x[a]);
                    if cross <= 0.0 {
                        verts.pop();
                    } else {
                        break;
                    }
                }
                verts.push(k as u32);
            }
            start.push(verts.len() as u32);
        }
        let abs_max = |v: &[f64]| v.iter().fold(0.0, |m: f64, a| m.max(a.abs()));
        RangeHulls {
            x_max: abs_max(&x),
            y_max: abs_max(&y),
            x,
            y,
            size,
            start,
            verts,
        }
    }

    /// The largest `|x_k|`.
    pub(crate) fn x_max(&self) -> f64 {
        self.x_max
    }

    /// A bound on the magnitudes of the terms of `y_k − σ·x_k`:
    /// `max |y| + |σ|·max |x|`.
    pub(crate) fn scale(&self, sigma: f64) -> f64 {
        self.y_max + sigma.abs() * self.x_max
    }

    /// The number of points.
    pub(crate) fn len(&self) -> usize {
        self.x.len()
    }

    /// `y_k − σ·x_k` of point `k`.
    #[inline]
    pub(crate) fn tilted(&self, k: usize, sigma: f64) -> f64 {
        self.y[k] - sigma * self.x[k]
    }

    /// The least `y_k − σ·x_k` over the node's hull and its point index.
    #[inline]
    fn node_min(&self, node: usize, sigma: f64) -> (f64, usize) {
        let h = &self.verts[self.start[node] as usize..self.start[node + 1] as usize];
        // Convex along the hull: bisect for the first vertex not above its
        // successor.
        let (mut lo, mut hi) = (0, h.len() - 1);
        while lo < hi {
            let mid = (lo + hi) / 2;
            if self.tilted(h[mid + 1] as usize, sigma) < self.tilted(h[mid] as usize, sigma) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        let k = h[lo] as usize;
        (self.tilted(k, sigma), k)
    }

    /// The least `y_k − σ·x_k` over `k ∈ [a, b]` and a `k` that holds it (up
    /// to rounding: within a few ulps of the magnitudes of `y` and `σ·x`);
    /// `(∞, a)` for an empty range (`a > b`).
    pub(crate) fn min(&self, a: usize, b: usize, sigma: f64) -> (f64, usize) {
        let mut best = (f64::INFINITY, a);
        if a > b || b >= self.x.len() {
            return best;
        }
        let (mut l, mut r) = (a + self.size, b + 1 + self.size);
        while l < r {
            if l & 1 == 1 {
                let m = self.node_min(l, sigma);
                if m.0 < best.0 {
                    best = m;
                }
                l += 1;
            }
            if r & 1 == 1 {
                r -= 1;
                let m = self.node_min(r, sigma);
                if m.0 < best.0 {
                    best = m;
                }
            }
            l >>= 1;
            r >>= 1;
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::RangeHulls;
    use crate::testing::Rng;

    /// The least tilted value of every range is the dense scan's (random
    /// points, collinear runs and repeated values among them).
    #[test]
    fn range_minima_are_the_dense_scans() {
        let mut rng = Rng(7);
        for n in [1usize, 2, 3, 5, 17, 64, 100, 1001] {
            let x: Vec<f64> = (0..n).map(|k| k as f64 * 50.0).collect();
            let y: Vec<f64> = (0..n)
                .map(|k| match k % 7 {
                    0 | 1 => 2.0 + 1e-4 * k as f64,
                    2 => 3.0,
                    _ => rng.range(0.0, 5.0) + 1e-9 * (k as f64).powi(2),
                })
                .collect();
            let h = RangeHulls::new(x.clone(), y.clone());
            for _ in 0..300 {
                let a = (rng.next() * n as f64) as usize % n;
                let b = a + (rng.next() * (n - a) as f64) as usize % (n - a);
                let sigma = rng.range(-1e-3, 1e-3);
                let dense = (a..=b)
                    .map(|k| y[k] - sigma * x[k])
                    .fold(f64::INFINITY, f64::min);
                let (m, k) = h.min(a, b, sigma);
                assert!((a..=b).contains(&k));
                assert_eq!(m, y[k] - sigma * x[k]);
                assert!(
                    (m - dense).abs() <= 1e-12 * (1.0 + dense.abs()),
                    "{m} {dense}"
                );
            }
            assert_eq!(h.min(3, 2, 0.0).0, f64::INFINITY);
        }
    }
}
