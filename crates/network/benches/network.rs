//! Network benchmarks (filled in with the network loop).
fn main() {}
