//! Rendering diagnostics with ariadne, and as JSON. (owned by the parser work)
