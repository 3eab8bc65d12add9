"""The inspection model: the part and the probe, and the coverage a scan gives
(``docs/coverage.md``)."""
