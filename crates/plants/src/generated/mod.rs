//! Code generated from equation specs and checked in (each file says from what and how it is
//! regenerated; a test checks that regenerating gives the same file). Formatting and lints are
//! left as the generator writes them.

#[rustfmt::skip]
#[allow(clippy::all, unused_parens)]
pub(crate) mod ship_arm;
