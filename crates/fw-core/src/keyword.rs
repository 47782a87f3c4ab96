//! Typed keywords at the interfaces: the enums a case file, a flag or a
//! result spells as a lowercase word (`"fast"`, `"onset"`, `"clamped"`).
//! [`keyword_enum!`] gives each its `as_str`, `Display` and `FromStr` (an
//! [`crate::Error::Input`] naming the key), so the spelling lives in one
//! place next to the serde one.

/// `keyword_enum!(Type, "key", { Variant => "word", … })`: `Type::as_str`,
/// `Display` (the word) and `FromStr` (an input error naming `key` and the
/// words accepted).
macro_rules! keyword_enum {
    ($ty:ty, $key:literal, { $($variant:ident => $word:literal),+ $(,)? }) => {
        impl $ty {
            /// The word this value is spelled as at the interfaces.
            pub fn as_str(&self) -> &'static str {
                match self {
                    $(Self::$variant => $word,)+
                }
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }

        impl std::str::FromStr for $ty {
            type Err = $crate::Error;

            fn from_str(s: &str) -> $crate::Result<Self> {
                match s {
                    $($word => Ok(Self::$variant),)+
                    other => Err($crate::Error::input(
                        $key,
                        format!(
                            "unknown value {other:?} (expected one of: {})",
                            [$($word),+].join(", ")
                        ),
                    )),
                }
            }
        }
    };
}

pub(crate) use keyword_enum;
