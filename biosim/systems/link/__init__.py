"""Variable-length link on a fixed pivot (001_887539c6ddafb82a.txt, Sec. II.B, Eqs. 14-21)."""
