//! The coordinates' ranges over which a muscle's length holds (`valid: [range(q, from,
//! to), ..]` in `linkage!`): a length fitted as a regression of the joint angles is
//! data only over the ranges it was fitted on, so a run that leaves one stops with an
//! error naming the muscle and the coordinate (the driver adds the time and state),
//! rather than extrapolating the polynomial silently.

use crate::ModelError;

/// A coordinate's range `from <= q <= to` over which a muscle's length holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValidRange {
    pub muscle: &'static str,
    pub coordinate: &'static str,
    /// the coordinate's index in `q`
    pub index: usize,
    pub from: f64,
    pub to: f64,
}

impl ValidRange {
    pub fn contains(&self, q: f64) -> bool {
        (self.from..=self.to).contains(&q)
    }
}

/// The first range the coordinates `q` leave, as an error.
pub fn check(ranges: &[ValidRange], q: &[f64]) -> Result<(), ModelError> {
    match ranges.iter().find(|r| !r.contains(q[r.index])) {
        None => Ok(()),
        Some(r) => Err(ModelError::OutsideValidRange {
            muscle: r.muscle,
            coordinate: r.coordinate,
            value: q[r.index],
            from: r.from,
            to: r.to,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_coordinate_outside_its_range_names_the_muscle() {
        let r = [ValidRange {
            muscle: "gastroc",
            coordinate: "knee",
            index: 1,
            from: -2.0,
            to: 0.0,
        }];
        assert!(check(&r, &[5.0, -1.0]).is_ok());
        assert!(check(&r, &[5.0, 0.0]).is_ok());
        let e = check(&r, &[0.0, 0.1]).unwrap_err().to_string();
        assert!(
            e.contains("gastroc") && e.contains("knee") && e.contains("0.1"),
            "{e}"
        );
        assert!(check(&r, &[0.0, f64::NAN]).is_err());
    }
}
