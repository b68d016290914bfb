"""Variable-length link on a fixed pivot ([exo12] Sec. II.B, Eqs. 14-21)."""
