// Still-image files: PNG (8/16-bit gray, gray+alpha, RGB, RGBA), PGM/PPM (P5/P6, 8/16-bit) and
// PFM (float32, unclipped). Owned by the core issue (rt-warp), used by the platform's file sources
// and PNG sinks. Errors (unreadable, truncated, unsupported) throw std::runtime_error with the
// path and the reason.
#pragma once
