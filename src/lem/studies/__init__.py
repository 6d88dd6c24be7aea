"""Parameter studies on top of single runs: sweeps, speed against accuracy, stability map,
figures."""
