"""Benchmarks: per-step cost and throughput, printed as ratios against raw FMU stepping."""
