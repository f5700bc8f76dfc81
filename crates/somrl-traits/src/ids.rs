//! Index newtypes for states and actions, so that the two never mix.

macro_rules! index_newtype {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
        #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
        #[cfg_attr(feature = "serde", serde(transparent))]
        pub struct $name(usize);

        impl $name {
            /// Wraps a zero-based index.
            #[inline]
            pub const fn new(index: usize) -> Self {
                Self(index)
            }

            /// The zero-based index, for indexing a table.
            #[inline]
            pub const fn index(self) -> usize {
                self.0
            }
        }

        impl From<usize> for $name {
            #[inline]
            fn from(index: usize) -> Self {
                Self(index)
            }
        }

        impl From<$name> for usize {
            #[inline]
            fn from(id: $name) -> usize {
                id.0
            }
        }

        impl core::fmt::Display for $name {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                write!(f, "{}", self.0)
            }
        }
    };
}

index_newtype!(
    /// The index of a discrete state: a SOM unit, a discretizer bin, a grid cell.
    ///
    /// ```
    /// use somrl_traits::StateId;
    /// let s = StateId::new(7);
    /// assert_eq!(s.index(), 7);
    /// assert_eq!(StateId::from(7), s);
    /// assert_eq!(s.to_string(), "7");
    /// ```
    StateId
);

index_newtype!(
    /// The index of a discrete action, for example one of VSAM's six motor pairs a1..a6
    /// (index 0 is a1).
    ///
    /// ```
    /// use somrl_traits::ActionId;
    /// let a = ActionId::new(3);
    /// assert_eq!(usize::from(a), 3);
    /// ```
    ActionId
);
