//! lacs-report (placeholder).
