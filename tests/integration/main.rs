//! Cross-crate integration tests: one binary, themed modules, fixtures under `tests/data/`.

mod conformance;
