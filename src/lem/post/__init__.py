"""What a finished run measures (sec. 5): macroscopic moduli and strength, fracture statistics."""
