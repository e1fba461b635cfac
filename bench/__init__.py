"""Benchmarks of droplet (issues 2-5); each module runs alone as ``python -m bench.<module>``."""
