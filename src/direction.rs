//! Directions in 3D: what CAPEL's clustering and the scorer of its models share.

/// A 3D direction.
pub type V3 = [f64; 3];

/// The dot product.
pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The unit vector along `a`; none for a (near) zero vector.
pub fn normalise(a: V3) -> Option<V3> {
    let n = dot(a, a).sqrt();
    (n > 1e-12).then(|| [a[0] / n, a[1] / n, a[2] / n])
}

/// `sim_action(a, b) = max(0, a . b)` (paper Sec. VI).
pub fn sim_action(a: V3, b: V3) -> f64 {
    dot(a, b).max(0.0)
}

/// The index of the centroid of highest `sim_action` with `d`, the first on a tie (so
/// 0 when `d` points away from every centroid): the action an experience belongs to in
/// CAPEL's final models (`--final nearest`). 0 when there is no centroid.
pub fn nearest(centroids: &[V3], d: V3) -> usize {
    let mut best = (0, f64::NEG_INFINITY);
    for (c, &centroid) in centroids.iter().enumerate() {
        let s = sim_action(centroid, d);
        if s > best.1 {
            best = (c, s);
        }
    }
    best.0
}
