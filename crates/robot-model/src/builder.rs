//! What the builders of this crate share: the setter that stores one named parameter.

/// A builder's setter: `setter!(/// docs\n name: Type);` writes
/// `pub fn name(mut self, name: Type) -> Self`, which stores the value as given; the builder's
/// `build` checks every parameter together (linfa's parameters -> check -> valid parameters).
macro_rules! setter {
    ($(#[$attr:meta])* $name:ident: $ty:ty) => {
        $(#[$attr])*
        pub fn $name(mut self, $name: $ty) -> Self {
            self.$name = $name;
            self
        }
    };
}

pub(crate) use setter;
