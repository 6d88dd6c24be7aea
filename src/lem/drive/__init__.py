"""Load paths (sec. 4.3): grips, the shared driver pieces, strain steps, events, auto."""
