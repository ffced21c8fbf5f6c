//! Numbers as people read them in messages and tables: the shortest decimal that reads
//! back as the same double, in scientific form where the plain one would run to many
//! digits (`1e300`, not three hundred of them; `1.5e-9`, not `0.0000000015`).

/// `v` in the shortest round-trip form: plain between 1e-5 and 1e16 (and 0), else `{:e}`.
pub fn number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-5..1e16).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::number;

    #[test]
    fn plain_in_the_middle_scientific_at_the_ends_and_always_round_trip() {
        assert_eq!(number(2.0), "2");
        assert_eq!(number(0.002), "0.002");
        assert_eq!(number(1e300), "1e300");
        assert_eq!(number(-1.5e-9), "-1.5e-9");
        assert_eq!(number(f64::INFINITY), "inf");
        for v in [
            1e300,
            1.2345678901234567e-200,
            0.1 + 0.2,
            123456789.0,
            1e16,
            9.99e-6,
        ] {
            assert_eq!(number(v).parse::<f64>().unwrap(), v);
            assert!(number(v).len() <= 24, "{}", number(v));
        }
    }
}

/// `v` to `digits` significant digits, as [`number`] prints it (for sizes and
/// estimates, where all seventeen digits would be noise).
pub fn rounded(v: f64, digits: usize) -> String {
    let r: f64 = format!("{v:.*e}", digits.saturating_sub(1))
        .parse()
        .unwrap_or(v);
    number(r)
}
