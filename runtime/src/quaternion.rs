//! Unit quaternions `[w, x, y, z]` as a ball or free joint's coordinates: the solvers
//! keep them unit length by normalising after each accepted step (the kinematic
//! equations keep `|q|` constant, a step keeps it only to its truncation error).

/// Scales `q` (four entries) to unit length; a zero quaternion is left as it is (the
/// run then fails on its non-finite rotation, naming the state).
pub fn normalize_quaternion(q: &mut [f64]) {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    if n > 0.0 && n.is_finite() {
        for v in q.iter_mut().take(4) {
            *v /= n;
        }
    }
}

/// `|q| - 1`, the drift a step left.
pub fn norm_error(q: &[f64]) -> f64 {
    (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt() - 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalises_and_keeps_direction() {
        let mut q = [2.0, 0.0, -2.0, 1.0];
        normalize_quaternion(&mut q);
        assert!(norm_error(&q).abs() < 1e-15);
        assert!((q[0] / q[2] + 1.0).abs() < 1e-15 && (q[3] - 1.0 / 3.0).abs() < 1e-15);
        let mut z = [0.0; 4];
        normalize_quaternion(&mut z);
        assert_eq!(z, [0.0; 4]);
    }
}
