"""Kinematics: pure numpy motion models, one module per mechanism."""
