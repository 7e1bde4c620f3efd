//! Range checks for parameter sections. Each parameter struct validates itself
//! beside its definition (`validate(&self) -> Result<(), ParamError>`) with keys
//! relative to its own section; the scenario prefixes the section and names the
//! file. Pure: no I/O, no knowledge of where the parameters came from.

/// A parameter outside its range: its key and what was expected, with the value found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("key '{key}': {expected}")]
pub struct ParamError {
    /// Dotted key, relative to the section that checked it until [`ParamError::within`].
    pub key: String,
    /// What was expected, with the value found.
    pub expected: String,
}

impl ParamError {
    /// `key` was not what was `expected`.
    pub fn new(key: impl Into<String>, expected: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            expected: expected.into(),
        }
    }

    /// The same error with its key inside table `section` (`section.key`).
    pub fn within(self, section: &str) -> Self {
        Self {
            key: format!("{section}.{}", self.key),
            ..self
        }
    }
}

/// `lo ≤ v ≤ hi` (finite).
pub fn in_range(key: &str, v: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    check(key, v, lo, hi, false)
}

/// `lo < v ≤ hi` (finite).
pub fn in_range_above(key: &str, v: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    check(key, v, lo, hi, true)
}

/// `0 < v` (finite).
pub fn positive(key: &str, v: f64) -> Result<(), ParamError> {
    check(key, v, 0.0, f64::MAX, true)
}

fn check(key: &str, v: f64, lo: f64, hi: f64, open_lo: bool) -> Result<(), ParamError> {
    let ok = v.is_finite() && (if open_lo { v > lo } else { v >= lo }) && v <= hi;
    if ok {
        Ok(())
    } else {
        let bracket = if open_lo { "(" } else { "[" };
        let got = number(v);
        let expected = if hi == f64::MAX {
            let relation = if open_lo { "above" } else { "at least" };
            format!("expected a number {relation} {}, got {got}", number(lo))
        } else {
            format!(
                "expected a value in {bracket}{}, {}], got {got}",
                number(lo),
                number(hi)
            )
        };
        Err(ParamError::new(key, expected))
    }
}

/// `v` as a user reads it in an error: plain for ordinary magnitudes
/// (`0.25`, `120`), in scientific notation for very large or very small ones
/// (`1e300`, `1e-9`), so that a message stays one short line.
pub fn number(v: f64) -> String {
    let magnitude = v.abs();
    if v.is_finite() && v != 0.0 && !(1e-4..1e6).contains(&magnitude) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_refuse_what_is_outside_and_what_is_not_a_number() {
        assert!(in_range("k", 0.0, 0.0, 1.0).is_ok());
        assert!(in_range_above("k", 0.0, 0.0, 1.0).is_err());
        for bad in [f64::NAN, f64::INFINITY, -1.0, 2.0] {
            let e = in_range("k", bad, 0.0, 1.0).expect_err("refused");
            assert_eq!(e.key, "k");
            assert!(e.expected.contains("[0, 1]"), "{e}");
        }
        assert!(positive("k", 1e-9).is_ok() && positive("k", 0.0).is_err());
        let e = positive("k", -2.0).expect_err("refused");
        assert_eq!(e.expected, "expected a number above 0, got -2");
        let e = in_range("k", 1e300, 0.0, 86400.0).expect_err("refused");
        assert_eq!(e.expected, "expected a value in [0, 86400], got 1e300");
        assert_eq!(number(1e-9), "1e-9");
        assert_eq!(number(0.25), "0.25");
        assert_eq!(
            ParamError::new("gap_m", "x").within("traffic").to_string(),
            "key 'traffic.gap_m': x"
        );
    }
}
