"""Benchmarks, run by `make bench` (python -m benchmarks); never timed tests."""
