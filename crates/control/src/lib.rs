//! lacs-control (placeholder).
