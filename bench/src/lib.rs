//! Criterion benchmarks of rollnoise's expensive stages: see `benches/stages.rs` and the README's
//! *Benchmarks* section. This library is empty; Cargo wants a target besides the benches.
