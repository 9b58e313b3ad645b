//! lacs-reproduce (placeholder).
