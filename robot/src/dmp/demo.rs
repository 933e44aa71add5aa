//! One demonstration: TCP poses over time, read from `t,x,y,z,qw,qx,qy,qz` CSV.

use std::fmt;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// The columns a demonstration (and a rollout) CSV starts with: time (s), TCP position
/// (m, base frame), TCP orientation as a unit quaternion (w first). Extra numeric columns
/// after these are allowed and ignored.
pub const DEMO_CSV_HEADER: [&str; 8] = ["t", "x", "y", "z", "qw", "qx", "qy", "qz"];

/// How far from 1 a quaternion's norm may be before it is rejected rather than
/// normalised (a hand-typed 0.7071 for √½ is within it; a mixed-up column is not).
pub const UNIT_NORM_TOLERANCE: f64 = 1e-3;

/// A demonstrated TCP trajectory: strictly increasing times (relative to the first
/// sample, which is at 0), positions and unit quaternions, at least two samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Demonstration {
    times: Vec<f64>,
    positions: Vec<Vector3<f64>>,
    orientations: Vec<UnitQuaternion<f64>>,
}

/// What is wrong with a demonstration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DemoErrorKind {
    /// The text has no header line.
    #[error(
        "the file is empty; expected the header `t,x,y,z,qw,qx,qy,qz` and at least two samples"
    )]
    Empty,
    /// The header does not start with the expected columns.
    #[error(
        "expected the header `t,x,y,z,qw,qx,qy,qz` (extra columns allowed after it), found `{found}`"
    )]
    Header {
        /// The header line as found.
        found: String,
    },
    /// A row has too few fields.
    #[error(
        "expected {expected} comma-separated numbers (t,x,y,z,qw,qx,qy,qz…), found {found} fields"
    )]
    FieldCount {
        /// Fields the header announced.
        expected: usize,
        /// Fields in the row.
        found: usize,
    },
    /// A field is not a finite number.
    #[error("column `{column}`: expected a finite number, found `{found}`")]
    Number {
        /// The column's name from the header.
        column: String,
        /// The field as found.
        found: String,
    },
    /// Times do not increase strictly.
    #[error("time {time} s does not increase (the previous sample is at {previous} s)")]
    Time {
        /// This sample's time.
        time: f64,
        /// The previous sample's time.
        previous: f64,
    },
    /// A quaternion is far from unit norm.
    #[error(
        "the quaternion (qw,qx,qy,qz) has norm {norm}; expected a unit quaternion (within {UNIT_NORM_TOLERANCE})"
    )]
    Quaternion {
        /// Its norm.
        norm: f64,
    },
    /// Fewer than two samples.
    #[error("expected at least 2 samples, found {found}")]
    TooFewSamples {
        /// Samples found.
        found: usize,
    },
    /// Columns of different lengths were given to [`Demonstration::new`].
    #[error(
        "{times} times, {positions} positions and {orientations} orientations: expected one of each per sample"
    )]
    LengthMismatch {
        /// Number of times.
        times: usize,
        /// Number of positions.
        positions: usize,
        /// Number of orientations.
        orientations: usize,
    },
}

/// A [`DemoErrorKind`] with the 1-based line of the CSV it was found on, if any.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoError {
    /// The 1-based line in the CSV text, `None` for errors of the whole file.
    pub line: Option<usize>,
    /// What is wrong.
    pub kind: DemoErrorKind,
}

impl fmt::Display for DemoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line}: {}", self.kind),
            None => write!(f, "{}", self.kind),
        }
    }
}

impl std::error::Error for DemoError {}

impl DemoError {
    fn at(line: usize, kind: DemoErrorKind) -> Self {
        Self {
            line: Some(line),
            kind,
        }
    }
}

