"""C-leg quadruped with variable-stiffness C-shaped legs (003_aa8f4f8253df3b9d.txt)."""
