"""Test configuration: hypothesis runs derandomized so that a CI run is reproducible."""

from hypothesis import settings

settings.register_profile("ci", derandomize=True, print_blob=True)
settings.load_profile("ci")
