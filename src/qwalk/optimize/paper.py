"""Figures of Bestmann & Zhang (RoboCup 2022) that qwalk compares itself with."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, kw_only=True)
class PaperRow:
    """One row of the paper's Table 2: achieved walk velocities of the best parameter set."""

    robot: str
    team: str
    height: float
    """[m]"""
    forward: float
    """[m/s]"""
    backward: float
    """[m/s]"""
    sideward: float
    """[m/s]"""
    turn: float
    """[rad/s]"""

    def speeds(self) -> dict[str, float]:
        return {
            "forward": self.forward,
            "backward": self.backward,
            "sideward": self.sideward,
            "turn": self.turn,
        }


TABLE2: dict[str, PaperRow] = {
    row.robot: row
    for row in (
        PaperRow(
            robot="bez",
            team="UTRA",
            height=0.50,
            forward=0.21,
            backward=0.05,
            sideward=0.12,
            turn=2.45,
        ),
        PaperRow(
            robot="chape",
            team="ITAndroids",
            height=0.53,
            forward=0.30,
            backward=0.36,
            sideward=0.10,
            turn=2.09,
        ),
        PaperRow(
            robot="nugus",
            team="NUbots",
            height=0.90,
            forward=0.38,
            backward=0.42,
            sideward=0.26,
            turn=1.97,
        ),
        PaperRow(
            robot="rfc2016",
            team="01.RFC Berlin",
            height=0.65,
            forward=0.37,
            backward=0.40,
            sideward=0.36,
            turn=1.99,
        ),
        PaperRow(
            robot="wolfgang",
            team="Hamburg Bit-Bots",
            height=0.83,
            forward=0.48,
            backward=0.51,
            sideward=0.22,
            turn=1.89,
        ),
        PaperRow(
            robot="darwin_op2",
            team="Robotis",
            height=0.45,
            forward=0.29,
            backward=0.29,
            sideward=0.12,
            turn=2.47,
        ),
        PaperRow(
            robot="op3",
            team="Robotis",
            height=0.51,
            forward=0.45,
            backward=0.54,
            sideward=0.13,
            turn=2.01,
        ),
        PaperRow(
            robot="karen",
            team="MRL-HSL",
            height=0.73,
            forward=0.54,
            backward=0.48,
            sideward=0.18,
            turn=3.10,
        ),
        PaperRow(
            robot="nao",
            team="Aldebaran",
            height=0.57,
            forward=0.43,
            backward=0.58,
            sideward=0.25,
            turn=0.85,
        ),
    )
}
"""Table 2 of the paper, keyed by qwalk's robot names (KAREN has no public model, so no built-in
robot; Gankenkun, which the paper could not walk, is left out). The paper's OP3 had 1000 N·m
motors."""
