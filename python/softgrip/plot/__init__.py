"""Figures, drawn apart from the computations: one module per domain (finger, tip, grasp) and
the one way to save a figure (``figure.save_figure``)."""
