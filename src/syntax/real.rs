//! `Real`: a number as capel files print it.
//!
//! Every real in every file kind is printed rounded to [`DECIMALS`] decimal places
//! (tiny non-zero values in scientific notation), and two reals are equal when they
//! print the same. That makes parse(print(x)) == x hold for any value, learned or read.

use std::fmt;

/// Decimal places kept by the printer.
pub const DECIMALS: i32 = 4;

/// Values below this magnitude (and non-zero) print in scientific notation, so that
/// hyper-parameters such as `alpha = 1e-5` survive a round trip.
const SCIENTIFIC_BELOW: f64 = 1e-3;

/// A real read from or written to a file: printed at fixed precision, compared after
/// rounding to it, so a printed value reads back equal.
#[derive(Clone, Copy, Default)]
pub struct Real(pub f64);

impl Real {
    /// The value.
    pub fn get(self) -> f64 {
        self.0
    }

    /// The value the printer writes: rounded to [`DECIMALS`] places, or to four
    /// significant digits when it is tiny.
    pub fn quantized(self) -> f64 {
        let x = self.0;
        if !x.is_finite() {
            return x;
        }
        if x != 0.0 && x.abs() < SCIENTIFIC_BELOW {
            let text = format!("{x:.3e}");
            return text.parse().unwrap_or(x);
        }
        let scale = 10f64.powi(DECIMALS);
        let q = (x * scale).round() / scale;
        if q == 0.0 { 0.0 } else { q }
    }
}

impl From<f64> for Real {
    fn from(x: f64) -> Self {
        Real(x)
    }
}

impl PartialEq for Real {
    fn eq(&self, other: &Self) -> bool {
        self.quantized().to_bits() == other.quantized().to_bits()
    }
}

impl fmt::Debug for Real {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl fmt::Display for Real {
    /// `0.59`, `1.0`, `-0.4`, `412.0713`, `1e-5`: shortest text of the quantized value,
    /// with at least one decimal.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let q = self.quantized();
        if !q.is_finite() {
            return write!(f, "{q}");
        }
        if q != 0.0 && q.abs() < SCIENTIFIC_BELOW {
            return write!(f, "{q:e}");
        }
        let text = format!("{q}");
        if text.contains('.') || text.contains('e') {
            f.write_str(&text)
        } else {
            write!(f, "{text}.0")
        }
    }
}

/// Rounds probabilities to the printed precision so that the printed values still sum to
/// exactly one (largest-remainder rounding). Producers of models call this before
/// building the AST; `ps` must be non-negative and sum to about one.
pub fn round_distribution(ps: &[f64]) -> Vec<f64> {
    let scale = 10f64.powi(DECIMALS);
    let total_units = scale as i64;
    let sum: f64 = ps.iter().sum();
    if ps.is_empty() || sum <= 0.0 {
        return ps.to_vec();
    }
    let scaled: Vec<f64> = ps.iter().map(|p| p / sum * scale).collect();
    let mut units: Vec<i64> = scaled.iter().map(|x| x.floor() as i64).collect();
    let mut missing = total_units - units.iter().sum::<i64>();
    let mut order: Vec<usize> = (0..ps.len()).collect();
    // Largest remainder first; ties by index keep the result deterministic.
    order.sort_by(|&a, &b| {
        let ra = scaled[a] - scaled[a].floor();
        let rb = scaled[b] - scaled[b].floor();
        rb.total_cmp(&ra).then(a.cmp(&b))
    });
    for &i in order.iter().cycle() {
        if missing <= 0 {
            break;
        }
        units[i] += 1;
        missing -= 1;
    }
    units.iter().map(|&u| u as f64 / scale).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prints_shortest_with_one_decimal() {
        assert_eq!(Real(0.59).to_string(), "0.59");
        assert_eq!(Real(1.0).to_string(), "1.0");
        assert_eq!(Real(-0.4).to_string(), "-0.4");
        assert_eq!(Real(412.071_349).to_string(), "412.0713");
        assert_eq!(Real(1e-5).to_string(), "1e-5");
        assert_eq!(Real(-0.0).to_string(), "0.0");
    }

    #[test]
    fn equality_is_printed_equality() {
        assert_eq!(Real(0.123_41), Real(0.123_44));
        assert_ne!(Real(0.1234), Real(0.1235));
        let x = Real(0.000_123_456);
        let back: f64 = x.to_string().parse().unwrap();
        assert_eq!(Real(back), x);
    }

    #[test]
    fn rounded_distribution_sums_to_one() {
        let ps = round_distribution(&[1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0]);
        let units: i64 = ps.iter().map(|p| (p * 1e4).round() as i64).sum();
        assert_eq!(units, 10_000);
        assert_eq!(ps, vec![0.3334, 0.3333, 0.3333]);
    }
}
