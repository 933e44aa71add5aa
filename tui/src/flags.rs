//! Checked conversions of numeric command-line flags: a flag's value is the user's, so an
//! infinite, negative or overflowing number is an error that names the flag (exit 2), never
//! a panic inside `Duration`.

use std::time::Duration;

/// The longest span any duration flag accepts: 100 years of simulated time.
pub const MAX_SECONDS: f64 = 100.0 * 365.25 * 24.0 * 3600.0;

/// `s` seconds as a duration, for the flag `flag`: finite, ≥ 0 and at most [`MAX_SECONDS`].
pub fn seconds(flag: &str, s: f64) -> miette::Result<Duration> {
    if !(s.is_finite() && s >= 0.0) {
        return Err(miette::miette!(
            help = format!("write e.g. `{flag} 30`"),
            "{flag} must be a non-negative number of seconds, not {s}"
        ));
    }
    if s > MAX_SECONDS {
        return Err(miette::miette!(
            help = format!("{flag} takes at most {MAX_SECONDS:.0} s (100 years)"),
            "{flag} {s} is too large"
        ));
    }
    Duration::try_from_secs_f64(s).map_err(|e| miette::miette!("{flag} {s}: {e}"))
}

/// `s` seconds as a positive duration (a tick period, say): as [`seconds`], and not zero.
pub fn positive_seconds(flag: &str, s: f64, unit_scale: f64) -> miette::Result<Duration> {
    let d = seconds(flag, s * unit_scale)?;
    if d.is_zero() {
        return Err(miette::miette!(
            help = format!("write e.g. `{flag} 20`"),
            "{flag} must be positive, not {s}"
        ));
    }
    Ok(d)
}

/// A rate in Hz for the flag `flag`: finite, > 0 and at most 1 MHz.
pub fn rate_hz(flag: &str, hz: f64) -> miette::Result<f64> {
    if hz.is_finite() && hz > 0.0 && hz <= 1e6 {
        Ok(hz)
    } else {
        Err(miette::miette!(
            help = format!("write e.g. `{flag} 10`"),
            "{flag} must be a rate above 0 and at most 1e6 Hz, not {hz}"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_negative_and_non_finite_seconds_are_errors_not_panics() {
        for s in [1e20, 1e300, f64::INFINITY, f64::NAN, -1.0, -0.0001] {
            assert!(seconds("--seconds", s).is_err(), "{s}");
        }
        assert_eq!(
            seconds("--seconds", 1.5).ok(),
            Some(Duration::from_millis(1500))
        );
        assert!(positive_seconds("--tick-ms", 1e300, 1e-3).is_err());
        assert!(positive_seconds("--tick-ms", 0.0, 1e-3).is_err());
        assert_eq!(
            positive_seconds("--tick-ms", 20.0, 1e-3).ok(),
            Some(Duration::from_millis(20))
        );
        for hz in [0.0, -1.0, f64::NAN, 1e300] {
            assert!(rate_hz("--perception-hz", hz).is_err(), "{hz}");
        }
    }
}
