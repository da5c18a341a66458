//! Statistics shared by every job: mean and standard error, median, quartiles.

/// Mean and standard error of the mean (`NaN` SE below two values).
pub fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let mean = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (mean, f64::NAN);
    }
    let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

/// The median (mean of the two middle values for an even count; NaN when empty).
pub fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The `p`-quantile of sorted values by linear interpolation between order statistics
/// (Hyndman and Fan's type 7, R's and numpy's default); `None` when empty.
pub fn quantile_sorted(sorted: &[f64], p: f64) -> Option<f64> {
    let last = sorted.len().checked_sub(1)?;
    let h = p.clamp(0.0, 1.0) * last as f64;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    let (a, b) = (sorted[lo.min(last)], sorted[hi.min(last)]);
    Some(a + (h - lo as f64) * (b - a))
}

/// First quartile, median and third quartile ([`quantile_sorted`]); `None` when empty.
pub fn quartiles(mut v: Vec<f64>) -> Option<(f64, f64, f64)> {
    v.sort_by(f64::total_cmp);
    Some((quantile_sorted(&v, 0.25)?, quantile_sorted(&v, 0.5)?, quantile_sorted(&v, 0.75)?))
}

/// `v` with `digits` decimals, or `undefined` when it is not a finite number (an SE of one
/// value, a share that does not apply): no output prints NaN or infinity.
pub fn fixed_or(v: f64, digits: usize, undefined: &str) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        undefined.to_string()
    }
}

/// [`fixed_or`] for CSV: an undefined value is an empty field.
pub fn fixed(v: f64, digits: usize) -> String {
    fixed_or(v, digits, "")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quartiles_interpolate_as_numpy_does() {
        // numpy.percentile([1, 2, 3, 4], [25, 50, 75]) = [1.75, 2.5, 3.25].
        assert_eq!(quartiles(vec![4.0, 1.0, 3.0, 2.0]), Some((1.75, 2.5, 3.25)));
        assert_eq!(quartiles(vec![7.0]), Some((7.0, 7.0, 7.0)));
        assert_eq!(quartiles(vec![]), None);
    }

    #[test]
    fn undefined_numbers_are_not_printed() {
        assert_eq!(fixed(f64::NAN, 3), "");
        assert_eq!(fixed(f64::INFINITY, 1), "");
        assert_eq!(fixed_or(f64::NAN, 1, "-"), "-");
        assert_eq!(fixed(1.23456, 3), "1.235");
    }
}
