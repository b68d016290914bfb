"""MJCF element names of the link system (used by builder, controllers, tests and configs)."""

MODEL = "link"
LINK = "link"  # body rotating about the pivot (hinge only)
LINK_COM = "link_com"  # body carrying m and I, sliding so the COM stays at n*l
LINK_END = "link_end"  # the link's far end B, sliding so its distance from A is l
HINGE = "link_hinge"  # angle from the downward vertical, + toward +x (rad)
SLIDE = "link_slide"  # length change l - l0 (m); deformable variant only
COM_SLIDE = "link_com_slide"  # COM displacement n*(l - l0) (m); carries the spring
LENGTH_COUPLING = "link_length_coupling"  # equality: link_slide = link_com_slide / n
TIP = "link_tip"  # site at the far end B
PIVOT = "link_pivot"  # site at the pole A
PIVOT_MOUNT = "pivot_mount"  # drawn box holding the pole
HINGE_MOTOR = "link_hinge_motor"  # the paper's moment M at the pole (N m)
