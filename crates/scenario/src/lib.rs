//! lacs-scenario (placeholder).