/// A unit quaternion from (w, x, y, z), normalised if its norm is within
/// [`UNIT_NORM_TOLERANCE`] of 1.
pub fn unit_quaternion_wxyz(
    w: f64,
    x: f64,
    y: f64,
    z: f64,
) -> Result<UnitQuaternion<f64>, DemoErrorKind> {
    let q = Quaternion::new(w, x, y, z);
    let norm = q.norm();
    if !norm.is_finite() || (norm - 1.0).abs() > UNIT_NORM_TOLERANCE {
        return Err(DemoErrorKind::Quaternion { norm });
    }
    Ok(UnitQuaternion::new_normalize(q))
}

impl Demonstration {
    /// A demonstration from its columns. Times must increase strictly; they are stored
    /// relative to the first.
    pub fn new(
        times: Vec<f64>,
        positions: Vec<Vector3<f64>>,
        orientations: Vec<UnitQuaternion<f64>>,
    ) -> Result<Self, DemoError> {
        let whole = |kind| DemoError { line: None, kind };
        if times.len() != positions.len() || times.len() != orientations.len() {
            return Err(whole(DemoErrorKind::LengthMismatch {
                times: times.len(),
                positions: positions.len(),
                orientations: orientations.len(),
            }));
        }
        if times.len() < 2 {
            return Err(whole(DemoErrorKind::TooFewSamples { found: times.len() }));
        }
        if let Some(&time) = times.iter().find(|t| !t.is_finite()) {
            return Err(whole(DemoErrorKind::Number {
                column: "t".to_owned(),
                found: time.to_string(),
            }));
        }
        if let Some(position) = positions.iter().find(|p| !p.iter().all(|v| v.is_finite())) {
            return Err(whole(DemoErrorKind::Number {
                column: "x,y,z".to_owned(),
                found: format!("{position:?}"),
            }));
        }
        for pair in times.windows(2) {
            if pair[1] <= pair[0] {
                return Err(whole(DemoErrorKind::Time {
                    time: pair[1],
                    previous: pair[0],
                }));
            }
        }
        let t0 = times[0];
        let times = times.into_iter().map(|t| t - t0).collect();
        Ok(Self {
            times,
            positions,
            orientations,
        })
    }

