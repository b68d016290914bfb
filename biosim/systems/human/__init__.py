"""34-DOF human body with a powered hip-knee orthosis and a passive AFO ([human34])."""
