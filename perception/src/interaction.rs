//! VidHOI interaction (predicate) names.

use std::convert::Infallible;
use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

macro_rules! interactions {
    ($($variant:ident => $name:literal, $spatial:literal;)*) => {
        /// A VidHOI predicate: the 50 known ones in VidHOI's index order (the order of
        /// ST-Gaze's `PredicateClasses`, 8 spatial and 42 actions), and [`Interaction::Other`]
        /// for names from external sources this crate does not know.
        #[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Interaction {
            $(
                #[doc = concat!("`", $name, "`")]
                $variant,
            )*
            /// A name outside VidHOI's 50, kept verbatim.
            Other(String),
        }

        impl Interaction {
            /// The 50 VidHOI predicates, in VidHOI's index order.
            pub const VIDHOI: &'static [Interaction] = &[$(Interaction::$variant),*];

            /// The name as VidHOI spells it (`next_to`, `play(instrument)`, …).
            pub fn name(&self) -> &str {
                match self {
                    $(Interaction::$variant => $name,)*
                    Interaction::Other(s) => s,
                }
            }

            /// Whether this is one of VidHOI's 8 spatial predicates.
            pub fn is_spatial(&self) -> bool {
                match self {
                    $(Interaction::$variant => $spatial,)*
                    Interaction::Other(_) => false,
                }
            }

            fn known(name: &str) -> Option<Self> {
                match name {
                    $($name => Some(Interaction::$variant),)*
                    _ => None,
                }
            }
        }
    };
}

interactions! {
    LeanOn => "lean_on", false;
    Watch => "watch", false;
    Above => "above", true;
    NextTo => "next_to", true;
    Behind => "behind", true;
    Away => "away", true;
    Towards => "towards", true;
    InFrontOf => "in_front_of", true;
    Hit => "hit", false;
    Hold => "hold", false;
    Wave => "wave", false;
    Pat => "pat", false;
    Carry => "carry", false;
    PointTo => "point_to", false;
    Touch => "touch", false;
    PlayInstrument => "play(instrument)", false;
    Release => "release", false;
    Ride => "ride", false;
    Grab => "grab", false;
    Lift => "lift", false;
    Use => "use", false;
    Press => "press", false;
    Inside => "inside", true;
    Caress => "caress", false;
    Pull => "pull", false;
    GetOn => "get_on", false;
    Cut => "cut", false;
    Hug => "hug", false;
    Bite => "bite", false;
    Open => "open", false;
    Close => "close", false;
    Throw => "throw", false;
    Kick => "kick", false;
    Drive => "drive", false;
    GetOff => "get_off", false;
    Push => "push", false;
    WaveHandTo => "wave_hand_to", false;
    Feed => "feed", false;
    Chase => "chase", false;
    Kiss => "kiss", false;
    SpeakTo => "speak_to", false;
    Beneath => "beneath", true;
    Smell => "smell", false;
    Clean => "clean", false;
    Lick => "lick", false;
    Squeeze => "squeeze", false;
    ShakeHandWith => "shake_hand_with", false;
    Knock => "knock", false;
    HoldHandOf => "hold_hand_of", false;
    ShoutAt => "shout_at", false;
}

impl Interaction {
    /// The interaction called `name` (surrounding whitespace ignored). Never fails: a name
    /// outside VidHOI becomes [`Interaction::Other`].
    pub fn from_name(name: &str) -> Self {
        let t = name.trim();
        Self::known(t).unwrap_or_else(|| Interaction::Other(t.to_string()))
    }

    /// The index in VidHOI's predicate list (`next_to` is 3, `hold` 9), `None` for
    /// [`Interaction::Other`].
    pub fn vidhoi_index(&self) -> Option<usize> {
        Self::VIDHOI.iter().position(|k| k == self)
    }

    /// Whether this is one of VidHOI's 50 predicates.
    pub fn is_known(&self) -> bool {
        !matches!(self, Interaction::Other(_))
    }

    /// The VidHOI predicate names, in index order.
    pub fn known_names() -> impl Iterator<Item = &'static str> {
        Self::VIDHOI_NAMES.iter().copied()
    }

    const VIDHOI_NAMES: &'static [&'static str] = &[
        "lean_on",
        "watch",
        "above",
        "next_to",
        "behind",
        "away",
        "towards",
        "in_front_of",
        "hit",
        "hold",
        "wave",
        "pat",
        "carry",
        "point_to",
        "touch",
        "play(instrument)",
        "release",
        "ride",
        "grab",
        "lift",
        "use",
        "press",
        "inside",
        "caress",
        "pull",
        "get_on",
        "cut",
        "hug",
        "bite",
        "open",
        "close",
        "throw",
        "kick",
        "drive",
        "get_off",
        "push",
        "wave_hand_to",
        "feed",
        "chase",
        "kiss",
        "speak_to",
        "beneath",
        "smell",
        "clean",
        "lick",
        "squeeze",
        "shake_hand_with",
        "knock",
        "hold_hand_of",
        "shout_at",
    ];
}

impl fmt::Display for Interaction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Interaction {
    type Err = Infallible;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(Self::from_name(s))
    }
}

impl Serialize for Interaction {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Interaction {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        Ok(Self::from_name(&s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vidhoi_has_50_predicates_8_spatial_in_index_order() {
        assert_eq!(Interaction::VIDHOI.len(), 50);
        assert_eq!(Interaction::VIDHOI_NAMES.len(), 50);
        assert_eq!(
            Interaction::VIDHOI
                .iter()
                .filter(|i| i.is_spatial())
                .count(),
            8
        );
        for (i, (k, n)) in Interaction::VIDHOI
            .iter()
            .zip(Interaction::known_names())
            .enumerate()
        {
            assert_eq!(k.name(), n);
            assert_eq!(k.vidhoi_index(), Some(i));
            assert_eq!(Interaction::from_name(n), *k);
        }
        assert_eq!(Interaction::NextTo.vidhoi_index(), Some(3));
        assert_eq!(Interaction::Hold.vidhoi_index(), Some(9));
    }

    #[test]
    fn unknown_names_are_kept() {
        let i = Interaction::from_name(" wink_at ");
        assert_eq!(i, Interaction::Other("wink_at".into()));
        assert_eq!(i.to_string(), "wink_at");
        assert!(!i.is_known() && i.vidhoi_index().is_none());
        let j: Interaction = serde_json::from_str("\"hold\"").unwrap();
        assert_eq!(j, Interaction::Hold);
        assert_eq!(
            serde_json::to_string(&Interaction::PlayInstrument).unwrap(),
            "\"play(instrument)\""
        );
    }
}
