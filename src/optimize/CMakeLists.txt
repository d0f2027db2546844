# hoptune_optimize: written by the Poincare/Floquet work (issue 4).
