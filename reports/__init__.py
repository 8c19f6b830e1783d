"""Self-contained HTML reports built from run folders (never reruns anything)."""
