"""Robots: the ``Robot`` type, the built-in registry, MuJoCo model building, URDF import and the
derived default parameters and search space.

May import ``qwalk.gait`` and ``qwalk.kinematics`` (to derive what a robot can reach), never
``qwalk.control`` or anything above it.
"""
