"""Centipede walking limb: 5 joints, 45 muscle tendons, 2 inputs (000_4615f409040da4ed.txt)."""
