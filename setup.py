"""Installs engine/ under the import name ``nurbs_droplet`` (metadata: pyproject.toml).

Only what pyproject.toml cannot say: the folder-to-name mapping with every sub-package found
automatically, so a new package under engine/ is installed without editing a list.
"""
from setuptools import find_packages, setup

NAME = "nurbs_droplet"

setup(package_dir={NAME: "engine"},
      packages=[NAME] + [f"{NAME}.{package}" for package in find_packages("engine")])
