"""The robot world (Pioneer 2, sensors, arenas) in MuJoCo MJX."""
