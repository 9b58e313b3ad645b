//! lacs-dde (placeholder).
