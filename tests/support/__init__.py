"""Test, benchmark and script support that is not part of orc: robot files loaded for the model
tools, and the independent Pinocchio model of a robot."""
