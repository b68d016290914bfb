"""Twelve-link sagittal exoskeleton with variable-length links ([exo12] Secs. II-V)."""
