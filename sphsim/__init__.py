"""sphsim: Smoothed Particle Hydrodynamics for marine free-surface flows (2D)."""

__version__ = "0.1.0"
