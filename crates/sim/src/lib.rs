//! lacs-sim (placeholder).
