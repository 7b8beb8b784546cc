//! The case model's errors: a message that names the key or file and why, as
//! [`CouplingError::Case`], with `bail!` and a `with_context` that put the place in
//! front of the cause.

use crate::CouplingError;

/// A result of the case model.
pub type Result<T> = std::result::Result<T, CouplingError>;

/// Returns a [`CouplingError::Case`] with the formatted message.
macro_rules! bail {
    ($($arg:tt)*) => {
        return Err($crate::CouplingError::Case(format!($($arg)*)))
    };
}
pub(crate) use bail;

/// A [`CouplingError::Case`] with the formatted message.
macro_rules! case_error {
    ($($arg:tt)*) => {
        $crate::CouplingError::Case(format!($($arg)*))
    };
}
pub(crate) use case_error;

/// Puts where an error happened in front of its cause: "in case file x.toml: fluid.dx:
/// must be positive"; for a missing value (`None`), the place is the message.
pub trait Context<T> {
    /// The error as `"{place}: {cause}"`.
    fn with_context<S: std::fmt::Display>(self, place: impl FnOnce() -> S) -> Result<T>;

    /// [`Context::with_context`] with a fixed place.
    fn context(self, place: impl std::fmt::Display) -> Result<T>
    where
        Self: Sized,
    {
        self.with_context(|| place)
    }
}

impl<T, E: std::fmt::Display> Context<T> for std::result::Result<T, E> {
    fn with_context<S: std::fmt::Display>(self, place: impl FnOnce() -> S) -> Result<T> {
        self.map_err(|e| CouplingError::Case(format!("{}: {e}", place())))
    }
}

impl<T> Context<T> for Option<T> {
    fn with_context<S: std::fmt::Display>(self, place: impl FnOnce() -> S) -> Result<T> {
        self.ok_or_else(|| CouplingError::Case(place().to_string()))
    }
}
