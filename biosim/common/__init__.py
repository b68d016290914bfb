"""Mechanics shared by body systems: anthropometry, gait tables, reusable segment builders.

``biosim.common`` sits above ``biosim.core`` (it may use core's spec helpers) and below
``biosim.systems`` (systems call it; it never imports a system).
"""
