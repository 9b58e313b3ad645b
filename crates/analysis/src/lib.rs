//! lacs-analysis (placeholder).
