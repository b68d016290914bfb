"""C-leg quadruped with variable-stiffness C-shaped legs ([cleg])."""
