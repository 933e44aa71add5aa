//! The one error type of this crate: input that cannot be evaluated, with the JSON path of the culprit.

/// Input that cannot be evaluated. Every variant names where in the input the problem is, as a
/// JSON path in `serde_path_to_error`'s notation (`[12].pair_idxes[3]`, `human[2]`).
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The text is not JSON, or not of the expected shape or types.
    #[error("{}: {source}", display_path(path))]
    Json {
        /// Where the parser was when it failed.
        path: String,
        /// What serde_json reported (it carries line and column).
        #[source]
        source: serde_json::Error,
    },
    /// Well-formed JSON whose content breaks a rule of the format (an index out of range, lengths
    /// that disagree, a probability outside [0, 1], …).
    #[error("{}: {message}", display_path(path))]
    Invalid {
        /// The offending value.
        path: String,
        /// What is wrong with it.
        message: String,
    },
}

impl InputError {
    /// An [`InputError::Invalid`] at `path`.
    pub fn invalid(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Invalid {
            path: path.into(),
            message: message.into(),
        }
    }

    /// The JSON path of the problem (empty or `.` for the whole document).
    pub fn path(&self) -> &str {
        match self {
            Self::Json { path, .. } | Self::Invalid { path, .. } => path,
        }
    }

    /// Parses `json` as a `T`, reporting the path of the first value that does not fit.
    pub(crate) fn parse_json<T: serde::de::DeserializeOwned>(json: &str) -> Result<T, Self> {
        let mut deserializer = serde_json::Deserializer::from_str(json);
        let value: T = serde_path_to_error::deserialize(&mut deserializer).map_err(|err| {
            let path = err.path().to_string();
            Self::Json {
                path,
                source: err.into_inner(),
            }
        })?;
        // Trailing garbage after the document is as malformed as a broken document.
        deserializer.end().map_err(|source| Self::Json {
            path: String::new(),
            source,
        })?;
        Ok(value)
    }
}

/// The path as shown to a person: the whole document is called that rather than `.` or nothing.
fn display_path(path: &str) -> &str {
    if path.is_empty() || path == "." {
        "(whole document)"
    } else {
        path
    }
}
