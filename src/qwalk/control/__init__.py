"""Closed-loop control: PID, the stabilizer's parts and ``WalkController`` (engine + stabilizer + IK
as a policy that maps an observation to joint targets).

May import ``qwalk.gait``, ``qwalk.kinematics`` and ``qwalk.robots``; never the env or above.
"""
