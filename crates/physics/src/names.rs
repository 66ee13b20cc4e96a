//! Enums named by short keys in files, links and commands (`cw`, `vtail`,
//! `yaw`): one list of names per enum ([`Named::ALL`]), one parser, one
//! error message that lists what is known, and serde as the key.

use std::fmt;

/// An enum with a key per variant.
pub trait Named: Copy + PartialEq + 'static {
    /// What one is called in messages (`preset`, `spin`, `experiment`).
    const WHAT: &'static str;
    /// Every variant, in the order they are listed.
    const ALL: &'static [Self];
    /// The key (`vtail`).
    fn key(self) -> &'static str;
    /// Other spellings read as this variant (`v-tail`).
    fn aliases(self) -> &'static [&'static str] {
        &[]
    }
}

/// A name that is none of an enum's keys.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownName {
    /// What was asked for (`preset`).
    pub what: &'static str,
    /// What was given.
    pub got: String,
    /// The known keys, comma-separated.
    pub known: String,
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown {} \"{}\" ({})", self.what, self.got, self.known)
    }
}

impl std::error::Error for UnknownName {}

/// The keys of `T`, comma-separated: `normal, dihedral, vtail`.
pub fn known<T: Named>() -> String {
    T::ALL
        .iter()
        .map(|v| v.key())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Reads a key or an alias, ignoring ASCII case.
pub fn parse<T: Named>(s: &str) -> Result<T, UnknownName> {
    T::ALL
        .iter()
        .copied()
        .find(|v| {
            v.key().eq_ignore_ascii_case(s) || v.aliases().iter().any(|a| a.eq_ignore_ascii_case(s))
        })
        .ok_or_else(|| UnknownName {
            what: T::WHAT,
            got: s.chars().take(40).collect(),
            known: known::<T>(),
        })
}

/// `FromStr`, `Display` and serde (as the key) for a [`Named`] enum (the
/// caller needs `serde` among its dependencies).
#[macro_export]
macro_rules! named_impls {
    ($t:ty) => {
        impl std::str::FromStr for $t {
            type Err = $crate::names::UnknownName;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                $crate::names::parse(s)
            }
        }

        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str($crate::names::Named::key(*self))
            }
        }

        impl serde::Serialize for $t {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str($crate::names::Named::key(*self))
            }
        }

        impl<'de> serde::Deserialize<'de> for $t {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let s = <std::borrow::Cow<'de, str> as serde::Deserialize>::deserialize(d)?;
                $crate::names::parse(&s).map_err(serde::de::Error::custom)
            }
        }
    };
}
pub use crate::named_impls;
