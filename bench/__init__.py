"""Benchmarks of droplet; each module runs alone as ``python -m bench.<module>``."""
