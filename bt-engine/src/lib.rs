//! bt-engine (skeleton; the core lands with issue 2).
pub mod registry {
    //! Node registry.
    /// The node registry.
    #[derive(Default)]
    pub struct Registry {}
    /// Registration error.
    #[derive(Debug, thiserror::Error)]
    #[error("registration error")]
    pub struct RegistryError;
}
