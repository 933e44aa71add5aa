//! Cross-crate integration tests: one binary, themed modules, fixtures under `tests/data/`.

mod btcpp_compat;
mod conformance;
mod experiment;
mod plugins;
mod pour;
mod reload;
