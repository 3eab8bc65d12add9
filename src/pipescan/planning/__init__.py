"""From a weld and a scan to a checked, timed trajectory: scan patterns, motion profiles, the
trajectory, the checks and the planner. Works on domain objects only (no file keys)."""