    /// Parses `t,x,y,z,qw,qx,qy,qz` CSV (a header line, then one sample per line; blank
    /// lines are skipped; extra numeric columns are ignored). Errors carry the line.
    pub fn from_csv(text: &str) -> Result<Self, DemoError> {
        let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim()));
        let Some((header_line, header)) = lines.by_ref().find(|(_, l)| !l.is_empty()) else {
            return Err(DemoError {
                line: None,
                kind: DemoErrorKind::Empty,
            });
        };
        let columns: Vec<&str> = header.split(',').map(str::trim).collect();
        if columns.len() < DEMO_CSV_HEADER.len()
            || columns[..DEMO_CSV_HEADER.len()] != DEMO_CSV_HEADER
        {
            return Err(DemoError::at(
                header_line,
                DemoErrorKind::Header {
                    found: header.to_owned(),
                },
            ));
        }
        let mut times = Vec::new();
        let mut positions = Vec::new();
        let mut orientations = Vec::new();
        let mut last_line = header_line;
        for (line, row) in lines {
            if row.is_empty() {
                continue;
            }
            let fields: Vec<&str> = row.split(',').map(str::trim).collect();
            if fields.len() != columns.len() {
                return Err(DemoError::at(
                    line,
                    DemoErrorKind::FieldCount {
                        expected: columns.len(),
                        found: fields.len(),
                    },
                ));
            }
            let mut values = [0.0; 8];
            for (index, field) in fields.iter().enumerate() {
                let value = field
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        DemoError::at(
                            line,
                            DemoErrorKind::Number {
                                column: columns[index].to_owned(),
                                found: (*field).to_owned(),
                            },
                        )
                    })?;
                if let Some(slot) = values.get_mut(index) {
                    *slot = value;
                }
            }
            let [t, x, y, z, qw, qx, qy, qz] = values;
            if let Some(&previous) = times.last()
                && t <= previous
            {
                return Err(DemoError::at(
                    line,
                    DemoErrorKind::Time { time: t, previous },
                ));
            }
            times.push(t);
            positions.push(Vector3::new(x, y, z));
            orientations.push(
                unit_quaternion_wxyz(qw, qx, qy, qz).map_err(|kind| DemoError::at(line, kind))?,
            );
            last_line = line;
        }
        if times.len() < 2 {
            return Err(DemoError::at(
                last_line,
                DemoErrorKind::TooFewSamples { found: times.len() },
            ));
        }
        Self::new(times, positions, orientations)
    }

    /// Sample times (s), the first at 0.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// TCP positions (m).
    pub fn positions(&self) -> &[Vector3<f64>] {
        &self.positions
    }

    /// TCP orientations.
    pub fn orientations(&self) -> &[UnitQuaternion<f64>] {
        &self.orientations
    }

    /// Number of samples (≥ 2).
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Always `false`: a demonstration has at least two samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Time of the last sample (s).
    pub fn duration(&self) -> f64 {
        self.times[self.times.len() - 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "t,x,y,z,qw,qx,qy,qz\n\
                        0.5,0.1,0.2,0.3,1,0,0,0\n\
                        \n\
                        0.6,0.1,0.2,0.4,0,1,0,0\n\
                        0.7,0.1,0.2,0.5,0.7071,0.7071,0,0\n";

    #[test]
    fn parses_and_makes_times_relative() {
        let demo = Demonstration::from_csv(GOOD).unwrap();
        assert_eq!(demo.len(), 3);
        assert_eq!(demo.times()[0], 0.0);
        assert!((demo.duration() - 0.2).abs() < 1e-15);
        assert_eq!(demo.positions()[2], Vector3::new(0.1, 0.2, 0.5));
        assert!((demo.orientations()[2].quaternion().norm() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn extra_columns_are_ignored() {
        let text = "t,x,y,z,qw,qx,qy,qz,vx\n0,0,0,0,1,0,0,0,9\n1,1,0,0,1,0,0,0,9\n";
        assert_eq!(
            Demonstration::from_csv(text).unwrap().positions()[1],
            Vector3::new(1.0, 0.0, 0.0)
        );
    }

    fn error_of(text: &str) -> DemoError {
        Demonstration::from_csv(text).unwrap_err()
    }

    #[test]
    fn errors_name_the_line_and_what_was_expected() {
        assert_eq!(error_of("").kind, DemoErrorKind::Empty);
        let header = error_of("t,x,y,z,qx,qy,qz,qw\n");
        assert_eq!(header.line, Some(1));
        assert!(
            header
                .to_string()
                .contains("expected the header `t,x,y,z,qw,qx,qy,qz`"),
            "{header}"
        );

        let short = error_of("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,1,0,0,0\n");
        assert_eq!(short.line, Some(3));
        assert_eq!(
            short.kind,
            DemoErrorKind::FieldCount {
                expected: 8,
                found: 7
            }
        );

        let word = error_of("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,abc,0,1,0,0,0\n");
        assert_eq!(
            word.to_string(),
            "line 3: column `y`: expected a finite number, found `abc`"
        );
        let nan = error_of("t,x,y,z,qw,qx,qy,qz\n0,0,0,NaN,1,0,0,0\n");
        assert_eq!(nan.line, Some(2));

        let backwards = error_of("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0,0,0,0,1,0,0,0\n");
        assert_eq!(backwards.line, Some(3));
        assert!(matches!(backwards.kind, DemoErrorKind::Time { .. }));

        let quaternion = error_of("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,1,0,0\n");
        assert_eq!(quaternion.line, Some(2));
        assert!(matches!(quaternion.kind, DemoErrorKind::Quaternion { .. }));

        let single = error_of("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n");
        assert_eq!(single.kind, DemoErrorKind::TooFewSamples { found: 1 });
    }
}
