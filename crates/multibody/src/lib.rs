//! lacs-multibody (placeholder).
