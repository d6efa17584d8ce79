//! PNG writing, manifest, contact sheet, image comparison.
