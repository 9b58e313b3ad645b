//! lacs-plants (placeholder).
