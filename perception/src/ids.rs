//! Track ids and object instances (`cup#2`).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// A tracker's id for one human or one object, stable while the entity stays tracked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct TrackId(pub u32);

impl fmt::Display for TrackId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// An id or instance that does not parse.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum IdError {
    /// Not a non-negative integer.
    #[error("`{0}` is not a track id (expected a non-negative integer such as 1)")]
    BadTrackId(String),
    /// Not `class#id`.
    #[error("`{0}` is not an object instance (expected `class#id`, such as `cup#2`)")]
    BadInstance(String),
}

impl FromStr for TrackId {
    type Err = IdError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        s.trim()
            .parse::<u32>()
            .map(TrackId)
            .map_err(|_| IdError::BadTrackId(s.to_string()))
    }
}

/// Whether `class` is a usable object class name: non-empty, no whitespace, no `#`.
pub fn is_valid_class(class: &str) -> bool {
    !class.is_empty()
        && !class
            .chars()
            .any(|c| c.is_whitespace() || c == '#' || c == '*')
}

/// One tracked object: its class and its track id, written `cup#2`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ObjectInstance {
    /// The object class (a VidHOI class name such as `cup` or `bottle`).
    pub class: String,
    /// The tracker's id for this object.
    pub track: TrackId,
}

impl ObjectInstance {
    /// The instance `class#track`.
    pub fn new(class: impl Into<String>, track: u32) -> Self {
        ObjectInstance {
            class: class.into(),
            track: TrackId(track),
        }
    }
}

impl fmt::Display for ObjectInstance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}#{}", self.class, self.track)
    }
}

impl FromStr for ObjectInstance {
    type Err = IdError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || IdError::BadInstance(s.to_string());
        let (class, id) = s.trim().split_once('#').ok_or_else(bad)?;
        if !is_valid_class(class) {
            return Err(bad());
        }
        let track = id.parse::<u32>().map_err(|_| bad())?;
        Ok(ObjectInstance::new(class, track))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instances_round_trip_and_reject_garbage() {
        let cup: ObjectInstance = "cup#2".parse().unwrap();
        assert_eq!(cup, ObjectInstance::new("cup", 2));
        assert_eq!(cup.to_string(), "cup#2");
        for bad in ["cup", "#2", "cup#", "cup#-1", "cup#x", "my cup#1", "*#1"] {
            assert!(bad.parse::<ObjectInstance>().is_err(), "{bad}");
        }
        assert_eq!("7".parse::<TrackId>(), Ok(TrackId(7)));
        assert!("-1".parse::<TrackId>().is_err());
    }
}
