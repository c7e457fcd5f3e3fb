"""Arm descriptions: MuJoCo models of the Panda and the UR5e with their parallel grippers."""
