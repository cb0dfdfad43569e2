"""More than one finger: a hand of K fingers, the two-finger gripper plant, the grasp of thesis
chapter 7 (references, the thesis's plant, the closed loop and its scores), the shaped-and-locked
controller, both tips' workspaces, what the hand can carry, and slip."""
