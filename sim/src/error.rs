//! Errors of scene construction and queries.

use thiserror::Error;

/// What went wrong setting up or querying a [`SimWorld`](crate::SimWorld).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum SimError {
    /// No object has this name.
    #[error("no object named `{0}`")]
    UnknownObject(String),
    /// An object with this name exists already.
    #[error("an object named `{0}` exists already")]
    DuplicateObject(String),
    /// The object is solid; it cannot hold liquid.
    #[error("`{0}` is not a container")]
    NotAContainer(String),
    /// The container already holds a liquid.
    #[error("`{0}` is already filled")]
    AlreadyFilled(String),
    /// The requested number of balls does not fit into the container.
    #[error("{count} balls do not fit into `{name}`")]
    LiquidDoesNotFit {
        /// The container.
        name: String,
        /// Balls requested.
        count: usize,
    },
}
