//! lacs-lti (placeholder).
