"""Leg kinematics: the batched numpy leg chains and the leg IK (``LegIK``) with its solvers.

It reads a robot through the small :class:`~qwalk.kinematics.legs.LegModel` protocol and imports
nothing from ``qwalk.robots``: robot loading calls into kinematics, never the reverse.
"""
