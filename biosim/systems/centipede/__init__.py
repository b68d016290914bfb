"""Centipede walking limb: 5 joints, 45 muscle tendons, 2 inputs ([centipede])."""
