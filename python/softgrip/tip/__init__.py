"""The fingertip (thesis chapter 6): inverse kinematics and static equilibria, the workspace
and paths against it, the Cartesian controllers with their references and closed loop, a
reference that leaves the reach, and the 5 mm step with its judge."""
