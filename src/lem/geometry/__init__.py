"""Sample generators and the network they produce (sec. 2)."""
