//! Placeholder so the manifest parses; replaced by the plants benchmark.
fn main() {}
